"""Cylinder ``|p⊥| = r, 0 ≤ z ≤ H`` about the axis from ``base`` to ``top``, capped or open."""

from __future__ import annotations

import math

from mpmath import mp, mpf

from ..exact import axis, basis, vadd, vdot, vec, vmul, vnorm, vsub
from .base import ShapeOracle, plane_t, quad_roots, unit_np


def axial_frame(b, tip, rng):
    """Unit axis ``b → tip``, its length and a random unit radial direction (mp)."""
    ax, h = axis(b, tip)
    e1, e2 = basis(ax)
    phi = mpf(rng.uniform(0, 2 * math.pi))
    return ax, h, vadd(vmul(mp.cos(phi), e1), vmul(mp.sin(phi), e2))


def cap_crossing(o, d, centre, n, r) -> list[tuple]:
    """The crossing with the disc of ``centre``, normal ``n`` and radius ``r`` (or none)."""
    t = plane_t(o, d, centre, n)
    if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), centre)) <= r:
        return [(t, n)]
    return []


class CylinderOracle(ShapeOracle):
    kind = "cylinder"
    fields = {"base": "point", "top": "point", "radius": "length", "capped": "flag"}
    defaults = {"capped": True}

    def frame(self, shape):
        base, top, r = vec(shape["base"]), vec(shape["top"]), mpf(float(shape["radius"]))
        ax, hgt = axis(base, top)
        return base, top, r, ax, hgt, r * r, 1 / r, vmul(-1, ax)

    def crossings(self, shape, o, d, frame=None):
        base, top, r, ax, hgt, rr, inv, down = self.frame(shape) if frame is None else frame
        ob = vsub(o, base)
        op = vsub(ob, vmul(vdot(ob, ax), ax))
        dp = vsub(d, vmul(vdot(d, ax), ax))
        out = []
        for t in quad_roots(vdot(dp, dp), vdot(op, dp), vdot(op, op) - rr):
            z = vdot(vadd(ob, vmul(t, d)), ax)
            if 0 <= z <= hgt:
                out.append((t, vmul(inv, vadd(op, vmul(t, dp)))))
        if self.value(shape, "capped"):
            out += cap_crossing(o, d, base, list(down), r)
            out += cap_crossing(o, d, top, list(ax), r)
        return out

    def draw(self, s, c, rng):
        a = unit_np(rng.normal(size=3))
        return {"shape": "cylinder", "base": (c - s * a).tolist(), "top": (c + s * a).tolist(),
                "radius": 0.6 * s}

    def surface_point(self, shape, rng):
        b, tip = vec(shape["base"]), vec(shape["top"])
        ax, h, radial = axial_frame(b, tip, rng)
        r = mpf(shape["radius"])
        if rng.uniform() < 0.3:  # a cap
            rho = r * mpf(rng.uniform(0, 0.9))
            top = rng.uniform() < 0.5
            return vadd(tip if top else b, vmul(rho, radial)), (ax if top else vmul(-1, ax))
        z = mpf(rng.uniform(0.1, 0.9))
        return vadd(b, vadd(vmul(z * h, ax), vmul(r, radial))), radial
