"""The Cycles and LuxCore adapters: real renderers, measured conventions, a subset of checks.

Each needs its optional extra (``[cycles]``: bpy, ``[luxcore]``: pyluxcore). Where the
package is absent the tests skip with that reason, except under CI (``CI=true``), where
scripts/test.sh installs both and a missing package is a failure. The full render group on
each renderer is in docs/peers.md (``optics-checks run --impl cycles --only render``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from production_peers import PEERS, peer_module

from optics_checks import run_checks
from optics_checks.adapters.scene_translation import Inexpressible, translate
from optics_checks.protocol import load_implementation

#: A test that renders with Cycles or LuxCore (a child process of the peers' Python, 0.3–4
#: CPU-s each) is outside the quick loop, as Mitsuba's renders are (README, Development).
RENDERS = pytest.mark.slow


@pytest.fixture(params=sorted(PEERS))
def peer(request):
    return peer_module(request.param)


def _floor_scene(light: dict, camera_z: float = 2.0) -> dict:
    return {"camera": {"position": [0, 0, camera_z], "look_at": [0, 0, 0], "up": [0, 1, 0],
                       "fov": 20.0},
            "image": {"max_depth": 2},
            "materials": {"floor": {"color": [0.5, 0.5, 0.5], "ka": 0, "kd": 1, "ks": 0}},
            "objects": [{"shape": "plane", "normal": [0, 0, 1], "point": [0, 0, 0],
                         "material": "floor"}],
            "lights": [light]}


@RENDERS
def test_point_light_unit_is_radiant_intensity(peer):
    """A Lambertian plane (ρ = 0.5) under a 1 W/sr point light at h = 2 reads ρ/π·I/h².

    The adapter's watts (Cycles) or gain (LuxCore) per W/sr was measured this way; a wrong
    factor (Cycles' 4π, or none) is off by ≥ 4×. The 2×2 centre pixels see cos θ ≥ 0.9998.
    """
    tr = translate(_floor_scene({"type": "point", "position": [0, 0, 2.0], "color": [1, 1, 1],
                                 "attenuation": [0, 0, 1]}), 16, 16, physical=True)
    img = peer.render_translation(tr, spp=16)
    expected = 0.5 / math.pi / 4.0
    assert img[7:9, 7:9].mean() == pytest.approx(expected, rel=3e-3)


@RENDERS
def test_area_light_unit_is_radiance(peer):
    """A 1×1 area light of radiance 1 at height 1 over the plane: ρ/π·E, E by Lambert's formula."""
    from optics_checks import analytic

    scene = _floor_scene({"type": "window", "center": [0, 0, 1.0], "axis1": [1, 0, 0],
                          "axis2": [0, -1, 0], "color": [1, 1, 1]}, camera_z=0.5)
    img = peer.render_translation(translate(scene, 16, 16, physical=True), spp=256)
    square = np.array([[-.5, -.5, 1], [.5, -.5, 1], [.5, .5, 1], [-.5, .5, 1]])
    expected = 0.5 / math.pi * analytic.polygon_lambert(1.0, square, [0, 0, 0], [0, 0, 1])
    assert img[7:9, 7:9].mean() == pytest.approx(expected, rel=0.02)


@RENDERS
def test_emitter_radiance_is_read_linear_and_scenes_are_deterministic(peer):
    """An emitter of 0.37 reads 0.37 (no view transform); the same scene twice is
    bit-identical on Cycles. LuxCore is not: ``batch.haltspp`` stops the engine *after*
    the count is reached, so the pass count (and each pixel's rounding) varies from run to
    run (docs/peers.md); there the two runs agree only where every sample sees the same value."""
    scene = {"camera": {"position": [0, 0, 2.0], "look_at": [0, 0, 0], "up": [0, 1, 0],
                        "fov": 40.0},
             "image": {"max_depth": 1},
             "materials": {"e": {"color": [0.37, 0.2, 0.9], "ka": 1, "kd": 0, "ks": 0},
                           "black": {"color": [0, 0, 0], "ka": 0, "kd": 0, "ks": 0}},
             "objects": [{"shape": "rectangle", "corner": [-5, -5, 0], "edge1": [10, 0, 0],
                          "edge2": [0, 10, 0], "material": "e"},
                         {"shape": "sphere", "center": [0.3, 0, 0.5], "radius": 0.2,
                          "material": "black"}],
             "lights": [{"type": "ambient", "color": [1, 1, 1]}]}
    tr = translate(scene, 24, 16)
    a, b = peer.render_translation(tr, spp=4), peer.render_translation(tr, spp=4)
    if peer.__name__.endswith("cycles"):
        assert np.array_equal(a, b)
    else:
        assert np.allclose(a[:4], b[:4], rtol=1e-6)  # the emitter rows, away from the ball
    assert np.allclose(a[0, 0], [0.37, 0.2, 0.9], rtol=1e-6)
    assert a[:, 12:].min() < 0.1  # the black ball, right of centre: the image is not mirrored


@RENDERS
@pytest.mark.parametrize("name", ["cycles", "luxcore-raster-fix"])
def test_pixel_sampling_check_passes(name):
    """One geometric check of the render group on the real renderer (the rest: docs/peers.md)."""
    peer_module(name.split("-")[0])
    (result,) = run_checks(load_implementation(name), ["render_pixel_sampling"])
    assert result.status == "passed", result.message


@RENDERS
def test_luxcore_one_pixel_vertical_shift_is_detected():
    """LuxCore's camera flips raster y as ``filmHeight − filmY − 1`` (PerspectiveCamera::
    InitRay), a one-pixel upward shift of every image: the check reports +1 px in y and, on
    the 7.3°-slanted column edge, tan 7.3° = 0.128 px in x."""
    peer_module("luxcore")
    (result,) = run_checks(load_implementation("luxcore"), ["render_pixel_sampling"])
    assert result.status == "failed"
    assert result.counterexample["axis"] == "y (rows)"
    assert result.counterexample["offset_px"] == pytest.approx(1.0, abs=0.01)


def test_chapter_shading_is_a_stated_skip(peer):
    (result,) = run_checks(load_implementation(peer.__name__.rsplit(".", 1)[1]),
                           ["render_inverse_square_cosine"])
    assert result.status == "skipped"
    assert "kd/ks shading" in result.message


def test_physical_point_light_must_fall_off_as_inverse_square():
    with pytest.raises(Inexpressible, match=r"attenuation must be \[0, 0, 1\]"):
        translate(_floor_scene({"type": "point", "position": [0, 0, 2.0],
                                "attenuation": [1, 0, 0]}), 8, 8, physical=True)
    with pytest.raises(Inexpressible, match="kd/ks shading"):
        translate(_floor_scene({"type": "point", "position": [0, 0, 2.0],
                                "attenuation": [0, 0, 1]}), 8, 8)
