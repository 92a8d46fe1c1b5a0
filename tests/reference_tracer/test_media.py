"""Rays carry their medium: nested and touching transparent solids, depth conventions."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.integrator import Integrator
from reference_tracer.pixel_sums import PixelSums
from reference_tracer.scene import parse_scene
from reference_tracer.stats import RenderStats


def _scene(objects, materials, **image):
    return parse_scene({
        "camera": {"position": [0, -10, 0], "look_at": [0, 0, 0], "up": [0, 0, 1]},
        "image": {"width": 1, "height": 1, "max_depth": 12, "min_weight": 0.0, **image},
        "materials": materials, "objects": objects, "lights": [],
    })


def follow(scene, o, d):
    """Directions and levels of one ray's descendants, generation by generation."""
    integ = Integrator(scene)
    g = integ.camera_generation(np.reshape(o, (3, 1)).astype(float),
                                np.reshape(d, (3, 1)) / np.linalg.norm(d), np.array([0]))
    path = []
    acc, stats = PixelSums(1), RenderStats()
    while g is not None and g.size:
        path.append((g.d[:, 0].copy(), int(g.level[0]), g.o[:, 0].copy()))
        g = integ.step(g, acc, 0, stats)
    return path, stats


GLASS = {"color": [1, 1, 1], "ka": 0, "kd": 0, "ks": 0, "kt": 1.0, "ior": 1.5}
WATER = {"color": [1, 1, 1], "ka": 0, "kd": 0, "ks": 0, "kt": 1.0, "ior": 1.33}


def test_nested_spheres_use_each_medium_index():
    # A glass ball inside a water ball: the ray meets air|water|glass|water|air, and
    # Snell's invariant n·sin θ holds at each interface with those indices (an
    # averaged index, as in SIMRenderer, breaks it).
    s = _scene([{"shape": "sphere", "center": [0, 0, 0], "radius": 2.0, "material": "water"},
                {"shape": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "glass"}],
               {"water": WATER, "glass": GLASS})
    path, _ = follow(s, [0.0, -10.0, 0.0], [0.07, 1.0, 0.03])
    dirs = [p[0] for p in path]
    media = [1.0, 1.33, 1.5, 1.33, 1.0]
    assert len(dirs) == 5
    for k in range(4):
        x = path[k + 1][2]  # spawned origin of the next segment: the hit point
        n = x / np.linalg.norm(x)
        lhs = media[k] * np.linalg.norm(np.cross(dirs[k], n))
        rhs = media[k + 1] * np.linalg.norm(np.cross(dirs[k + 1], n))
        assert lhs == pytest.approx(rhs, rel=1e-10), k
    # The path stays in the plane of the first ray and the centre
    plane_n = np.cross(dirs[0], [0.0, 10.0, 0.0])
    for d in dirs:
        assert abs(np.dot(d, plane_n)) < 1e-12 * np.linalg.norm(plane_n)


def test_touching_solids_refract_from_one_into_the_other():
    # Glass box x in [-1, 0] against a water box x in [0, 1]. Inside the glass at 50°
    # to the shared face: air would be past the critical angle (41.8°), water is not
    # (62.5°). The ray must go on into the water with 1.5 sin 50° = 1.33 sin θt.
    s = _scene([{"shape": "box", "center": [-0.5, 0, 0], "size": [1, 4, 4], "material": "glass"},
                {"shape": "box", "center": [0.5, 0, 0], "size": [1, 4, 4], "material": "water"}],
               {"glass": GLASS, "water": WATER}, max_depth=4)
    theta = np.radians(50.0)  # angle to the shared face's normal (x)
    d_in = np.array([np.cos(theta), 0.0, np.sin(theta)])
    # Start inside the glass: the camera position decides the initial medium.
    path, stats = follow(s, [-0.9, 0.0, -1.5], d_in)
    d_water = path[1][0]
    sin_t = np.linalg.norm(np.cross(d_water, [1, 0, 0]))
    assert d_water[0] > 0  # transmitted, not reflected
    assert 1.33 * sin_t == pytest.approx(1.5 * np.sin(theta), rel=1e-12)
    assert stats.refracted_rays >= 1


