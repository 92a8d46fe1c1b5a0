"""``render_area_light``'s flat-occluder scene (docs/architecture.md, "Flat shapes behind
their plane"): its geometry is what the check's docstring says, and the control whose flat
certificate culls across the plane fails exactly this check over the render group, as does
the control weighting a two-point grid axis (1, 0) (the check's 2-point grid tube)."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import controls
from optics_checks.checks import render_area_light as ra


def test_the_flats_are_outside_the_view_and_the_light_where_the_docstring_says():
    view, w, h = ra.FLAT
    q = view.floor_points(w, h)
    cam = np.broadcast_to(np.asarray(view.position, dtype=np.float64), q.shape)
    assert not ra.flat_blocked(cam, q).any()  # no camera ray meets a flat
    a, b = np.asarray(ra.FLAT_LIGHT["start"]), np.asarray(ra.FLAT_LIGHT["end"])
    c, r = 0.5 * (a + b), 0.5 * float(np.linalg.norm(b - a))
    assert c[2] - r > 0.4  # the light's sphere wholly above the floor
    p = q.reshape(-1, 3)
    assert np.all(c[0] - p[:, 0] > r + 1.0)  # beyond the x-facing wall's parallel planes
    assert np.all(c[2] - p[:, 2] > r + 0.4)  # and the down-facing disc's
    across = np.abs(c[1] - p[:, 1]) < r - 0.3  # across the y-facing flats' parallel planes
    assert across.mean() > 0.9
    pred, _, same, vis = ra.grid_prediction(ra.FLAT_LIGHT, view, w, h, ra.flat_visibility)
    keep = ra.flat_judged(same)
    assert keep.sum() > 500 and (keep & (vis < 1.0)).sum() > 100


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.FLAT_SEPARATION_NEGATIVE_CONTROLS
                         + controls.GRID_TWO_NEGATIVE_CONTROLS, ids=lambda c: c.__name__)
def test_control_fails_exactly_its_check_over_the_render_group(control, verdict_memo):
    failed, results = failed_over_render_group(control(), verdict_memo)
    assert failed == control.caught_by
    (r,) = [r for r in results if r.name == "render_area_light"]
    says = ("four flat occluders" if control in controls.FLAT_SEPARATION_NEGATIVE_CONTROLS
            else "2-point grid tube")
    assert r.status == "failed" and says in r.message
