"""Disc ``n̂·(p − c) = 0, |p − c| ≤ r`` (flat, two-sided)."""

from __future__ import annotations

from mpmath import mpf

from ..exact import basis, vadd, vec, vmul, vnorm, vsub, vunit
from .base import ShapeOracle, plane_t, unit_np


class DiskOracle(ShapeOracle):
    kind = "disk"
    fields = {"center": "point", "normal": "direction", "radius": "length"}

    def frame(self, shape):
        return vec(shape["center"]), vunit(vec(shape["normal"])), mpf(float(shape["radius"]))

    def crossings(self, shape, o, d, frame=None):
        c, n, r = self.frame(shape) if frame is None else frame
        t = plane_t(o, d, c, n)
        if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), c)) <= r:
            return [(t, list(n))]
        return []

    def draw(self, s, c, rng):
        return {"shape": "disk", "center": c.tolist(),
                "normal": unit_np(rng.normal(size=3)).tolist(), "radius": s}

    def surface_point(self, shape, rng):
        c = vec(shape["center"])
        n = vunit(vec(shape["normal"]))
        e1, e2 = basis(n)
        size = mpf(shape["radius"])
        a, b = rng.uniform(-0.6, 0.6, 2)
        return vadd(c, vadd(vmul(size * a, e1), vmul(size * b, e2))), n
