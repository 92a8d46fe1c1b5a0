"""``render_torus_inside``: the eye in a clear torus's tube and in its hole. The reference,
its float32 run and POV-Ray pass; the two defects it was written for (a torus taken as an
open surface, a torus containing its own axis) fail it, as tracer patches and as negative
controls failing exactly it over the render group (with the controls of
``render_parallel_faces`` and ``render_torus_shadow``)."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_camera_in_glass as in_glass
from optics_checks.checks import render_torus_inside as ti

NAME = "render_torus_inside"


def _one(impl):
    (r,) = run_checks(impl, [NAME])
    return r


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    r = _one(impl())
    assert r.status == "passed", r.message


@pytest.mark.slow  # real POV-Ray renders (3.7 s)
def test_povray_passes(povray):
    r = _one(povray)
    assert r.status == "passed", r.message


def test_predictions_separate_the_defects():
    """Each scene's disc and the defect's disc differ by judged pixels of both kinds of
    error (the check can fail), and the eye is inside the tube torus, on the hole's axis."""
    for nw, nt in ti.TUBE:
        right, air = in_glass.margin(nw / nt) > 0, in_glass.margin(nw) > 0
        assert (right & ~air & in_glass.judged_mask(in_glass.margin(nw / nt))).sum() > 100
    for nw, _ in ti.HOLE:
        assert in_glass.margin(nw).max() > 0 > in_glass.margin(nw).min()
    c, _, big, small = ti.TUBE_TORUS
    assert abs(np.hypot(c[0], c[1]) - big) < small  # the eye at the origin, in the tube
    c, a, _, _ = ti.HOLE_TORUS
    assert np.allclose(np.cross(np.asarray(c), np.asarray(a)), 0.0)


def test_open_torus_fails(monkeypatch):
    """The tracer's torus declared open (mutant 1656: ``closed = False``) fails the tube."""
    from reference_tracer.shapes import torus

    monkeypatch.setattr(torus.Torus, "closed", False)
    r = _one(ReferenceAdapter())
    assert r.status == "failed" and "tube" in r.message and "hole" not in r.message


def test_torus_containing_its_axis_fails(monkeypatch):
    """The core point on the axis taken as the centre (mutant 1926) fails the hole."""
    from reference_tracer.shapes import torus

    real = torus.Torus._tube

    def on_axis_centre(self, p):
        core, off = real(self, p)
        q = p - self.centre
        axial = np.all(q - np.sum(q * self.axis, axis=0) * self.axis == 0.0, axis=0)
        core = np.where(axial, self.centre, core)
        return core, p - core

    monkeypatch.setattr(torus.Torus, "_tube", on_axis_centre)
    r = _one(ReferenceAdapter())
    assert r.status == "failed" and "hole" in r.message and "tube" not in r.message


#: The sixth stop's render controls (this module's, ``render_parallel_faces``' and
#: ``render_torus_shadow``'s): each fails exactly its check over the render group.
SIXTH_STOP_CONTROLS = (*controls.TORUS_INSIDE_NEGATIVE_CONTROLS,
                       *controls.FACE_NEGATIVE_CONTROLS,
                       *controls.TORUS_SHADOW_NEGATIVE_CONTROLS)


@pytest.mark.slow
@pytest.mark.parametrize("control", SIXTH_STOP_CONTROLS, ids=lambda c: c.__name__)
def test_control_fails_exactly_its_check_over_the_render_group(control, verdict_memo):
    failed, results = failed_over_render_group(control(), verdict_memo)
    # CapsFacingIn fails render_plane_medium's cylinder water too (sixteenth stop)
    assert failed == control.caught_by
    assert len(failed) == 1 or control is controls.CapsFacingIn
    assert all(r.status == "failed" for r in results if r.name in failed)