def test_glass_ball_in_air_total_internal_reflection_moves_weight_to_reflection():
    # From inside a glass box, 60° to a face is beyond the critical angle: TIR, and the
    # transmitted share (kt) goes to the reflected ray.
    s = _scene([{"shape": "box", "center": [0, 0, 0], "size": 2, "material": "glass"}],
               {"glass": GLASS}, max_depth=2)
    theta = np.radians(60.0)  # to the x = 1 face's normal
    path, stats = follow(s, [0.0, 0.0, -0.9], [np.cos(theta), 0.0, np.sin(theta)])
    assert stats.refracted_rays == 0 and stats.reflected_rays == 1
    np.testing.assert_allclose(path[1][0], [-np.cos(theta), 0, np.sin(theta)], atol=1e-15)


@pytest.mark.parametrize("convention, levels", [("chapter", [1, 2, 3]), ("povray", [1, 1, 1])])
def test_index_matched_transmission_costs_a_level_only_in_the_chapter_convention(
        convention, levels):
    clear = {"color": [1, 1, 1], "ka": 0, "kd": 0, "ks": 0, "kt": 1.0, "ior": 1.0}
    s = _scene([{"shape": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "clear"}],
               {"clear": clear}, depth_convention=convention, max_depth=3)
    path, _ = follow(s, [0.0, -10.0, 0.0], [0.0, 1.0, 0.0])
    assert [p[1] for p in path] == levels


def test_ray_past_the_depth_limit_contributes_black():
    # A mirror facing the camera reflects it back to a lit wall behind; at level 1
    # (direct light only) the mirror pixel is black, at level 2 it shows the wall.
    mats = {"mirror": {"color": [1, 1, 1], "ka": 0, "kd": 0, "ks": 0, "kr": 1.0},
            "wall": {"color": [1, 1, 1], "ka": 1.0, "kd": 0, "ks": 0}}
    objs = [{"shape": "rectangle", "corner": [-5, 0, -5], "edge1": [10, 0, 0],
             "edge2": [0, 0, 10], "material": "mirror"},
            {"shape": "sphere", "center": [0, -30, 0], "radius": 15.0, "material": "wall"}]
    from reference_tracer.render import render

    d = {"camera": {"position": [0, -10, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 10},
         "image": {"width": 3, "height": 3, "max_depth": 1, "background": [0.5, 0.5, 0.5]},
         "materials": mats, "objects": objs, "lights": [{"type": "ambient"}]}
    img1, _ = render(parse_scene(d), workers=1)
    d["image"]["max_depth"] = 2
    img2, _ = render(parse_scene(d), workers=1)
    assert np.all(img1[1, 1] == 0.0)
    np.testing.assert_allclose(img2[1, 1], [1, 1, 1])


def test_media_nested_deeper_than_the_initial_stack_are_all_recorded():
    # 12 concentric spheres (more than the initial 8 rows), each its own index: a ray
    # along a radius crosses them inward, and at sphere k goes from n_{k-1} to n_k; the
    # old fixed stack stopped recording past 8 (wrong indices, then IndexError).
    from reference_tracer.media import MEDIUM_STACK
    from reference_tracer.paths import trace_path

    n = 12
    assert n > MEDIUM_STACK
    mats = {f"m{k}": {**GLASS, "ior": 1.0 + 0.05 * (k + 1)} for k in range(n)}
    objs = [{"shape": "sphere", "center": [0, 0, 0], "radius": float(n - k), "material": f"m{k}"}
            for k in range(n)]
    path = trace_path(_scene(objs, mats), [0, -20, 0], [0, 1, 0], max_segments=40)
    iors = [1.0] + [1.0 + 0.05 * (k + 1) for k in range(n)]
    inward = [(s.n1, s.n2) for s in path[:n]]
    assert inward == list(zip(iors[:-1], iors[1:], strict=True))
    outward = [(s.n1, s.n2) for s in path[n : 2 * n]]
    assert outward == list(zip(iors[:0:-1], iors[-2::-1], strict=True))
    assert path[2 * n].event == "escape"
