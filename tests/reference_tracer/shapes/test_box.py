"""Box: slab roots, parallel rays (±0 directions, origins on slab planes), normals."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.shapes import Box

EPS = float(np.finfo(np.float64).eps)


def rays(*pairs):
    o = np.array([p[0] for p in pairs], dtype=float).T
    d = np.array([p[1] for p in pairs], dtype=float).T
    return o, d / np.linalg.norm(d, axis=0)


BOX = Box((0.0, 0.0, 1.0), 2.0)  # the cube of docs/povray-semantics.md §7


def test_entry_exit_and_miss():
    o, d = rays(((0, -5, 1), (0, 1, 0)), ((0.5, 0.5, 5), (0, 0, -1)), ((3, 0, 1), (0, 1, 0)))
    r = BOX.roots(o, d)
    np.testing.assert_array_equal(r[:, 0], [4.0, 6.0])  # exact: (±1 − (−5))/1
    np.testing.assert_array_equal(r[:, 1], [3.0, 5.0])
    assert np.all(np.isinf(r[:, 2]))


def test_ray_from_inside_and_diagonal():
    o, d = rays(((0, 0, 1), (1, 0, 0)), ((-2, -2, -1), (1, 1, 1)))
    r = BOX.roots(o, d)
    np.testing.assert_array_equal(r[:, 0], [-1.0, 1.0])
    # enters through the corner (−1,−1,0) at t = √3, leaves at (1,1,2) at 3√3
    np.testing.assert_allclose(r[:, 1], [np.sqrt(3), 3 * np.sqrt(3)], rtol=4 * EPS)


@pytest.mark.parametrize("zero", [0.0, -0.0])
def test_parallel_rays_no_nan(zero):
    # along y with d_x = d_z = ±0: inside the x and z slabs, outside, and exactly on
    # the planes x = 1 and z = 0 (origin on a slab plane: 0·inf must not appear)
    ys = (zero, 1.0, zero)
    o = np.array([[0.0, -5, 1], [3.0, -5, 1], [1.0, -5, 0.0], [-1.0, -5, 2.0]]).T
    d = np.array([ys] * 4).T
    with np.errstate(all="raise"):
        r = BOX.roots(o, d)
    assert not np.isnan(r).any()
    np.testing.assert_array_equal(r[:, 0], [4, 6])
    assert np.all(np.isinf(r[:, 1]))
    np.testing.assert_array_equal(r[:, 2], [4, 6])  # grazing along an edge counts as a hit
    np.testing.assert_array_equal(r[:, 3], [4, 6])


def test_normals_refine_contains():
    p = np.array([[1.0, 0.2, 1.3], [-0.3, -1.0, 0.5], [0.1, 0.2, 2.0], [0.999, 0.2, 0.0]]).T
    n = BOX.normal(p)
    np.testing.assert_array_equal(n.T, [[1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    q = BOX.refine(p + 1e-9)
    np.testing.assert_array_equal(q[0, 0], 1.0)  # snapped exactly onto the face plane
    np.testing.assert_array_equal(q[2, 2], 2.0)
    assert list(BOX.contains(np.array([[0, 0, 1], [0, 0, 2.5], [0.99, -0.99, 0.01]]).T)) == [
        True,
        False,
        True,
    ]


def test_three_sizes_and_bounding_sphere():
    b = Box((1.0, 2.0, 3.0), (2.0, 4.0, 6.0))
    o, d = rays(((1, 2, -10), (0, 0, 1)), ((10, 3.9, 3), (-1, 0, 0)))
    r = b.roots(o, d)
    np.testing.assert_array_equal(r.T, [[10, 16], [8, 10]])
    s = b.bounding_sphere()
    assert s.radius == pytest.approx(np.sqrt(1 + 4 + 9))
