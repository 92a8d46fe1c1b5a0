"""Properties every registered shape must have, at scales 1e-8..1e8 (pbrt-v4 pExp style).

(a) each reported root ``t`` puts ``o + t d`` on the surface, to rounding;
(b) pbrt's ``TestReintersectConvex`` (shapes_test.cpp; docs/verification-methods.md §2.4):
    a ray spawned from a refined hit point into the outside hemisphere of a convex
    shape never hits that shape again.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from reference_tracer.rays import spawn
from reference_tracer.shapes import SHAPES
from reference_tracer.vec import EPS


def _unit(rng, n):
    v = rng.normal(size=(3, n))
    return v / np.linalg.norm(v, axis=0)


def _axial(p, origin, axis):
    q = p - origin
    z = np.sum(q * axis, axis=0)
    return z, np.linalg.norm(q - z * axis, axis=0)


def _seg_dist(px, py, ax, ay, bx, by):
    """Distance in the meridian plane from (px, py) to the segment a–b."""
    ux, uy = bx - ax, by - ay
    s = np.clip(((px - ax) * ux + (py - ay) * uy) / (ux * ux + uy * uy), 0.0, 1.0)
    return np.hypot(px - ax - s * ux, py - ay - s * uy)


# kind -> builder(rng, scale, centre) -> (shape, distance to the surface, extent).
# The distance functions are written independently of the shapes' own code.
def _sphere(rng, s, c):
    shape = SHAPES["sphere"](c[:, 0], s)
    return shape, lambda p: np.abs(np.linalg.norm(p - c, axis=0) - s), s


def _plane(rng, s, c):
    n = _unit(rng, 1)
    shape = SHAPES["plane"](c[:, 0], n[:, 0])
    return shape, lambda p: np.abs(np.sum((p - c) * n, axis=0)), s


def _rectangle(rng, s, c):
    e1, w = _unit(rng, 1), _unit(rng, 1)
    w -= np.sum(w * e1) * e1
    angle = rng.uniform(0.4, np.pi - 0.4)  # edges at least 23° from parallel
    e2 = s * (np.cos(angle) * e1 + np.sin(angle) * w / np.linalg.norm(w))
    e1 = s * e1
    shape = SHAPES["rectangle"]((c - 0.5 * (e1 + e2))[:, 0], e1[:, 0], e2[:, 0])
    n = np.cross(e1[:, 0], e2[:, 0])
    n = (n / np.linalg.norm(n))[:, None]
    m = np.linalg.inv(np.hstack((e1, e2, n)))  # p − c = u e1 + v e2 + z n

    def dist(p):  # plane distance, plus how far (u, v) fall outside [−½, ½] × edge
        u, v, z = m @ (p - c)
        out = np.maximum(np.abs(u) - 0.5, 0.0) + np.maximum(np.abs(v) - 0.5, 0.0)
        return np.abs(z) + s * out

    return shape, dist, s


def _box(rng, s, c):
    h = 0.5 * s * rng.uniform(0.2, 2.0, (3, 1))
    shape = SHAPES["box"](c[:, 0], 2 * h[:, 0])

    def dist(p):  # |signed distance| of a box (Quílez)
        q = np.abs(p - c) - h
        out = np.linalg.norm(np.maximum(q, 0.0), axis=0)
        return np.abs(out + np.minimum(np.max(q, axis=0), 0.0))

    return shape, dist, float(np.linalg.norm(h))


def _disk(rng, s, c):
    n = _unit(rng, 1)
    shape = SHAPES["disk"](c[:, 0], n[:, 0], s)

    def dist(p):
        z, rho = _axial(p, c, n)
        return np.hypot(z, np.maximum(rho - s, 0.0))

    return shape, dist, s


def _cyl(capped):
    def build(rng, s, c):
        a = _unit(rng, 1)
        half, r = 0.5 * s * rng.uniform(0.2, 3.0), s * rng.uniform(0.2, 2.0)
        shape = SHAPES["cylinder"]((c - half * a)[:, 0], (c + half * a)[:, 0], r, capped=capped)

        def dist(p):
            z, rho = _axial(p, c, a)
            dr, dz = rho - r, np.abs(z) - half
            if not capped:
                return np.hypot(dr, np.maximum(dz, 0.0))
            out = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
            return np.abs(out + np.minimum(np.maximum(dr, dz), 0.0))

        return shape, dist, float(np.hypot(half, r))

    return build


def _cone(capped):
    def build(rng, s, c):
        u = _unit(rng, 1)  # apex → base
        h, r = s * rng.uniform(0.2, 3.0), s * rng.uniform(0.2, 2.0)
        apex = c - 0.5 * h * u
        shape = SHAPES["cone"]((apex + h * u)[:, 0], apex[:, 0], r, capped=capped)

        def dist(p):  # meridian plane: the generator segment, and the base radius
            z, rho = _axial(p, apex, u)
            wall = _seg_dist(rho, z, 0.0, 0.0, r, h)
            if not capped:
                return wall
            return np.minimum(wall, _seg_dist(rho, z, 0.0, h, r, h))

        return shape, dist, float(np.hypot(0.5 * h, r))

    return build


def _torus(rng, s, c):
    a = _unit(rng, 1)
    small = s * rng.uniform(0.1, 0.9)
    shape = SHAPES["torus"](c[:, 0], a[:, 0], s, small)

    def dist(p):
        z, rho = _axial(p, c, a)
        return np.abs(np.hypot(rho - s, z) - small)

    return shape, dist, s + small


def _half_cyl(rng, s, c):
    a = _unit(rng, 1)
    f = np.cross(a[:, 0], _unit(rng, 1)[:, 0])[:, None]
    f = f / np.linalg.norm(f)
    half, r = 0.5 * s * rng.uniform(0.2, 3.0), s * rng.uniform(0.2, 2.0)
    shape = SHAPES["half_cylinder"]((c - half * a)[:, 0], (c + half * a)[:, 0], r, f[:, 0])

    def dist(p):  # on the boundary the largest of the three signed distances is 0
        z, rho = _axial(p, c, a)
        return np.abs(np.maximum(np.maximum(rho - r, np.abs(z) - half),
                                 np.sum((p - c) * f, axis=0)))

    return shape, dist, float(np.hypot(half, r))


BUILDERS = {
    "sphere": [_sphere],
    "half_cylinder": [_half_cyl],
    "plane": [_plane],
    "rectangle": [_rectangle],
    "box": [_box],
    "disk": [_disk],
    "cylinder": [_cyl(True), _cyl(False)],
    "cone": [_cone(True), _cone(False)],
    "torus": [_torus],
}
CASES = [(k, i) for k in SHAPES for i in range(len(BUILDERS.get(k, [None])))]
CONVEX = [("sphere", 0), ("box", 0), ("cylinder", 0), ("cone", 0),  # capped variants
          ("half_cylinder", 0), ("plane", 0), ("disk", 0), ("rectangle", 0)]


def test_every_registered_shape_has_a_builder():
    assert set(BUILDERS) == set(SHAPES)


def test_every_shape_declared_convex_is_property_tested():
    # Shadow rays skip a convex shape for its own lit points (World.occluder_masks),
    # so the flag must be backed by the reintersect property below.
    rng = np.random.default_rng(0)
    for kind, variant in CASES:
        shape = BUILDERS[kind][variant](rng, 1.0, np.zeros((3, 1)))[0]
        assert (not shape.convex) or (kind, variant) in CONVEX, (kind, variant)


def _scene(kind, variant, seed, log_scale, log_shift, n=48):
    """A random shape (scale 10^log_scale, translation ~10^log_shift) and rays at it."""
    rng = np.random.default_rng(seed)
    s = 10.0**log_scale
    # translation components ±10^U(−8, log_shift), capped at 1e6 × the scale so the
    # shape stays resolvable in float64 (pbrt draws scale and position independently,
    # but at a 1e16 ratio a cone's apex and base round to one point)
    shift = rng.choice((-1.0, 1.0), (3, 1)) * 10.0 ** rng.uniform(-8, log_shift, (3, 1))
    c = np.clip(shift, -1e6 * s, 1e6 * s)
    shape, dist, ext = BUILDERS[kind][variant](rng, s, c)
    o = c + ext * 10.0 ** rng.uniform(-1, 3, n) * _unit(rng, n)
    target = c + ext * rng.uniform(-1, 1, (3, n))
    d = target - o
    return shape, dist, o, d / np.linalg.norm(d, axis=0), ext, c


SETTINGS = settings(max_examples=25, deadline=None)
SCALE = st.floats(-8, 8)


@pytest.mark.parametrize(("kind", "variant"), CASES)
@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), log_scale=SCALE, log_shift=SCALE)
@example(seed=1, log_scale=-8.0, log_shift=8.0)
@example(seed=2, log_scale=8.0, log_shift=-8.0)
def test_roots_lie_on_the_surface(kind, variant, seed, log_scale, log_shift):
    shape, dist, o, d, ext, c = _scene(kind, variant, seed, log_scale, log_shift)
    t = shape.roots(o, d)
    assert t.shape == (shape.max_roots, o.shape[1])
    assert not np.isnan(t).any()
    assert np.array_equal(t, np.sort(t, axis=0))
    assert np.isfinite(t).any()  # rays aim inside the extent: the property is not vacuous
    for k in range(t.shape[0]):
        ok = np.isfinite(t[k])
        p = o[:, ok] + t[k, ok] * d[:, ok]
        # the point o + t d carries rounding ~ε·(|o| + |t|), the surface's position
        # ~ε·(|c| + extent); 64 ε of their sum covers the root's own few-ulp error and
        # a tangent pair accepted within √ε (a distance of ~ε·extent)
        scale = np.max(np.abs(o[:, ok]), axis=0) + np.abs(t[k, ok]) + np.max(np.abs(c)) + ext
        assert np.all(dist(p) <= 64 * EPS * scale)


@pytest.mark.parametrize(("kind", "variant"), CONVEX)
@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), log_scale=SCALE, log_shift=SCALE)
@example(seed=3, log_scale=-8.0, log_shift=8.0)
@example(seed=4, log_scale=8.0, log_shift=-8.0)
def test_spawned_rays_never_reintersect_a_convex_shape(kind, variant, seed, log_scale, log_shift):
    shape, _, o, d, _, _ = _scene(kind, variant, seed, log_scale, log_shift)
    rng = np.random.default_rng(seed + 1)
    t = shape.roots(o, d)
    assert np.isfinite(t).any()
    for k in range(t.shape[0]):  # entry and exit points both
        ok = np.isfinite(t[k])
        p = shape.refine(o[:, ok] + t[k, ok] * d[:, ok])
        n = shape.normal(p)
        for _ in range(4):
            w = _unit(rng, p.shape[1])
            w = np.where(np.sum(w * n, axis=0) < 0.0, -w, w)  # the outside hemisphere
            again = shape.roots(spawn(p, n, w), w)
            assert not np.any(np.isfinite(again) & (again > 0.0))
