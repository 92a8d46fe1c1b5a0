"""Spawned rays do not re-hit their own surface, at any scale (the pbrt reintersect test);
shadow-ray origins picked per hit equal spawning every ray."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.rays import spawn
from reference_tracer.shapes.cylinder import Cylinder
from reference_tracer.vec import normalize
from reference_tracer.world import first_positive


def test_long_cylinder_hit_near_its_middle_does_not_self_intersect():
    # A cylinder 2e7 long on a tilted axis: a hit point near the origin is computed
    # from coordinates near 1e7, so its error is ~eps·1e7, not eps·|p|. The spawn
    # offset must cover the shape's magnitude (Shape.magnitude), not only |p|.
    rng = np.random.default_rng(5)
    axis = normalize(np.array([[1.0], [0.7], [0.3]]))
    cyl = Cylinder(-1e7 * axis[:, 0], 1e7 * axis[:, 0], 1.0)
    n = 4000
    # Rays from outside toward random points of the side near the middle
    u = normalize(np.cross(axis[:, 0], [0.0, 0.0, 1.0])[:, None])
    v = np.cross(axis[:, 0], u[:, 0])[:, None]
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(-5, 5, n)
    target = axis * z + u * np.cos(phi) + v * np.sin(phi)
    o = target + 3.0 * (u * np.cos(phi) + v * np.sin(phi)) + normalize(rng.normal(size=(3, n)))
    d = normalize(target - o)
    t = first_positive(cyl.roots(o, d))
    hit = np.isfinite(t)
    p = cyl.refine(o[:, hit] + t[hit] * d[:, hit])
    nrm = cyl.normal(p)
    out = normalize(nrm + 0.9 * normalize(rng.normal(size=p.shape)))
    out = np.where((out * nrm).sum(axis=0) > 0, out, -out)  # into the outside hemisphere
    again = first_positive(cyl.roots(spawn(p, nrm, out, cyl.magnitude()), out))
    assert hit.sum() > 3000
    assert np.all(np.isinf(again)), f"{np.isfinite(again).sum()} rays re-hit the cylinder"


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("radius", [0.5, 3.0])
def test_shadow_origins_picked_per_hit_equal_spawning_every_ray(radius, dtype):
    # Hits.spawn_many (both offsets once per hit) and shadows._light_side (the side known
    # per hit when the light sphere is wholly on one side) give rays.spawn's origins bit
    # for bit, for lights above, below and straddling the tangent planes
    from reference_tracer.hits import Hits
    from reference_tracer.shadows import _light_side
    from reference_tracer.world import ObjectTable

    rng = np.random.default_rng(3)
    m, per = 400, 16
    p = (rng.normal(size=(3, m)) * 10.0 ** rng.integers(-3, 4, m)).astype(dtype)
    n = rng.normal(size=(3, m))
    n = (n / np.linalg.norm(n, axis=0)).astype(dtype)
    obj = np.zeros(m, dtype=np.int64)
    one = np.ones(1)
    table = ObjectTable(color=np.ones((3, 1)), ka=one, kd=one, ks_color=np.ones((3, 1)), n=one,
                        kr=one, kt=one, filter=np.ones((3, 1)), ior=one,
                        closed=np.ones(1, dtype=bool), magnitude=np.array([5.0], dtype=dtype))
    hits = Hits(np.arange(m), one.repeat(m), p, n, n, np.ones(m, dtype=bool), obj, table)
    centre = (rng.normal(size=(3, 1)) * 3).astype(dtype)
    q = centre + (radius * rng.uniform(-1, 1, (3, per)) / np.sqrt(3)).astype(dtype)
    pts = np.repeat(np.arange(m), per)
    v = q[:, np.tile(np.arange(per), m)] - p[:, pts]
    d = v / np.linalg.norm(v, axis=0)
    want = spawn(p[:, pts], n[:, pts], d, table.magnitude[0])
    assert want.dtype == dtype
    side = _light_side(hits, centre, radius)
    assert set(np.unique(side)) <= {-1, 0, 1} and np.any(side != 0)
    for got in (hits.spawn_many(d, pts), hits.spawn_many(d, pts, side[pts])):
        assert got.dtype == dtype and np.array_equal(got, want) and not np.isnan(got).any()
