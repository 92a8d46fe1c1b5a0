"""bvh.BVH.leaves against a brute-force walk of the tree, and World's column-wise bounds
against the shapes' own bounding spheres."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer import bvh
from reference_tracer.scene import parse_scene
from reference_tracer.shapes.sphere import Sphere
from reference_tracer.world import World, bounding_spheres


def _slab(o, inv, t_lo, t_hi, lo, hi):
    """(rays, boxes) enter and pass of every ray against every box, by the slab formula."""
    with np.errstate(invalid="ignore"):
        a = (lo[:, None, :] - o[:, :, None]) * inv[:, :, None]
        b = (hi[:, None, :] - o[:, :, None]) * inv[:, :, None]
    near, far = np.minimum(a, b), np.maximum(a, b)
    enter = np.fmax(np.fmax(np.fmax(np.broadcast_to(np.asarray(t_lo, float), o.shape[1])[:, None],
                                    near[0]), near[1]), near[2])
    leave = np.fmin(np.fmin(np.fmin(t_hi[:, None], far[0]), far[1]), far[2])
    return enter, enter <= leave


def _brute(tree: bvh.BVH, o, inv, t_lo, t_hi):
    """(ray, leaf, enter) of the leaves whose box and every ancestor's box the ray meets,
    holding an object; sorted by ray, then leaf."""
    n = o.shape[1]
    ok = np.ones((n, 1), dtype=bool)
    for lvl, (lo, hi) in enumerate(tree.levels):
        enter, hit = _slab(o, inv, t_lo, t_hi, lo, hi)
        parent = np.repeat(ok, 2, axis=1) if lvl else ok
        ok = parent & hit & tree.full[lvl][None, :]
    ray, leaf = np.nonzero(ok)
    return ray, leaf, enter[ray, leaf]


@st.composite
def cases(draw):
    k = draw(st.integers(1, 70))  # odd counts leave empty leaves at the end
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    c = rng.integers(-6, 7, size=(3, k)).astype(float)  # shared faces: rays in face planes
    r = rng.choice([0.5, 1.0, 1e-3], size=k)
    n = draw(st.integers(1, 60))
    o = rng.integers(-8, 9, size=(3, n)).astype(float)
    d = rng.integers(-3, 4, size=(3, n)).astype(float)
    d[0, ~d.any(axis=0)] = 1.0
    t_hi = rng.choice([np.inf, 1.0, 5.0, 0.0], size=n)
    return c - r, c + r, o, d, t_hi, draw(st.sampled_from([0.0, 0.5]))


@pytest.mark.slow  # 300 hypothesis trees
@settings(max_examples=300, deadline=None, derandomize=True)
@given(cases())
def test_leaves_are_the_brute_force_walks(case):
    lo, hi, o, d, t_hi, t_lo = case
    tree = bvh.BVH(lo, hi, leaf_size=int(np.clip(lo.shape[1] % 5, 1, 4)))
    with np.errstate(divide="ignore"):
        inv = 1.0 / d
    ray, leaf, enter = tree.leaves(o, inv, t_lo, t_hi)
    # grouped by ray, each ray's leaves left to right (the order of the two children)
    assert np.all(np.diff(ray) >= 0)
    same = np.flatnonzero(np.diff(ray) == 0)
    assert np.all(leaf[same + 1] > leaf[same])
    want = _brute(tree, o, inv, t_lo, t_hi)
    for got, exp in zip((ray, leaf, enter), want, strict=True):
        np.testing.assert_array_equal(got, exp)


def test_empty_leaves_are_never_met():
    lo = np.array([[0.0, 2.0, 4.0]] * 3)
    tree = bvh.BVH(lo, lo + 1.0, leaf_size=1)  # 3 objects in 4 leaves: the last is empty
    assert tree.n_full == [1, 2, 3]
    o = np.array([[-1.0], [0.5], [0.5]])
    ray, leaf, _ = tree.leaves(o, 1.0 / np.array([[1.0], [1e-300], [1e-300]]), 0.0,
                               np.array([np.inf]))
    assert ray.tolist() == [0] and leaf.tolist() == [0]


def test_bounds_are_the_shapes_bounding_spheres():
    data = {"camera": {"position": [0, -5, 2], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 60},
            "image": {"width": 4, "height": 4},
            "materials": {"m": {"color": [1, 1, 1]}},
            "objects": [{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
                         "material": "m"},
                        {"shape": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "m"},
                        {"shape": "box", "center": [0, 0, 1], "size": 1, "material": "m"},
                        {"shape": "torus", "center": [0, 0, 1], "axis": [0, 0, 1],
                         "major_radius": 1.0, "minor_radius": 0.25, "material": "m"}],
            "lights": [{"type": "point", "position": [0, 0, 9], "color": [1, 1, 1]}]}
    shapes = [o.shape for o in parse_scene(data).objects]
    got = bounding_spheres(shapes)
    assert got[0] is None
    for shape, b in zip(shapes[1:], got[1:], strict=True):
        bs = shape.bounding_sphere()
        np.testing.assert_array_equal(b[0], bs.centre)
        assert b[1] == bs.radius and type(b[1]) is type(bs.radius)
    assert isinstance(shapes[1], Sphere) and got[1][0] is shapes[1].centre
    assert sum(b is not None for b in got) == 3
    world = World(parse_scene(data))
    for shape, mag in zip(shapes, world.table.magnitude, strict=True):
        assert mag == shape.magnitude()
