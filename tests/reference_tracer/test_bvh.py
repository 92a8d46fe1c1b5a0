"""The BVH (bvh.py) behind World: the same hits and shadows as the linear scan, to the bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference_tracer import bvh
from reference_tracer.povray.tolerances import POV_MIN_ISECT_DEPTH, PovrayToleranceWorld
from reference_tracer.render import render
from reference_tracer.scene import parse_scene
from reference_tracer.shapes.sphere import Sphere
from reference_tracer.tree_queries import TreeQueries
from reference_tracer.world import World, first_positive

MATERIALS = {
    "matte": {"color": [0.8, 0.5, 0.2]},
    "grey_glass": {"color": [1, 1, 1], "kt": 0.5, "ior": 1.0},
    "red_glass": {"color": [1, 0.2, 0.1], "kt": 0.8, "ior": 1.0},
    "black_glass": {"color": [0, 1, 1], "kt": 0.9, "ior": 1.0},
}


def _scene(objects: list[dict], size=(16, 12)) -> dict:
    return {"camera": {"position": [0, -12, 6], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 60},
            "image": {"width": size[0], "height": size[1], "max_depth": 3},
            "materials": MATERIALS, "objects": objects,
            "lights": [{"type": "point", "position": [2, -3, 9], "color": [1, 1, 1]}]}


def _worlds(data: dict) -> tuple[World, World]:
    """The scene's world with the linear scan and with the BVH."""
    old = World.bvh_min_objects
    try:
        World.bvh_min_objects = 10**9
        linear = World(parse_scene(data))
        World.bvh_min_objects = 0
        tree = World(parse_scene(data))
    finally:
        World.bvh_min_objects = old
    assert linear.bvh is None and tree.bvh is not None
    return linear, tree


coord = st.floats(-4, 4, allow_nan=False).map(lambda x: round(x, 1))  # ties and shared faces
material = st.sampled_from(sorted(MATERIALS))


@st.composite
def objects(draw) -> list[dict]:
    """Spheres (some repeated: exact ties; some tiny or huge: degenerate bounds), boxes,
    tori (certified shadows) and a plane, in any order."""
    out = []
    for _ in range(draw(st.integers(1, 40))):
        kind = draw(st.sampled_from(["sphere", "sphere", "sphere", "same", "box", "torus"]))
        c = [draw(coord), draw(coord), draw(coord)]
        m = draw(material)
        if kind == "same" and out:
            out.append(dict(draw(st.sampled_from(out)), material=m))
        elif kind in ("sphere", "same"):
            r = draw(st.sampled_from([1e-6, 0.3, 0.5, 1.0, 40.0]))
            out.append({"shape": "sphere", "center": c, "radius": r, "material": m})
        elif kind == "box":
            out.append({"shape": "box", "center": c, "size": draw(st.sampled_from([0.5, 1.0, 2.0])),
                        "material": m})
        else:
            out.append({"shape": "torus", "center": c, "axis": [0, 0, 1], "major_radius": 1.0,
                        "minor_radius": 0.25, "material": m})
    if draw(st.booleans()):
        out.insert(draw(st.integers(0, len(out))), {"shape": "plane", "point": [0, 0, -1],
                                                     "normal": [0, 0, 1], "material": "matte"})
    return out


