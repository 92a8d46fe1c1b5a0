"""The eighth round's class scenes (render_oracle's unseen-glass, matched-depth and
range-end scenes; render_area_light's Fibonacci lights and default-grid tube;
render_penumbra's default-grid window) and their controls (docs/render-checks.md,
"Rule coverage", eighth round).

The scene properties are asserted from the scenes themselves (no render); each control
fails exactly its check over the render group."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import scenes
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_oracle as ro
from reference_tracer import limits
from reference_tracer.scene import parse_scene


def _first_hits(sc: dict) -> np.ndarray:
    """The object each sub-pixel camera ray of ``sc`` meets first (−1: none)."""
    eye, dirs = ro.camera_rays(sc)
    flat = dirs.reshape(-1, 3)
    return ro.Oracle(sc).nearest(np.broadcast_to(eye, flat.shape).copy(), flat)[1]


def test_unseen_glass_scene_has_a_transmitting_object_no_camera_ray_meets():
    sc = ro.class_scenes()["oracle_unseen_glass"]
    kt = [sc["materials"][o["material"]].get("kt", 0.0) for o in sc["objects"]]
    glass = [k for k, t in enumerate(kt) if t > 0.0]
    assert glass and sc["image"]["max_depth"] >= 2
    assert not np.isin(_first_hits(sc), glass).any()


def test_matched_depth_scene_mixes_levels_in_a_generation():
    """An index-matched block in the slab under the POV-Ray depth convention, seen by the
    camera: rays through the block keep their level while their neighbours' grow."""
    sc = ro.class_scenes()["oracle_matched_depth"]
    assert sc["image"]["depth_convention"] == "povray" and sc["image"]["max_depth"] == 3
    assert sc["materials"]["block"]["ior"] == sc["materials"]["slab"]["ior"]
    pr = ro.predict(sc, ro.traced_pixels("oracle_matched_depth", sc))
    assert pr.judged.sum() >= 100


def test_boundary_scenes_take_the_documented_range_ends():
    """Every value of :data:`render_oracle.BOUNDARY` is an end of its range in
    reference_tracer/limits.py (docs/hostile-input.md), and the scenes write them."""
    low, high = ro.BOUNDARY["low"], ro.BOUNDARY["high"]
    assert set(low["attenuation"]) <= {1.0, limits.MIN_ATTENUATION}
    assert set(high["attenuation"]) == {limits.MAX_ATTENUATION}
    assert low["glass"]["ior"] == limits.MIN_IOR and high["glass"]["ior"] == limits.MAX_IOR
    assert low["chapter"]["angle"] == limits.MIN_SPOT_ANGLE_DEG
    assert high["material"]["n"] == high["povray"]["tightness"] == limits.MAX_EXPONENT
    assert high["material"]["ks"] == limits.MAX_COLOR
    assert low["material"]["n"] == limits.MIN_MAGNITUDE
    for end in ("low", "high"):
        sc = ro.class_scenes()[f"oracle_bounds_{end}"]
        profiles = {t.get("profile") for t in sc["lights"] if t["type"] == "spot"}
        assert profiles == {"chapter", "povray"}
        parse_scene(sc)  # the reader accepts every end


def test_fibonacci_points_are_the_tracers_lattice():
    """The check's lattice at the seed's shift is the reference's point set: the docs'
    definition (docs/scene-format.md, "Multi-point sources") and the tracer agree."""
    shift = np.random.default_rng(7).random(2)
    for kind, light in ra.FIB_LIGHTS.items():
        sc = scenes.scene(ra.VIEW.table(), scenes.image(ra.W, ra.H),
                          {"floor": ra.FLOOR}, [scenes.plane([0, 0, 0], [0, 0, 1], "floor")],
                          [light])
        (loaded,) = parse_scene(sc).lights
        want = ra.fibonacci_points(light, shift[None])[0]
        np.testing.assert_allclose(loaded.points.T, want, rtol=0, atol=1e-14, err_msg=kind)


def test_grid_defaults_are_the_readers():
    for kind, light in {"tube": ra.GRID_LIGHT,
                        "window": scenes.window_grid_light([0, 0, 4], [1, 0, 0], [0, 1, 0],
                                                           None, [1, 1, 1])}.items():
        assert "grid" not in light
        sc = scenes.scene(ra.VIEW.table(), scenes.image(4, 3), {"floor": ra.FLOOR},
                          [scenes.plane([0, 0, 0], [0, 0, 1], "floor")], [light])
        (loaded,) = parse_scene(sc).lights
        assert tuple(loaded.grid[:2]) == scenes.GRID_DEFAULTS[kind]


@pytest.mark.slow  # the whole render group on each control (~7 CPU-s each)
@pytest.mark.parametrize("control", rp.oracle_class_controls() + rp.area_class_controls()
                         + rp.ninth_round_controls()  # test_class_scenes_r9.py's scenes
                         + rp.eleventh_round_controls()  # test_class_scenes_r11.py's
                         + rp.thirteenth_round_controls(),  # test_class_scenes_r13.py's
                         ids=lambda c: c.name)
def test_control_fails_exactly_its_check_over_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by
