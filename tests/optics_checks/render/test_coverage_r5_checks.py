"""The fifth round's rule-coverage checks (docs/render-checks.md, "Rule coverage"): a
background beside a lit floor, a light within 1 of it, a one-row grid light; a one-pixel
image whose only ray leaves a solid into a touching one. The reference
and centred supersamplers pass; each control fails exactly its checks over the render
group."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_background_row as br
from optics_checks.checks import render_lone_leaving as ll

NEW = ["render_background_row", "render_lone_leaving"]


def test_reference_passes():
    got = run_checks(ReferenceAdapter(), NEW)
    assert [r.name for r in got] == NEW
    assert all(r.status == "passed" for r in got), {r.name: r.message for r in got}


@pytest.mark.parametrize("k", [2, 4])
def test_centred_supersamplers_pass(k):
    got = run_checks(rp.Supersampled(k, centred=True), NEW)
    assert all(r.status == "passed" for r in got), {r.name: r.message for r in got}


def test_lone_leaving_footprint_stays_on_one_side_of_both_criteria():
    """The one pixel's footprint (sin θ0 ± half the field) is lit or TIR throughout, for the
    touching rule (n_A sin θ0 < n_B) and for an air gap (n_A sin θ0 < 1) alike; the lit
    image separates the two."""
    import math

    n_a, n_b = ll.TOUCHING
    for v in ll.SINES.values():
        th = math.asin(v)
        lo, hi = (math.sin(th + s * math.radians(ll.FOV / 2 * math.sqrt(2))) for s in (-1, 1))
        for crit in (n_b, 1.0):
            assert (n_a * lo < crit) == (n_a * hi < crit), (v, crit)
    assert ll.lit(ll.SINES["lit"]) and n_a * ll.SINES["lit"] > 1.0
    assert not ll.lit(ll.SINES["tir"])
    sc = ll.scene(ll.SINES["lit"])
    assert sc["image"]["width"] == sc["image"]["height"] == 1


def test_scene_reaches_the_three_rules():
    """Judged pixels on the floor and on the background; judged floor pixels nearer than 1
    to the point light; the grid light has a single row."""
    p = br.VIEW.floor_points(br.W, br.H).reshape(-1, 3)
    keep = np.abs(p[:, 0] - br.X_EDGE) > br.VIEW.footprint(br.W, br.H) / 2
    on = p[:, 0] < br.X_EDGE
    assert (keep & on).sum() > 100 and (keep & ~on).sum() > 50
    assert np.any(keep & on & (np.linalg.norm(br.NEAR - p, axis=1) < 0.9))
    (grid,) = [li for li in br.scene()["lights"] if li["type"] == "window"]
    assert grid["grid"][0] == 1 and grid["grid"][1] > 1
    assert br.scene()["image"]["background"] == list(br.BACKGROUND)


def test_background_added_to_hits_moves_every_floor_pixel_by_b():
    """The prediction itself: B added to a floor pixel is far outside any bound."""
    p = br.VIEW.floor_points(br.W, br.H).reshape(-1, 3)
    floor = br.predicted_floor(p[p[:, 0] < br.X_EDGE])
    assert floor.min() > 0.05 and min(br.BACKGROUND) >= 0.1


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.heldout_controls(), ids=lambda c: c.name)
def test_control_fails_exactly_its_checks_over_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by