def _inv(d: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return 1.0 / d


def _rays(seed: int, n: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Random rays, some along the axes (zero direction components) and from face planes."""
    rng = np.random.default_rng(seed)
    o = np.round(rng.uniform(-6, 6, (3, n)), 1)
    d = rng.normal(size=(3, n))
    d[:, : n // 4] = np.eye(3)[:, rng.integers(0, 3, n // 4)] * rng.choice([-1, 1], n // 4)
    return o, d / np.linalg.norm(d, axis=0)


@pytest.mark.slow  # 60 random worlds, two traversals each
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(objects(), st.integers(0, 2**32 - 1), st.sampled_from([0.0, 1e-4]))
def test_bvh_nearest_is_the_linear_scans_to_the_bit(objs, seed, t_min):
    linear, tree = _worlds(_scene(objs))
    o, d = _rays(seed)
    t0, i0 = linear.nearest(o, d, t_min)
    t1, i1 = tree.nearest(o, d, t_min)
    np.testing.assert_array_equal(i1, i0)
    assert t1.tobytes() == t0.tobytes()


@pytest.mark.slow  # 60 random worlds, two traversals each
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(objects(), st.integers(0, 2**32 - 1), st.sampled_from(["object", "surface"]))
def test_bvh_transmittance_is_the_linear_scans_to_the_bit(objs, seed, mode):
    linear, tree = _worlds(_scene(objs))
    o, d = _rays(seed)
    t_max = np.random.default_rng(seed).uniform(0.5, 15.0, o.shape[1])
    a = linear.transmittance(o, d, t_max, mode)
    b = tree.transmittance(o, d, t_max, mode)
    assert np.broadcast_to(b, (3, o.shape[1])).tobytes() == \
        np.broadcast_to(a, (3, o.shape[1])).tobytes()


@pytest.mark.parametrize("mode", ["object", "surface"])
def test_a_filter_crossed_twice_is_the_same_on_both_paths(mode):
    # Found by the property above on an AVX-512 machine: the scan took red_glass**2 for one
    # ray ((3, 1) against one count: 0.8**2 = 0.6400000000000001), the BVH for a batch
    # (SIMD pow: 0.64). Filter powers are now products (object_tests.filter_power).
    tiny = {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1e-06,
            "material": "black_glass"}
    objs = [{"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0, 0, 1],
             "major_radius": 1.0, "minor_radius": 0.25, "material": "black_glass"}]
    objs += [dict(tiny) for _ in range(14)]
    objs += [{"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.5,
              "material": "red_glass"}]
    objs += [dict(tiny) for _ in range(9)]
    linear, tree = _worlds(_scene(objs))
    o, d = _rays(0)
    t_max = np.random.default_rng(0).uniform(0.5, 15.0, o.shape[1])
    a = np.broadcast_to(linear.transmittance(o, d, t_max, mode), (3, o.shape[1]))
    b = np.broadcast_to(tree.transmittance(o, d, t_max, mode), (3, o.shape[1]))
    assert b.tobytes() == a.tobytes()
    twice = (o[0] == -0.2) & (o[1] == -0.4) & (d[2] == 1.0)  # the ray up through the ball
    assert twice.sum() == 1
    red = 0.8 if mode == "object" else 0.8 * 0.8  # Python's product, correctly rounded
    assert a[0, twice][0] == red


def test_filter_power_is_the_product_whatever_the_batch():
    from reference_tracer.object_tests import filter_power

    rng = np.random.default_rng(5)
    s = rng.uniform(0.0, 1.0, (3, 257))
    n = rng.integers(1, 40, 257)
    whole = filter_power(s, n)
    for j in range(257):  # one column alone, and as a broadcast (3, 1) filter
        alone = filter_power(s[:, j:j + 1], n[j:j + 1])
        assert alone.tobytes() == whole[:, j:j + 1].tobytes()
        for c in range(3):
            p, base, e = 1.0, float(s[c, j]), int(n[j])
            while e:  # the same squaring in Python floats
                if e & 1:
                    p *= base
                e >>= 1
                base *= base
            assert whole[c, j] == p


def test_ties_go_to_the_lowest_index_on_both_paths():
    # three copies of one sphere: every hit is a tie, won by object 1 (the plane is 0)
    s = {"shape": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "matte"}
    objs = [{"shape": "plane", "point": [0, 0, -5], "normal": [0, 0, 1], "material": "matte"},
            s, dict(s), dict(s)]
    o = np.array([[0.0, 0.3], [0.0, 0.0], [5.0, 5.0]])
    d = np.array([[0.0, 0.0], [0.0, 0.0], [-1.0, -1.0]])
    for w in _worlds(_scene(objs)):
        t, i = w.nearest(o, d)
        assert list(i) == [1, 1] and t[0] == 4.0


def test_leaves_cover_every_hit():
    # the tree only prunes: every (ray, sphere) with a root in (0, inf) is in a leaf met
    rng = np.random.default_rng(3)
    c = rng.uniform(-10, 10, (3, 500))
    c[:, :50] = 0.0  # a pile of coincident objects: a degenerate Morton span
    r = rng.choice([1e-3, 0.5, 3.0], 500)
    grow = 1e-6 * (np.abs(c).max(axis=0) + r)
    tree = bvh.BVH(c - (r + grow), c + (r + grow))
    o, d = _rays(4, 300)
    ray, leaf, _ = tree.leaves(o, _inv(d), 0.0, np.full(300, np.inf))
    met = set(zip(ray.tolist(), leaf.tolist(), strict=True))
    leaf_of = np.empty(500, dtype=np.int64)
    for k, slots in enumerate(tree.slots):
        leaf_of[slots[slots >= 0]] = k
    hits = 0
    for j in range(500):
        t = first_positive(Sphere(c[:, j], r[j]).roots(o, d))
        for q in np.flatnonzero(t < np.inf):
            assert (q, leaf_of[j]) in met
            hits += 1
    assert hits > 100


def test_batches_split_a_level_over_the_pair_budget_and_give_the_same_pairs():
    rng = np.random.default_rng(5)
    c = rng.uniform(-3, 3, (3, 300))
    tree = bvh.BVH(c - 0.6, c + 0.6)
    o, d = _rays(6, 200)
    inv = _inv(d)
    whole = tree.leaves(o, inv, 0.0, np.full(200, np.inf))
    assert tree.leaves(o, inv, 0.0, np.full(200, np.inf), max_pairs=64) is None
    parts = list(tree.batches(o, inv, 0.0, np.full(200, np.inf), max_pairs=64))
    assert len(parts) > 1
    got = {(int(rays[a]), int(b))
           for rays, (ray, leaf, _) in parts for a, b in zip(ray, leaf, strict=True)}
    assert got == set(zip(whole[0].tolist(), whole[1].tolist(), strict=True))


def _row(n: int, materials: list[str]) -> list[dict]:
    return [{"shape": "sphere", "center": [2.0 * k, 0, 0], "radius": 0.5, "material": m}
            for k, m in zip(range(n), materials, strict=True)]


def test_an_opaque_blocker_stops_the_shadow_ray_early(monkeypatch):
    # a ray along a row of 64 opaque spheres: blocked by the first; the BVH tests far
    # fewer (ray, object) pairs than the 64 the row holds
    _, tree = _worlds(_scene(_row(64, ["matte"] * 64)))
    tested = []
    real = TreeQueries._objects

    def counting(self, *a, **k):
        got = real(self, *a, **k)
        tested.append(got[0].size)
        return got

    monkeypatch.setattr(TreeQueries, "_objects", counting)
    o, d = np.array([[-2.0], [0.0], [0.0]]), np.array([[1.0], [0.0], [0.0]])
    assert tree.transmittance(o, d, np.array([200.0]), "object")[0, 0] == 0.0
    assert 0 < sum(tested) <= 2 * bvh.LEAF_SIZE * 2


@pytest.mark.parametrize("mode", ["object", "surface"])
def test_transparent_filters_multiply_in_object_order(mode):
    # a ray through 40 filters: the product S_0·S_1·…, in index order (S² per sphere in
    # surface mode), with a coloured filter promoting the result to three rows
    mats = ["grey_glass", "red_glass"] * 20
    linear, tree = _worlds(_scene(_row(40, mats)))
    o, d = np.array([[-2.0], [0.0], [0.0]]), np.array([[1.0], [0.0], [0.0]])
    want = np.ones(3)
    for m in mats:
        s = MATERIALS[m]["kt"] * np.array(MATERIALS[m]["color"], dtype=float)
        want = want * (s if mode == "object" else s ** 2)
    for w in (linear, tree):
        got = w.transmittance(o, d, np.array([200.0]), mode)
        assert got.shape == (3, 1)
        assert got[:, 0].tobytes() == want.tobytes()


def test_threshold_decides_the_path():
    s = {"shape": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "matte"}
    n = World.bvh_min_objects
    below = World(parse_scene(_scene([dict(s, center=[k, 0, 0]) for k in range(n - 1)])))
    at = World(parse_scene(_scene([dict(s, center=[k, 0, 0]) for k in range(n)])))
    assert below.bvh is None and below.shadow_culling
    assert at.bvh is not None and not at.shadow_culling


def test_images_across_the_threshold_workers_and_tiles_are_the_same(monkeypatch):
    rng = np.random.default_rng(9)
    objs = [{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "matte"}]
    objs += [{"shape": "sphere", "center": [float(x), float(y), 0.5], "radius": 0.5,
              "material": ["matte", "red_glass"][k % 2]}
             for k, (x, y) in enumerate(rng.uniform(-5, 5, (60, 2)))]
    data = _scene(objs, size=(40, 30))
    data["lights"].append({"type": "sphere", "center": [-3, -4, 8], "radius": 1.0,
                           "samples": 4, "color": [0.5, 0.5, 0.5]})
    scene = parse_scene(data)
    monkeypatch.setattr(World, "bvh_min_objects", 10**9)
    linear = render(scene, workers=1)[0]
    monkeypatch.setattr(World, "bvh_min_objects", 0)
    assert render(scene, workers=1)[0].tobytes() == linear.tobytes()
    assert render(scene, workers=2)[0].tobytes() == linear.tobytes()


def test_tolerance_world_keeps_roots_from_min_isect_depth_on():
    # POV-Ray ignores roots below 1e-4 and keeps 1e-4 itself (docs/povray-semantics.md §7):
    # t > nextafter(1e-4, 0)
    r = np.array([[np.nextafter(POV_MIN_ISECT_DEPTH, 0.0), POV_MIN_ISECT_DEPTH]])
    t = first_positive(r.T.copy().reshape(1, 2), PovrayToleranceWorld.min_hit_distance)
    assert list(t) == [np.inf, POV_MIN_ISECT_DEPTH]
    assert not PovrayToleranceWorld.shadow_culling
