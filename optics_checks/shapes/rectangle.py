"""Parallelogram ``corner + a·edge1 + b·edge2``, ``a, b ∈ [0, 1]`` (flat, two-sided)."""

from __future__ import annotations

from mpmath import mpf

from ..exact import vadd, vcross, vdot, vec, vmul, vsub, vunit
from .base import ShapeOracle, plane_t, unit_np


class RectangleOracle(ShapeOracle):
    kind = "rectangle"
    fields = {"corner": "point", "edge1": "vector", "edge2": "vector"}

    def frame(self, shape):
        k, e1, e2 = vec(shape["corner"]), vec(shape["edge1"]), vec(shape["edge2"])
        # the Gram matrix of the edges, for the in-plane coordinates
        g11, g12, g22 = vdot(e1, e1), vdot(e1, e2), vdot(e2, e2)
        return k, e1, e2, vunit(vcross(e1, e2)), g11, g12, g22, g11 * g22 - g12 * g12

    def crossings(self, shape, o, d, frame=None):
        k, e1, e2, n, g11, g12, g22, det = self.frame(shape) if frame is None else frame
        t = plane_t(o, d, k, n)
        if t is None:
            return []
        # in-plane coordinates from the Gram matrix of the edges
        rel = vsub(vadd(o, vmul(t, d)), k)
        r1, r2 = vdot(rel, e1), vdot(rel, e2)
        a, b = (r1 * g22 - r2 * g12) / det, (r2 * g11 - r1 * g12) / det
        return [(t, list(n))] if 0 <= a <= 1 and 0 <= b <= 1 else []

    def draw(self, s, c, rng):
        e1 = unit_np(rng.normal(size=3))
        w = rng.normal(size=3)
        e2 = unit_np(w - w.dot(e1) * e1)
        return {"shape": "rectangle", "corner": (c - s * (e1 + e2)).tolist(),
                "edge1": (2 * s * e1).tolist(), "edge2": (2 * s * e2).tolist()}

    def surface_point(self, shape, rng):
        k, e1, e2 = vec(shape["corner"]), vec(shape["edge1"]), vec(shape["edge2"])
        a, b = rng.uniform(0.05, 0.95, 2)
        return vadd(k, vadd(vmul(mpf(a), e1), vmul(mpf(b), e2))), vunit(vcross(e1, e2))
