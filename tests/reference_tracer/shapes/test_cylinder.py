"""Cylinder: wall and cap hits, axis-parallel and near-axis rays, rims, open tube."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.shapes import Cylinder, ShapeParameterError

EPS = float(np.finfo(np.float64).eps)
CYL = Cylinder((0.0, 0.0, 0.0), (0.0, 0.0, 3.0), 1.0)
TUBE = Cylinder((0.0, 0.0, 0.0), (0.0, 0.0, 3.0), 1.0, capped=False)


def cast(shape, o, d):
    o = np.asarray(o, dtype=float).reshape(-1, 3).T
    d = np.asarray(d, dtype=float).reshape(-1, 3).T
    return shape.roots(o, d / np.linalg.norm(d, axis=0))


def test_side_inside_and_miss():
    r = cast(CYL, [(-5, 0, 1.5), (0, 0, 1), (-5, 1.5, 1)], [(1, 0, 0)] * 3)
    # |x| = 1 crossings; 4 ε: the origin shift to the axis adds one rounding of each t
    np.testing.assert_allclose(r[:, 0], [4, 6], rtol=4 * EPS)
    np.testing.assert_allclose(r[:, 1], [-1, 1], rtol=4 * EPS)
    assert np.all(np.isinf(r[:, 2]))
    assert CYL.closed and not TUBE.closed


def test_axis_parallel_rays_hit_caps_without_nan():
    with np.errstate(all="raise"):
        r = cast(
            CYL,
            [(0.5, 0, -2), (0.5, 0, 7), (1.5, 0, -2), (1.0, 0, -2)],
            [(0, 0, 1), (0, 0, -1), (0, 0, 1), (0, 0, 1)],
        )
    np.testing.assert_allclose(r[:, 0], [2, 5], rtol=4 * EPS)
    np.testing.assert_allclose(r[:, 1], [4, 7], rtol=4 * EPS)
    assert np.all(np.isinf(r[:, 2]))  # outside the radius: misses
    np.testing.assert_allclose(r[:, 3], [2, 5], rtol=4 * EPS)  # on the wall line: grazes
    assert np.all(np.isinf(cast(TUBE, (0.5, 0, -2), (0, 0, 1))))  # open: no wall crossing


@pytest.mark.parametrize("theta", [1e-12, 1e-9, 1e-6, 1e-3, 0.1])
def test_near_axis_rays(theta):
    d = (np.sin(theta), 0.0, np.cos(theta))
    r = cast(CYL, (0.5, 0, -2), d)[:, 0]
    t_base = 2 / np.cos(theta)
    # exits through the top cap, or through the wall at x = 1 when 0.5 + 5 tanθ > 1
    t_exit = 5 / np.cos(theta) if 0.5 + 5 * np.tan(theta) <= 1 else 0.5 / np.sin(theta)
    np.testing.assert_allclose(r, [t_base, t_exit], rtol=8 * EPS)


def test_cap_rim():
    # through the rim point (1, 0, 3) diagonally: wall and cap roots coincide there
    r = cast(CYL, (2, 0, 4), (-1, 0, -1))[:, 0]
    np.testing.assert_allclose(r, [np.sqrt(2), 3 * np.sqrt(2)], rtol=4 * EPS)
    # along the top cap's plane: grazes it, entry and exit at the wall
    np.testing.assert_allclose(cast(CYL, (-5, 0, 3), (1, 0, 0))[:, 0], [4, 6], rtol=4 * EPS)


def test_open_tube():
    r = cast(TUBE, [(-5, 0, 1.5), (0, 0, 1.5), (0, 0, 4)], [(1, 0, 0), (1, 0, 0.5), (0.2, 0, -1)])
    np.testing.assert_allclose(r[:, 0], [4, 6], rtol=4 * EPS)
    np.testing.assert_allclose(r[:, 1], [-np.sqrt(1.25), np.sqrt(1.25)], rtol=4 * EPS)
    assert np.all(np.isinf(r[:, 2]))  # in through the open top, out through the open base


def test_far_ray_and_arbitrary_axis():
    a = np.array([1.0, 2.0, 2.0]) / 3.0
    base = np.array([1.0, 1.0, 1.0])
    cyl = Cylinder(base, base + 2 * a, 0.5)
    mid = base + a
    perp = np.array([2.0, -1.0, 0.0]) / np.sqrt(5.0)  # ⟂ a
    o = mid + 1e6 * perp
    r = cast(cyl, o, -perp)[:, 0]
    # |o − mid| = 1e6 to rounding of o (ulp(1e6) ≈ 1.2e-10): 4 ε relative in t
    np.testing.assert_allclose(r, [1e6 - 0.5, 1e6 + 0.5], rtol=4 * EPS)


def test_normals_refine_contains():
    p = np.array([[1.0, 0, 1.5], [0.2, 0, 3.0], [0.2, 0, 0.0], [0, -1.0, 2.9]]).T
    np.testing.assert_allclose(CYL.normal(p).T, [[1, 0, 0], [0, 0, 1], [0, 0, -1], [0, -1, 0]])
    np.testing.assert_allclose(TUBE.normal(p[:, :1]).T, [[1, 0, 0]])
    q = CYL.refine(p * (1 + 1e-9))
    assert np.allclose(np.hypot(q[0, 0], q[1, 0]), 1.0, rtol=2 * EPS, atol=0) and q[2, 1] == 3.0
    inside = CYL.contains(np.array([[0, 0, 1], [0, 0, 3.5], [0.9, 0.3, 0.1]]).T)
    assert list(inside) == [True, False, True]


def test_degenerate_axis_rejected():
    with pytest.raises(ShapeParameterError) as e:
        Cylinder((1, 2, 3), (1, 2, 3), 1.0)
    assert e.value.field == "top"
