"""Spawned rays do not re-hit their own surface, at any scale (the pbrt reintersect test)."""

from __future__ import annotations

import numpy as np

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
