"""Spotlight profiles: the chapter's linear-in-cos rule and POV-Ray's smoothstep.

Bare § numbers in this module refer to docs/chapter-formulas.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference_tracer.lights.spot import chapter_profile, povray_profile


@pytest.mark.parametrize("theta, alpha, c", [
    (70, 10, 0.92), (70, 20, 0.67), (70, 30, 0.26), # docs/chapter-formulas.md §8 (C = 1 − t)
    (120, 10, 0.97), (120, 20, 0.88), (120, 30, 0.73),
])
def test_chapter_profile_matches_formula_sheet_table(theta, alpha, c):
    v = chapter_profile(np.array([math.cos(math.radians(alpha))]), theta, 1.0, 0.0)[0]
    assert v == pytest.approx(c, abs=0.005)


def test_chapter_profile_axis_rim_outside():
    theta, c_max, c_min = 70.0, 0.9, 0.3
    half = math.radians(theta / 2)
    cos = np.array([1.0, math.cos(half), math.cos(half + 1e-9), -1.0])
    v = chapter_profile(cos, theta, c_max, c_min)
    np.testing.assert_allclose(v[:2], [c_max, c_min], rtol=1e-12)
    assert v[2] == 0.0 and v[3] == 0.0


def test_povray_profile_hotspot_band_and_outside():
    r, f = 20.0, 30.0
    cos = np.cos(np.radians([0.0, 19.9, 25.0, 30.1, 95.0]))
    v = povray_profile(cos, r, f, 0.0)
    assert v[0] == 1.0 and v[1] == 1.0 and v[3] == 0.0 and v[4] == 0.0
    s = (math.cos(math.radians(25)) - math.cos(math.radians(30))) / (
        math.cos(math.radians(20)) - math.cos(math.radians(30)))
    assert v[2] == pytest.approx((3 - 2 * s) * s * s, rel=1e-12)  # cubic in cos θ (§4)


def test_povray_tightness_is_a_cosine_power():
    cos = np.cos(np.radians([0.0, 30.0, 60.0]))
    np.testing.assert_allclose(povray_profile(cos, 90.0, 90.0, 4.0), cos ** 4, rtol=1e-14)
