"""Cone: wall and base hits, the apex, axis-parallel and surface-parallel rays, the rim."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.shapes import Cone, ShapeParameterError

EPS = float(np.finfo(np.float64).eps)
CONE = Cone((0.0, 0.0, 0.0), (0.0, 0.0, 2.0), 1.0)  # k = r/H = 1/2
OPEN = Cone((0.0, 0.0, 0.0), (0.0, 0.0, 2.0), 1.0, capped=False)


def cast(shape, o, d):
    o = np.asarray(o, dtype=float).reshape(-1, 3).T
    d = np.asarray(d, dtype=float).reshape(-1, 3).T
    return shape.roots(o, d / np.linalg.norm(d, axis=0))


def test_side_inside_and_miss():
    r = cast(CONE, [(-5, 0, 1), (0, 0, 1), (-5, 0.6, 1), (-5, 0, -1)], [(1, 0, 0)] * 4)
    # the radius at z = 1 is 1/2; 4 ε: the origin shift adds one rounding of t
    np.testing.assert_allclose(r[:, 0], [4.5, 5.5], rtol=4 * EPS)
    np.testing.assert_allclose(r[:, 1], [-0.5, 0.5], rtol=4 * EPS)
    assert np.all(np.isinf(r[:, 2:]))  # passes beside it; below the base (lower nappe)


def test_axis_rays_through_apex_and_base():
    with np.errstate(all="raise"):
        r = cast(CONE, [(0, 0, -1), (0, 0, 5), (0.3, 0, -1)], [(0, 0, 1), (0, 0, -1), (0, 0, 1)])
    np.testing.assert_allclose(r[:, 0], [1, 3], rtol=4 * EPS)  # base cap, then the apex
    np.testing.assert_allclose(r[:, 1], [3, 5], rtol=4 * EPS)
    # parallel to the axis off it: base, then the wall where 0.3 = (2 − z)/2, z = 1.4
    np.testing.assert_allclose(r[:, 2], [1, 2.4], rtol=4 * EPS)
    # open: the axis ray only touches the apex (a double root there)
    np.testing.assert_allclose(cast(OPEN, (0, 0, -1), (0, 0, 1))[:, 0], [3, 3], rtol=4 * EPS)


def test_rays_through_apex():
    n = np.sqrt(1.04)
    # steeper than the cone: in at the apex, out through the base at x = −0.4
    r = cast(CONE, (0.6, 0, 5), (-0.2, 0, -1))[:, 0]
    np.testing.assert_allclose(r, [3 * n, 5 * n], rtol=4 * EPS)
    # shallower than the cone: it only touches the apex; any root reported is there
    r = cast(CONE, (-5, 0, 2), (1, 0, 0))[:, 0]
    assert np.all(np.isinf(r) | (np.abs(r - 5) <= 8 * EPS * 5))


def test_ray_parallel_to_a_surface_line():
    # direction of the generator from the apex to the rim point (1, 0, 0): A = 0
    g = np.array([0.5, 0.0, -1.0])
    s = np.sqrt(1.25)
    r = cast(CONE, (0, 0, 1), g)[:, 0]
    # back to the wall at (−0.25, 0, 1.5), forward to the base at (0.5, 0, 0)
    np.testing.assert_allclose(r, [-0.5 * s, s], rtol=8 * EPS)
    r = cast(OPEN, (0, 0, 1), g)[:, 0]
    np.testing.assert_allclose(r[0], -0.5 * s, rtol=8 * EPS)
    assert np.isinf(r[1])  # the open base
    # the same line shifted outside, parallel to the generator: never reaches the wall
    assert np.all(np.isinf(cast(CONE, (2, 0, 1), g)))


def test_base_rim_and_far_ray():
    # in at the rim point (1, 0, 0), out through the wall at (−1/3, 0, 4/3)
    r = cast(CONE, (2, 0, -1), (-1, 0, 1))[:, 0]
    np.testing.assert_allclose(r, [np.sqrt(2), 7 * np.sqrt(2) / 3], rtol=4 * EPS)
    r = cast(CONE, (-1e6, 0, 1), (1, 0, 0))[:, 0]
    np.testing.assert_allclose(r, [1e6 - 0.5, 1e6 + 0.5], rtol=4 * EPS)


def test_normals_refine_contains():
    p = np.array([[0.5, 0, 1], [0.3, 0, 0.0], [0, -0.25, 1.5]]).T
    s = np.sqrt(1.25)
    np.testing.assert_allclose(
        CONE.normal(p).T, [[1 / s, 0, 0.5 / s], [0, 0, -1], [0, -1 / s, 0.5 / s]], atol=EPS
    )
    q = CONE.refine(p * (1 + 1e-9))
    assert np.allclose(np.hypot(q[0], q[1])[[0, 2]], (2 - q[2, [0, 2]]) / 2, rtol=4 * EPS)
    assert q[2, 1] == 0.0
    inside = CONE.contains(np.array([[0, 0, 1], [0.6, 0, 1], [0, 0, -0.1]]).T)
    assert list(inside) == [True, False, False]


def test_degenerate_apex_rejected():
    with pytest.raises(ShapeParameterError, match="apex must differ from base"):
        Cone((0, 0, 0), (0, 0, 0), 1.0)


@pytest.mark.parametrize(("height", "radius"), [(3.0, 1.0), (1.0, 3.0), (2.0, 2.0), (1e-3, 1.0)])
def test_bounding_sphere_is_the_smallest_holding_base_rim_and_apex(height, radius):
    cone = Cone((1.0, -2.0, 0.5), (1.0, -2.0 + height, 0.5), radius)
    s = cone.bounding_sphere()
    c = s.centre.reshape(3)
    ang = np.linspace(0.0, 2 * np.pi, 721)
    rim = np.stack((1.0 + radius * np.cos(ang), np.full_like(ang, -2.0),
                    0.5 + radius * np.sin(ang)))
    d_rim = np.linalg.norm(rim - c[:, None], axis=0)
    d_apex = np.linalg.norm(np.array([1.0, -2.0 + height, 0.5]) - c)
    assert np.all(d_rim <= s.radius * (1 + 1e-12)) and d_apex <= s.radius * (1 + 1e-12)
    # the smallest: the rim touches it, and so does the apex unless the rim's own
    # sphere already holds it
    assert np.max(d_rim) == pytest.approx(s.radius, rel=1e-12)
    if height > radius:
        assert d_apex == pytest.approx(s.radius, rel=1e-12)
        assert s.radius < np.hypot(0.5 * height, radius)
