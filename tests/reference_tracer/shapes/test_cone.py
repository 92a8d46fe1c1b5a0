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


def _smallest_enclosing(cone: Cone, centre: np.ndarray, radius: float) -> str | None:
    """Why (centre, radius) is not the smallest sphere holding the cone's base rim and
    apex (None when it is, to 1e-12 relative): the property the shape's bound must have."""
    base, apex = cone.base.reshape(3), cone.apex.reshape(3)
    u, v = np.linalg.svd((apex - base)[None, :])[2][1:]  # two axes across the cone
    ang = np.linspace(0.0, 2 * np.pi, 721)
    rim = base[:, None] + cone.radius * (np.outer(u, np.cos(ang)) + np.outer(v, np.sin(ang)))
    d_rim = np.linalg.norm(rim - centre[:, None], axis=0)
    d_apex = float(np.linalg.norm(apex - centre))
    far = max(float(np.max(d_rim)), d_apex)
    if far > radius * (1 + 1e-12):
        return f"a point of the cone is {far / radius - 1:.1e} outside"
    if far < radius * (1 - 1e-12):  # nothing touches it: it could shrink
        return f"the cone stays {1 - far / radius:.1e} inside"
    if cone.height > cone.radius and abs(d_apex - float(np.max(d_rim))) > 1e-12 * radius:
        return "apex and rim are not both on it: a smaller sphere exists"
    return None


CASES = [(3.0, 1.0), (1.0, 3.0), (2.0, 2.0), (1e-3, 1.0)]


def _cone(height, radius):
    return Cone((1.0, -2.0, 0.5), (1.0, -2.0 + height, 0.5), radius)


@pytest.mark.parametrize(("height", "radius"), CASES)
def test_bounding_sphere_is_the_smallest_holding_base_rim_and_apex(height, radius):
    cone = _cone(height, radius)
    s = cone.bounding_sphere()
    assert _smallest_enclosing(cone, s.centre.reshape(3), s.radius) is None


@pytest.mark.parametrize("scale", [1 - 1e-9, 1 + 1e-9])
@pytest.mark.parametrize(("height", "radius"), CASES)
def test_a_bound_off_by_1e9_is_rejected(height, radius, scale):
    # negative controls of the property above: a sphere 1e-9 too small lets the cone out,
    # one 1e-9 too large is not the smallest
    cone = _cone(height, radius)
    s = cone.bounding_sphere()
    why = _smallest_enclosing(cone, s.centre.reshape(3), s.radius * scale)
    assert why is not None and ("outside" if scale < 1 else "inside") in why


def test_the_former_midpoint_bound_is_rejected():
    # the sphere about the axis midpoint (the former bound) holds the cone but is 8 % larger
    cone = _cone(3.0, 1.0)
    mid = 0.5 * (cone.base + cone.apex).reshape(3)
    why = _smallest_enclosing(cone, mid, float(np.hypot(1.5, 1.0)))
    assert why is not None and "smaller sphere" in why
