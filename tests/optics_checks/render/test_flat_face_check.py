"""``render_cylinder_caps``' third floor: a half-cylinder's flat face. The scene is the
falloff floor, mutant 1455 (the flat face shaded with the wall's radial normal) fails it,
and the control with the flat face shaded as the wall fails exactly this check over the
render group."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_falloff as falloff
from optics_checks.checks import render_solid_parts as parts

NAME = "render_cylinder_caps"


def test_flat_face_is_the_whole_falloff_floor():
    """Every camera ray meets z = 0 inside the flat rectangle (|x|, |y| < r), above the
    solid half, so every pixel is the floor's closed form."""
    p = falloff.VIEW.floor_points(falloff.W, falloff.H)
    hc = parts.HALF_CYLINDER
    assert np.abs(p[..., 0]).max() < hc["top"][0] and np.abs(p[..., 1]).max() < hc["radius"]
    assert hc["base"][2] == hc["top"][2] == 0.0 and hc["flat_normal"] == [0.0, 0.0, 1.0]
    sc = parts.flat_face_scene()
    (obj,) = sc["objects"]
    assert obj["shape"] == "half_cylinder"
    assert sc["lights"] == falloff.scene(parts.ATTENUATION)["lights"]


def test_flat_face_with_the_wall_normal_fails(monkeypatch):
    """Mutant 1455: ``where(part == 0, flat_normal, radial)`` swapped, so the flat face
    takes the radial normal (in its own plane) and the wall the flat normal."""
    from reference_tracer.shapes import half_cylinder as hc

    def normal(self, p):
        z, x, y = self._coords(p)
        part = self._part(z, x, y)
        rho = np.hypot(x, y)
        safe = np.where(rho > 0.0, rho, 1.0)
        radial = (x / safe) * self.e + (y / safe) * self.flat_normal
        n = np.where(part == 0, radial, self.flat_normal)
        n = np.where(part == 2, -self.axis, n)
        return np.where(part == 3, self.axis, n)

    monkeypatch.setattr(hc.HalfCylinder, "normal", normal)
    (r,) = run_checks(ReferenceAdapter(), [NAME])
    assert r.status == "failed" and "half-cylinder flat face" in r.message
    assert "(top cap)" not in r.message and "(base cap)" not in r.message


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.FLAT_FACE_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_control_fails_exactly_its_check_over_the_render_group(control, verdict_memo):
    failed, results = failed_over_render_group(control(), verdict_memo)
    assert failed == control.caught_by
    (r,) = [r for r in results if r.name == NAME]
    assert r.status == "failed" and "half-cylinder flat face" in r.message
