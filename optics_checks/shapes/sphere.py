"""Sphere ``|p − c| = r``."""

from __future__ import annotations

from mpmath import mpf

from ..exact import vadd, vdot, vec, vmul, vsub, vunit
from .base import ShapeOracle, quad_roots


class SphereOracle(ShapeOracle):
    kind = "sphere"
    fields = {"center": "point", "radius": "length"}

    def frame(self, shape):
        c, r = vec(shape["center"]), mpf(float(shape["radius"]))
        return c, r * r, 1 / r

    def crossings(self, shape, o, d, frame=None):
        c, rr, inv = self.frame(shape) if frame is None else frame
        oc = vsub(o, c)
        return [(t, vmul(inv, vsub(vadd(o, vmul(t, d)), c)))
                for t in quad_roots(mpf(1), vdot(oc, d), vdot(oc, oc) - rr)]

    def draw(self, s, c, rng):
        return {"shape": "sphere", "center": c.tolist(), "radius": s}

    def surface_point(self, shape, rng):
        c, r = vec(shape["center"]), mpf(shape["radius"])
        n = vunit(vec(rng.normal(size=3)))
        return vadd(c, vmul(r, n)), n
