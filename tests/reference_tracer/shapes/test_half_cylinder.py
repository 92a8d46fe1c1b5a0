"""Half-cylinder: analytic hits and misses, the flat face, rays through the axis, normals."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.fields import SceneError
from reference_tracer.rays import spawn
from reference_tracer.scene import parse_scene
from reference_tracer.shapes import SHAPES, HalfCylinder, ShapeParameterError

EPS = float(np.finfo(np.float64).eps)
# radius 1, 0 <= z <= 3, flat face in the plane y = 0, the solid is y <= 0
HC = HalfCylinder((0.0, 0.0, 0.0), (0.0, 0.0, 3.0), 1.0, (0.0, 1.0, 0.0))


def cast(shape, o, d):
    o = np.asarray(o, dtype=float).reshape(-1, 3).T
    d = np.asarray(d, dtype=float).reshape(-1, 3).T
    return shape.roots(o, d / np.linalg.norm(d, axis=0))


def cols(*pts):
    return np.asarray(pts, dtype=float).T


def test_through_curved_and_flat_faces():
    r = cast(HC, [(0, -5, 1.5), (0, 5, 1.5), (-5, -0.5, 1.5)], [(0, 1, 0), (0, -1, 0), (1, 0, 0)])
    np.testing.assert_allclose(r[:, 0], [4, 5], rtol=4 * EPS)  # wall y = -1, then flat y = 0
    np.testing.assert_allclose(r[:, 1], [5, 6], rtol=4 * EPS)  # flat, then wall
    h = np.sqrt(0.75)
    np.testing.assert_allclose(r[:, 2], [5 - h, 5 + h], rtol=4 * EPS)  # a chord of the D


def test_misses():
    r = cast(HC, [(-5, 0.5, 1.5), (0, 0.5, -2), (-5, -0.5, 4), (0, 5, 1.5)],
             [(1, 0, 0), (0, 0, 1), (1, 0, 0), (1, 0, 0)])
    assert np.all(np.isinf(r))  # the cut-away half, above the top cap, beside the block


def test_ray_from_inside_has_one_negative_root():
    r = cast(HC, (0, -0.5, 1.5), (0, 1, 0))[:, 0]
    np.testing.assert_allclose(r, [-0.5, 0.5], rtol=4 * EPS)


def test_caps_are_half_disks():
    r = cast(HC, [(0, -0.5, -2), (0, 0.5, -2)], [(0, 0, 1), (0, 0, 1)])
    np.testing.assert_allclose(r[:, 0], [2, 5], rtol=4 * EPS)
    assert np.all(np.isinf(r[:, 1]))


def test_rays_in_the_plane_of_the_flat_face():
    # exactly in the plane: grazes the flat face between the wall crossings
    r = cast(HC, [(-5, 0, 1.5), (0, 0, -2)], [(1, 0, 0), (0, 0, 1)])
    np.testing.assert_allclose(r[:, 0], [4, 6], rtol=4 * EPS)
    np.testing.assert_allclose(r[:, 1], [2, 5], rtol=4 * EPS)  # along the axis: the caps
    # just outside the plane: a miss; just inside: a hit
    assert np.all(np.isinf(cast(HC, (-5, 1e-300, 1.5), (1, 0, 0))))
    assert np.all(np.isfinite(cast(HC, (-5, -1e-12, 1.5), (1, 0, 0))))


@pytest.mark.parametrize("deg", [0.0, 1e-7, 10.0, 45.0, 80.0, 89.9])
def test_rays_through_the_axis(deg):
    a = np.radians(deg)
    d = (np.sin(a), -np.cos(a), 0.0)
    o = (-10 * np.sin(a), 10 * np.cos(a), 1.5)  # hits the axis point (0, 0, 1.5) at t = 10
    r = cast(HC, o, d)[:, 0]
    np.testing.assert_allclose(r, [10, 11], rtol=8 * EPS, atol=8 * EPS * 10)
    p = cols(o) + r[0] * cols(d)
    np.testing.assert_allclose(HC.normal(HC.refine(p))[:, 0], [0, 1, 0], atol=0)


def test_normals_of_every_part():
    p = cols((0.3, 0, 1.5), (0, -1, 1.5), (0.6, -0.8, 2.0), (0, -0.5, 3), (0.2, -0.5, 0))
    n = HC.normal(p)
    want = cols((0, 1, 0), (0, -1, 0), (0.6, -0.8, 0), (0, 0, 1), (0, 0, -1))
    np.testing.assert_allclose(n, want, atol=1e-15)


def test_refine_projects_onto_the_surface():
    p = cols((0.3, 1e-9, 1.5), (0, -1 - 1e-9, 1.5), (0.2, -0.5, 3 + 1e-9), (1 + 1e-9, 1e-9, 1))
    q = HC.refine(p)
    np.testing.assert_allclose(q[:, 0], [0.3, 0, 1.5], atol=1e-15)
    np.testing.assert_allclose(q[:, 1], [0, -1, 1.5], atol=1e-15)
    np.testing.assert_allclose(q[:, 2], [0.2, -0.5, 3], atol=1e-15)
    assert q[1, 3] <= 0.0 and abs(np.hypot(q[0, 3], q[1, 3]) - 1.0) <= 2e-9  # onto the edge


def test_containment():
    p = cols((0, -0.5, 1.5), (0, 0.5, 1.5), (0, -1.5, 1.5), (0, -0.5, 3.5), (0, -0.5, -0.1),
             (0.5, -1e-12, 0.1))
    np.testing.assert_array_equal(HC.contains(p), [True, False, False, False, False, True])
    assert HC.closed and HC.max_roots == 2 and HC.kind == "half_cylinder"


def test_parameter_errors():
    with pytest.raises(ShapeParameterError, match="perpendicular") as e:
        HalfCylinder((0, 0, 0), (0, 0, 1), 1.0, (0, 1, 1))
    assert e.value.field == "flat_normal"
    with pytest.raises(ShapeParameterError, match="must differ"):
        HalfCylinder((0, 0, 0), (0, 0, 0), 1.0, (0, 1, 0))


def test_registered_and_loadable():
    cls = SHAPES["half_cylinder"]
    assert cls is HalfCylinder and set(cls.fields) == {"base", "top", "radius", "flat_normal"}
    obj = {"shape": "half_cylinder", "base": [0, 0, 0], "top": [0, 0, 2], "radius": 1,
           "flat_normal": [1, 0, 0], "material": "m"}
    scene = {"camera": {"position": [0, -5, 1], "look_at": [0, 0, 1]},
             "materials": {"m": {"kt": 1.0, "ior": 1.5}}, "objects": [obj]}
    assert isinstance(parse_scene(scene).objects[0].shape, HalfCylinder)
    obj["flat_normal"] = [1, 0, 1]
    with pytest.raises(SceneError, match=r"objects\[0\]\.flat_normal must be perpendicular"):
        parse_scene(scene)


def _random_block(seed, log_scale):
    rng = np.random.default_rng(seed)
    s = 10.0**log_scale
    a = rng.normal(size=3)
    a /= np.linalg.norm(a)
    f = np.cross(a, rng.normal(size=3))
    f /= np.linalg.norm(f)
    c = rng.choice((-1.0, 1.0), 3) * 10.0 ** rng.uniform(-8, log_scale + 2, 3)
    half, r = 0.5 * s * rng.uniform(0.2, 3.0), s * rng.uniform(0.2, 2.0)
    shape = HalfCylinder(c - half * a, c + half * a, r, f)

    def dist(p):  # |max of the three signed distances|: 0 exactly on the boundary
        q = p - c[:, None]
        z = a @ q
        y = f @ q
        rho = np.linalg.norm(q - np.outer(a, z), axis=0)
        return np.abs(np.maximum(np.maximum(rho - r, np.abs(z) - half), y))

    ext = float(np.hypot(half, r))
    n = 64
    u = rng.normal(size=(3, n))
    o = c[:, None] + ext * 10.0 ** rng.uniform(-1, 3, n) * u / np.linalg.norm(u, axis=0)
    target = c[:, None] + ext * rng.uniform(-1, 1, (3, n))
    d = target - o
    return shape, dist, o, d / np.linalg.norm(d, axis=0), ext, c, rng


@pytest.mark.parametrize("log_scale", [-6.0, 0.0, 6.0])
@pytest.mark.parametrize("seed", range(4))
def test_roots_on_surface_and_no_reintersection(seed, log_scale):
    shape, dist, o, d, ext, c, rng = _random_block(seed, log_scale)
    t = shape.roots(o, d)
    assert not np.isnan(t).any() and np.all(t[0] <= t[1])
    assert np.isfinite(t[0]).sum() > 8  # the test hits the block
    for k in range(2):
        ok = np.isfinite(t[k])
        p = o[:, ok] + t[k, ok] * d[:, ok]
        scale = np.max(np.abs(o[:, ok]), axis=0) + np.abs(t[k, ok]) + np.max(np.abs(c)) + ext
        assert np.all(dist(p) <= 64 * EPS * scale)
        # convex: a ray spawned into the outside hemisphere never hits the block again
        q = shape.refine(p)
        nrm = shape.normal(q)
        for _ in range(4):
            w = rng.normal(size=q.shape)
            w /= np.linalg.norm(w, axis=0)
            w = np.where(np.sum(w * nrm, axis=0) < 0.0, -w, w)
            assert not np.any(shape.roots(spawn(q, nrm, w), w) > 0.0)
