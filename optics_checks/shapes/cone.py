"""Cone of base centre ``base``, base radius ``radius`` and apex ``apex``, capped or open."""

from __future__ import annotations

from mpmath import mpf

from ..exact import axis, vadd, vdot, vec, vmul, vnorm, vsub, vunit
from .base import ShapeOracle, quad_roots, unit_np
from .cylinder import axial_frame, cap_crossing


class ConeOracle(ShapeOracle):
    kind = "cone"
    fields = {"base": "point", "apex": "point", "radius": "length", "capped": "flag"}
    defaults = {"capped": True}

    def frame(self, shape):
        base, apex, r = vec(shape["base"]), vec(shape["apex"]), mpf(float(shape["radius"]))
        ax, hgt = axis(apex, base)
        k = r / hgt
        return base, apex, r, ax, hgt, k, k * k, vmul(k, ax), vmul(-1, ax)

    def crossings(self, shape, o, d, frame=None):
        base, apex, r, ax, hgt, k, kk, kax, up = self.frame(shape) if frame is None else frame
        # depth z below the apex along ax; the wall is |q⊥|² = k² z², 0 ≤ z ≤ H
        oa = vsub(o, apex)
        zo, dz = vdot(oa, ax), vdot(d, ax)
        op, dp = vsub(oa, vmul(zo, ax)), vsub(d, vmul(dz, ax))
        a = vdot(dp, dp) - kk * dz * dz
        b = vdot(op, dp) - kk * zo * dz
        cc = vdot(op, op) - kk * zo * zo
        out = []
        for t in quad_roots(a, b, cc):
            if 0 <= zo + t * dz <= hgt:
                q = vadd(op, vmul(t, dp))
                rho = vnorm(q)
                n = vunit(vsub(vmul(1 / rho, q), kax)) if rho > 0 else list(up)
                out.append((t, n))
        if self.value(shape, "capped"):
            out += cap_crossing(o, d, base, list(ax), r)
        return out

    def draw(self, s, c, rng):
        a = unit_np(rng.normal(size=3))
        return {"shape": "cone", "base": (c - s * a).tolist(), "apex": (c + s * a).tolist(),
                "radius": s}

    def surface_point(self, shape, rng):
        b, tip = vec(shape["base"]), vec(shape["apex"])
        ax, h, radial = axial_frame(b, tip, rng)  # ax points from the base to the apex
        r = mpf(shape["radius"])
        if rng.uniform() < 0.3:  # the base disc
            rho = r * mpf(rng.uniform(0, 0.9))
            return vadd(b, vmul(rho, radial)), vmul(-1, ax)
        k = r / h  # depth ζ below the apex: radius k ζ
        zeta = mpf(rng.uniform(0.1, 0.9)) * h
        p = vadd(tip, vadd(vmul(-zeta, ax), vmul(k * zeta, radial)))
        return p, vunit(vadd(radial, vmul(k, ax)))
