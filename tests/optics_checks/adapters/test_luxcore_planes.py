"""Infinite planes as graded meshes: why LuxCore's mirrors lost multiply reflected light.

An infinite plane stands in as a 10⁴-unit square (scene_translation.PLANE_HALF). As two
triangles, a float32 hit on it is off the plane by more than LuxCore's ray offset, and in
the two-mirror scenes of ``mirrors_image_count`` the images seen after two or more
reflections came out dim (docs/peers.md). The graded grid keeps the same square and
cuts it finely under the camera.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from production_peers import peer_module

from optics_checks.adapters.scene_translation import (
    GRADE_FIRST,
    PLANE_HALF,
    graded_knots,
    mesh,
    translate,
)
from optics_checks.checks import mirrors
from optics_checks.checks._imaging import View
from optics_checks.scenes import two_mirror_scene


def _triangle_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    return np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])


def test_graded_knots_span_the_square_finely_at_the_centre():
    k = graded_knots(PLANE_HALF)
    assert k[0] == -PLANE_HALF and k[-1] == PLANE_HALF and 0.0 in k
    assert np.all(np.diff(k) > 0)
    steps = np.diff(k)
    assert steps.min() == pytest.approx(GRADE_FIRST)
    # each cell at most twice as wide as its inner neighbour (the last one: the remainder)
    half = steps[k[:-1] >= 0]
    assert np.all(half[1:] <= 2 * half[:-1] + 1e-9)


def test_graded_plane_is_the_same_square_wound_the_same_way():
    scene = two_mirror_scene(50.0, 19.0, 20.0, max_depth=5)
    tr = translate(scene, 32, 32)
    planes = [p for _, _, p, _ in tr.objects if p.plane]
    assert len(planes) == 2 and not any(p.plane for _, _, p, _ in tr.objects if p.kind == "sphere")
    for prim in planes:
        v1, f1 = mesh(prim)
        vg, fg = mesh(prim, graded_planes=True)
        assert len(f1) == 2 and len(fg) == 2 * (graded_knots(PLANE_HALF).size - 1) ** 2
        n1, ng = _triangle_normals(v1, f1), _triangle_normals(vg, fg)
        # same total area, every triangle facing the same way, every vertex on the plane
        assert np.linalg.norm(ng, axis=1).sum() == pytest.approx(np.linalg.norm(n1, axis=1).sum())
        unit = n1[0] / np.linalg.norm(n1[0])
        assert np.all(ng @ unit > 0)
        assert np.abs((vg - v1[0]) @ unit).max() < 1e-9 * PLANE_HALF
        # the outline is the same square
        assert np.allclose(vg.min(0), v1.min(0)) and np.allclose(vg.max(0), v1.max(0))
        # the finest cells are under the camera
        centre = prim.to_world[:3, 3]
        near = np.linalg.norm(vg - centre, axis=1)
        assert np.sort(near)[1] == pytest.approx(GRADE_FIRST)


def _image_means(img: np.ndarray, theta: float, alpha: float, eye: float) -> list[float]:
    """Mean radiance over the pixels looking at the inner half radius of each copy."""
    scene = two_mirror_scene(theta, alpha, eye)
    view = View(**{k: tuple(v) if isinstance(v, list) else v
                   for k, v in scene["camera"].items()})
    p = view.floor_points(img.shape[1], img.shape[0], 0.0)
    ball = scene["objects"][2]
    means = []
    for psi in [alpha, *mirrors.images_seen_from(theta, alpha, eye)]:
        c = math.radians(psi)
        inner = np.hypot(p[..., 0] - math.cos(c), p[..., 1] - math.sin(c)) < ball["radius"] / 2
        means.append(float(img.max(axis=2)[inner].mean()))
    return means


@pytest.mark.slow  # LuxCore renders (README, Development: the quick loop skips them)
def test_luxcore_keeps_multiply_reflected_light_only_on_graded_planes():
    """The worst case of mirrors_image_count (θ = 50°, α = 19°, eye 20°: the ball and six
    copies, up to four reflections): with two triangles per mirror LuxCore loses a large
    part of the light of several copies; on the graded mirrors every copy has radiance 1.
    16 samples per pixel (a few seconds each render)."""
    lux = peer_module("luxcore")
    theta, alpha, eye = 50.0, 19.0, 20.0
    tr = translate(two_mirror_scene(theta, alpha, eye, max_depth=5), 128, 128)
    graded = lux.render_translation(tr, spp=16, raster_fix=True)
    two = lux.render_translation(tr, spp=16, raster_fix=True, graded_planes=False)
    g, t = _image_means(graded, theta, alpha, eye), _image_means(two, theta, alpha, eye)
    assert len(g) == 7
    assert min(g) > 0.97, g
    assert sum(m < 0.8 for m in t) >= 3, t
    assert mirrors.count_blobs(graded) == 7
