"""The spotlight checks' value bound: the closed-form slope of the profile against finite
differences, its size where it matters, and the correct float32 reference passing both
spot checks with it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_spot as sp
from optics_checks.checks._imaging import REL_TOL, pixel_tolerance
from optics_checks.protocol import Subject

#: Every profile the checks render, by scene name.
ALL = {**sp.SPOTS, **sp.CHAPTER_LINEAR}


def _kinks(kind: str, shape: dict[str, float]) -> list[float]:
    """cos α where the profile's slope is discontinuous (the cone's and smoothstep's ends)."""
    if kind == "chapter":
        return [math.cos(math.radians(shape["angle"]) / 2.0)]
    shape = {**sp.POVRAY_DEFAULTS, **shape}
    return [math.cos(math.radians(shape[k])) for k in ("radius", "falloff")]


def _central_difference(kind: str, shape: dict[str, float], c: float, h: float) -> float:
    f = sp.profile(kind, shape, np.array([c - h, c + h]))
    return float(f[1] - f[0]) / (2.0 * h)


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(sorted(ALL)), c=st.floats(0.5, 0.999))
def test_slope_is_the_profile_derivative(name, c):
    kind, shape, _ = ALL[name]
    h = 1e-6
    if any(abs(c - k) < 4 * h for k in _kinks(kind, shape)):
        return  # a kink or the hard edge's jump lies inside the difference stencil
    slope = float(sp.profile_slope(kind, shape, np.array([c]))[0])
    assert slope == pytest.approx(_central_difference(kind, shape, c, h), rel=1e-5, abs=1e-6)


@pytest.mark.parametrize(("shape", "c"), [
    ({"radius": 15.0, "falloff": 35.0, "tightness": 2.0}, 0.85),   # inside the falloff ring
    ({"radius": 30.0, "falloff": 45.0, "tightness": 0.0}, 0.75),   # the defaults, ditto
    ({"radius": 22.0, "falloff": 22.0, "tightness": 8.0}, 0.95),   # hard, inside: t·cᵗ⁻¹
])
def test_slope_of_a_povray_profile_at_fixed_points(shape, c):
    got = float(sp.profile_slope("povray", shape, np.array([c]))[0])
    assert got > 0.0
    assert got == pytest.approx(_central_difference("povray", shape, c, 1e-7), rel=1e-6)


def test_slope_is_zero_outside_the_cone_and_in_a_flat_core():
    c = np.array([0.5, 0.6])  # beyond every cone's edge
    for kind, shape, _ in ALL.values():
        assert np.all(sp.profile_slope(kind, shape, c) == 0.0)
    # tightness 0 inside radius: f = 1, flat
    assert sp.profile_slope("povray", {}, np.array([0.9, 0.99]))[0] == 0.0


def test_added_bound_is_large_only_on_the_falloff_ring():
    """For a float32 renderer the slope term dominates near the soft scene's falloff edge
    (where the float32 reference's errors were 10.8 × the value-only bound) and is absent
    where the profile is flat; it scales with the declared precision."""
    from optics_checks.adapters.reference32 import Reference32Adapter

    _, cos_a = sp._geometry()
    kind, shape, _ = sp.SPOTS["povray_soft"]
    pred = sp.KD * (sp.profile(kind, shape, cos_a) * cos_a)[..., None] * np.ones(3)
    s32, s64 = Subject(Reference32Adapter()), Subject(ReferenceAdapter())
    added32 = sp.value_tolerance(s32, kind, shape, cos_a, pred) - pixel_tolerance(s32, pred)
    added64 = sp.value_tolerance(s64, kind, shape, cos_a, pred) - pixel_tolerance(s64, pred)
    ratio = added32 / (REL_TOL * np.maximum(pred, 1e-3))  # REL_TOL: 64 float32 roundings
    assert 100.0 < ratio.max() < 1000.0  # 1/(cos radius − cos falloff) = 6.8, × 6x(1 − x)/x²…
    assert np.median(ratio) == 0.0  # most of the floor is outside the cone
    # rtol: the difference of two tolerances cancels digits
    np.testing.assert_allclose(added64, added32 * 2.0**-29, rtol=1e-6, atol=1e-30)


def test_float32_reference_passes_the_spot_checks():
    from optics_checks.adapters.reference32 import Reference32Adapter

    for r in run_checks(Reference32Adapter(), ["render_spot_cone",
                                               "render_spot_chapter_profile"]):
        assert r.status == "passed", (r.name, r.message)
