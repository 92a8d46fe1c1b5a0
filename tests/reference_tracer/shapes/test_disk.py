"""Disc: two-sided hits, rim, parallel rays, normal, projection."""

from __future__ import annotations

import numpy as np

from reference_tracer.shapes import Disk

EPS = float(np.finfo(np.float64).eps)
DISK = Disk((1.0, 2.0, 3.0), (0.0, 0.0, 2.0), 1.5)


def test_hits_from_both_sides_rim_and_miss():
    o = np.array([[1, 2, 10], [1.5, 2.5, -1], [2.5, 2, 0], [2.5 + 1e-12, 2, 0], [0, 0, 3]]).T
    d = np.array([[0, 0, -1], [0, 0, 1], [0, 0, 1], [0, 0, 1], [1, 0, 0]], dtype=float).T
    r = DISK.roots(o, d)
    assert r.shape == (1, 5) and not DISK.closed
    # exact: the plane z = 3 is 7 above and 4, 3 below; the rim x = 2.5 is included
    np.testing.assert_array_equal(r[0, :3], [7.0, 4.0, 3.0])
    assert np.isinf(r[0, 3])  # just outside the rim
    assert np.isinf(r[0, 4])  # in the disc's plane: parallel, no NaN


def test_oblique_far_ray():
    # from 1e6 away toward the point (1.7, 2.3, 3): t is the distance, to rounding
    target = np.array([1.7, 2.3, 3.0])
    o = target + 1e6 * np.array([0.6, 0.0, 0.8])
    d = (target - o) / np.linalg.norm(target - o)
    t = DISK.roots(o[:, None], d[:, None])[0, 0]
    assert abs(t - 1e6) <= 4 * EPS * 1e6


def test_normal_and_refine():
    p = np.array([[1.2, 2.1, 3.0 + 1e-9]]).T
    np.testing.assert_array_equal(DISK.normal(p)[:, 0], [0, 0, 1])
    assert DISK.refine(p)[2, 0] == 3.0
    assert DISK.bounding_sphere().radius == 1.5
