"""Infinite plane ``n̂·(p − point) = 0``; its outward side is ``n̂``."""

from __future__ import annotations

from mpmath import mpf

from ..exact import basis, vadd, vec, vmul, vnorm, vunit
from .base import ShapeOracle, plane_t, unit_np


class PlaneOracle(ShapeOracle):
    kind = "plane"
    fields = {"point": "point", "normal": "direction"}
    defaults = {"point": (0.0, 0.0, 0.0)}

    def frame(self, shape):
        return vunit(vec(shape["normal"])), vec(self.value(shape, "point"))

    def crossings(self, shape, o, d, frame=None):
        n, point = self.frame(shape) if frame is None else frame
        t = plane_t(o, d, point, n)
        return [] if t is None else [(t, list(n))]

    def draw(self, s, c, rng):
        return {"shape": "plane", "point": c.tolist(),
                "normal": unit_np(rng.normal(size=3)).tolist()}

    def surface_point(self, shape, rng):
        c = vec(shape["point"])
        n = vunit(vec(shape["normal"]))
        e1, e2 = basis(n)
        # within the scale of the (translated) plane's point
        size = mpf(10) ** rng.uniform(-3, 0) * vnorm(c)
        a, b = rng.uniform(-0.6, 0.6, 2)
        return vadd(c, vadd(vmul(size * a, e1), vmul(size * b, e2))), n
