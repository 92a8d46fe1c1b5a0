"""Shading against hand-computed values; the coloured-shadow product; ray counts."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.render import render
from reference_tracer.scene import parse_scene


def _top_down(objects, materials, lights, width=5, height=5, **image):
    """A camera 10 above the origin looking straight down (x right, y up in the image)."""
    return parse_scene({
        "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
        "image": {"width": width, "height": height, **image},
        "materials": materials,
        "objects": objects,
        "lights": lights,
    })


FLOOR = {"shape": "plane", "normal": [0, 0, 1], "material": "floor"}


def test_centre_pixel_matches_hand_computed_blinn_phong():
    # Centre pixel sees the origin of the floor; light at (3, 0, 4): d = 5, N·L = 0.8.
    mat = {"floor": {"color": [0.5, 0.6, 0.7], "ka": 0.2, "kd": 0.8, "ks": 0.5, "n": 20}}
    light = {"type": "point", "position": [3, 0, 4], "color": [1, 0.9, 0.8],
             "attenuation": [1, 0.1, 0.02]}
    s = _top_down([FLOOR], mat, [{"type": "ambient", "color": [0.3, 0.3, 0.3]}, light])
    img, _ = render(s, workers=1)
    p = np.array([0.5, 0.6, 0.7])
    a = 1.0 / (1 + 0.1 * 5 + 0.02 * 25)  # docs/chapter-formulas.md §6
    l_hat = np.array([3, 0, 4]) / 5.0
    e = np.array([0, 0, 1.0])
    h = (e + l_hat) / np.linalg.norm(e + l_hat)
    expected = (0.2 * p * 0.3 + np.array([1, 0.9, 0.8]) * a
                * (0.8 * p * l_hat[2] + 0.5 * h[2] ** 20))
    np.testing.assert_allclose(img[2, 2], expected, rtol=1e-12)


def test_directional_light_has_no_attenuation():
    mat = {"floor": {"color": [1, 1, 1], "ka": 0.0, "kd": 1.0, "ks": 0.0}}
    light = {"type": "directional", "direction": [0, -1, -1]}
    s = _top_down([FLOOR], mat, [light])
    img, _ = render(s, workers=1)
    np.testing.assert_allclose(img, np.full_like(img, np.sqrt(0.5)), rtol=1e-12)


def _shadow_scene(filter_mode, n_spheres):
    mats = {"floor": {"color": [1, 1, 1], "ka": 0.0, "kd": 1.0, "ks": 0.0},
            "yellow": {"color": [1, 1, 0], "kt": 0.8, "ka": 0, "kd": 0, "ks": 0},
            "purple": {"color": [0.5, 0, 0.5], "kt": 0.8, "ka": 0, "kd": 0, "ks": 0}}
    spheres = [{"shape": "sphere", "center": [3, 0, 3], "radius": 0.5, "material": "yellow"},
               {"shape": "sphere", "center": [3, 0, 5], "radius": 0.5, "material": "purple"}]
    d = {
        "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
        "image": {"width": 9, "height": 9},
        "shading": {"filter": filter_mode},
        "materials": mats,
        "objects": [FLOOR, *spheres[:n_spheres]],
        "lights": [{"type": "point", "position": [3, 0, 10]}],
    }
    return parse_scene(d)


@pytest.mark.parametrize("mode, n, expected", [
    ("object", 1, [0.8, 0.8, 0.0]),  # S = kt·color, docs/chapter-formulas.md §2
    ("object", 2, [0.8 * 0.4, 0.0, 0.0]),                # S1·S2: the product rule
    ("surface", 1, [0.64, 0.64, 0.0]),                   # two crossings: S²
    ("surface", 2, [0.64 * 0.16, 0.0, 0.0]),
])
def test_coloured_shadow_is_the_filter_product(mode, n, expected):
    # The spheres sit on the vertical between the floor point (3, 0, 0) and the light;
    # (0, 2, 0) sees the light unobstructed. The shadow-ray query gives the light fraction.
    from reference_tracer.world import World

    s = _shadow_scene(mode, n)
    w = World(s)
    o = np.array([[3.0, 0.0], [0.0, 2.0], [0.0, 0.0]])  # (3, 0, 0) shadowed, (0, 2, 0) lit
    target = np.array([[3.0], [0.0], [10.0]])
    v = target - o
    dist = np.linalg.norm(v, axis=0)
    tr = w.transmittance(o, v / dist, dist, s.filter_mode)
    np.testing.assert_allclose(tr[:, 0], expected, rtol=1e-14)
    np.testing.assert_allclose(tr[:, 1], [1, 1, 1])


def test_opaque_blocker_casts_black_shadow():
    mats = {"floor": {"color": [1, 1, 1], "ka": 0.0, "kd": 1.0, "ks": 0.0},
            "wall": {"color": [1, 1, 1]}}
    blocker = {"shape": "sphere", "center": [0, 0, 5], "radius": 1, "material": "wall"}
    s = _top_down([FLOOR, blocker], mats, [{"type": "point", "position": [0, 0, 8]}])
    from reference_tracer.world import World

    tr = World(s).transmittance(np.array([[0.0], [0.0], [0.0]]), np.array([[0.0], [0], [1]]),
                                np.array([8.0]), "object")
    assert np.all(tr == 0.0)


def test_opaque_scene_spawns_no_secondary_rays():
    s = _top_down([FLOOR], {"floor": {"color": [1, 1, 1]}},
                  [{"type": "point", "position": [0, 0, 5]}], width=8, height=8)
    _, stats = render(s, workers=1)
    assert stats.camera_rays == 64
    assert stats.reflected_rays == 0 and stats.refracted_rays == 0
    assert stats.shadow_rays == 64


def test_no_shadow_ray_where_the_light_is_behind_the_surface():
    s = _top_down([FLOOR], {"floor": {"color": [1, 1, 1]}},
                  [{"type": "point", "position": [0, 0, -5]}], width=8, height=8)
    img, stats = render(s, workers=1)
    assert stats.shadow_rays == 0
    assert np.all(img == 0.0)


def test_shadowless_light_casts_no_shadow_rays():
    s = _top_down([FLOOR], {"floor": {"color": [1, 1, 1]}},
                  [{"type": "point", "position": [0, 0, 5], "shadows": False}], width=4, height=4)
    _, stats = render(s, workers=1)
    assert stats.shadow_rays == 0
