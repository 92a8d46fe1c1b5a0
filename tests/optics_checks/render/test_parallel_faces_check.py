"""``render_parallel_faces``: a clear capped cylinder and half-cylinder as the glass slab of
``render_camera_in_glass``. The reference and its float32 run pass; mutant 1462 (the
half-cylinder's base cap normal +axis) fails it, and the control with caps facing in fails
exactly it over the render group (tested in ``test_torus_inside_check``)."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_camera_in_glass as in_glass
from optics_checks.checks import render_parallel_faces as pf

NAME = "render_parallel_faces"


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    (r,) = run_checks(impl(), [NAME])
    assert r.status == "passed", r.message


def test_curved_sides_lie_outside_every_camera_ray():
    """Every camera ray crosses x = 1 and x = 2 within the caps (distance from each
    solid's axis below its radius, and on the half-cylinder's solid side)."""
    d = in_glass.VIEW.rays(in_glass.W, in_glass.H).reshape(-1, 3)
    for x in (1.0, 2.0):
        p = d * (x / d[:, :1])
        for _, kind, f in pf.SOLIDS:
            off = p[:, 1:] - np.asarray(f["base"])[1:]
            assert np.all(np.hypot(off[:, 0], off[:, 1]) < f["radius"])
            if kind == "half_cylinder":
                assert np.all(off @ np.asarray(f["flat_normal"])[1:] <= 0.0)


def test_base_cap_facing_in_fails(monkeypatch):
    """Mutant 1462: the half-cylinder's base cap normal +axis instead of −axis."""
    from reference_tracer.shapes import half_cylinder as hc

    real = hc.HalfCylinder.normal

    def normal(self, p):
        n = real(self, p)
        base = np.all(n == -self.axis, axis=0)
        return np.where(base, self.axis, n)

    monkeypatch.setattr(hc.HalfCylinder, "normal", normal)
    (r,) = run_checks(ReferenceAdapter(), [NAME])
    assert r.status == "failed" and "half_cylinder" in r.message
    assert "cylinder: n_w" not in r.message.replace("half_cylinder: n_w", "")

