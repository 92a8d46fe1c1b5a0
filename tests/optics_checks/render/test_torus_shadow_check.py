"""``render_torus_shadow``: the eye at a matte torus's centre, an area light outside. The
reference, its float32 run and POV-Ray pass; mutant 1914 (``supports``'s slack reduced over
the wrong axis) and the control claiming the tangent-plane shortcut on the whole tube fail
it, the control exactly it over the render group (tested in
``test_torus_inside_check``)."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_torus_shadow as ts

NAME = "render_torus_shadow"


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    (r,) = run_checks(impl(), [NAME])
    assert r.status == "passed", r.message


@pytest.mark.slow  # real POV-Ray renders
def test_povray_passes(povray):
    (r,) = run_checks(povray, [NAME])
    assert r.status == "passed", r.message


def test_wall_faces_the_light():
    """The prediction is not vacuous: the inner wall's outward normals (toward the axis)
    face the light for most pixels, so a missed shadow adds diffuse light there."""
    p = ts.wall_points()
    rho = np.hypot(p[:, 0], p[:, 1])
    core = np.stack((ts.R * p[:, 0] / rho, ts.R * p[:, 1] / rho, np.zeros(len(p))), axis=1)
    n = (p - core) / np.linalg.norm(p - core, axis=1)[:, None]
    to_light = np.array([ts.LIGHT_X, 0.0, 0.0]) - p
    assert np.mean(np.sum(n * to_light, axis=1) > 0.0) > 0.5


def test_supports_over_the_wrong_axis_fails(monkeypatch):
    """Mutant 1914: the coordinate max of the slack taken over axis 1."""
    from reference_tracer.shapes import torus

    def supports(self, p):
        eps = np.finfo(p.dtype).eps
        rho = self._axial(p - self.centre)[1]
        slack = max(1e-9, 64.0 * eps) * self.major + 64.0 * eps * np.max(np.abs(p), axis=1)
        return rho >= self.major + slack

    monkeypatch.setattr(torus.Torus, "supports", supports)
    (r,) = run_checks(ReferenceAdapter(), [NAME])
    assert not r.ok



def test_supports_about_minus_the_centre_fails(monkeypatch):
    """Mutant 1890: the distance to the axis of p + c instead of p − c; with the torus at
    (0, 3, 0) every wall point is then 6 from the axis, "outer half", and lit."""
    from reference_tracer.shapes import torus

    right = torus.Torus.supports

    def supports(self, p):
        # _axial(p + c) is _axial((p + 2c) − c); the slack's |p| term moves by rounding
        return right(self, p + 2.0 * self.centre)

    monkeypatch.setattr(torus.Torus, "supports", supports)
    (r,) = run_checks(ReferenceAdapter(), [NAME])
    assert not r.ok
    lit = int(r.message.rsplit("; ", 1)[1].split()[0])
    assert lit > 1000, r.message  # most of the wall faces the light
