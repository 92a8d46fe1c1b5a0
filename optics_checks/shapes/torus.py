"""Torus of centre ``center``, axis ``axis``, major radius ``R`` and minor radius ``r``."""

from __future__ import annotations

import math

import mpmath
from mpmath import mp, mpf

from ..exact import basis, vadd, vdot, vec, vmul, vnorm, vsub, vunit
from .base import ShapeOracle, unit_np


class TorusOracle(ShapeOracle):
    kind = "torus"
    fields = {"center": "point", "axis": "direction", "major_radius": "length",
              "minor_radius": "length"}
    spawn_points = 1  # the quartic oracle is the slowest

    def frame(self, shape) -> tuple:
        """What :meth:`quartic` needs of the shape alone, at the working precision: the
        centre, the unit axis and its in-plane frame (e1, e2), R, r and the products of
        R and r the coefficients use (computed once for many lines of one torus)."""
        c, ax = vec(shape["center"]), vunit(vec(shape["axis"]))
        big, small = mpf(float(shape["major_radius"])), mpf(float(shape["minor_radius"]))
        e1, e2 = basis(ax)
        return c, ax, e1, e2, big, big * big, small * small, 4 * big * big, 8 * big * big

    def quartic(self, shape, o, d, frame: tuple | None = None) -> tuple[list, object]:
        """Coefficients (highest degree first, leading 1) of the quartic in ``t`` whose
        real roots are the crossings of ``o + t d`` (``d`` unit, mp), and the scale
        ``1 + |o − c|`` of its roots. ``frame``: :meth:`frame` of ``shape`` at the same
        precision, when the caller has it (the same arithmetic, done once)."""
        c, ax, e1, e2, _, bb, ss, bb4, bb8 = self.frame(shape) if frame is None else frame
        oc = vsub(o, c)
        x = [vdot(oc, e1), vdot(oc, e2), vdot(oc, ax)]
        v = [vdot(d, e1), vdot(d, e2), vdot(d, ax)]
        # (|p|² + R² − r²)² = 4R²(x² + y²) along the line, in the local frame
        e = vdot(x, v)
        kk = vdot(x, x) + bb - ss
        coeffs = [mpf(1), 4 * e, 4 * e * e + 2 * kk - bb4 * (v[0] ** 2 + v[1] ** 2),
                  4 * e * kk - bb8 * (x[0] * v[0] + x[1] * v[1]),
                  kk * kk - bb4 * (x[0] ** 2 + x[1] ** 2)]
        return coeffs, 1 + vnorm(x)

    def crossings(self, shape, o, d, frame=None):
        frame = self.frame(shape) if frame is None else frame
        c, ax, big = frame[0], frame[1], frame[4]
        oc = vsub(o, c)
        coeffs, scale = self.quartic(shape, o, d, frame)
        out = []
        for z in mpmath.polyroots(coeffs[::-1], maxsteps=3000, extraprec=600, asc=True):
            if abs(mpmath.im(z)) <= mpf(10) ** (-30) * scale:
                t = mpmath.re(z)
                p = vadd(oc, vmul(t, d))
                planar = vsub(p, vmul(vdot(p, ax), ax))
                core = vmul(big / vnorm(planar), planar)
                out.append((t, vunit(vsub(p, core))))
        return out

    def draw(self, s, c, rng):
        return {"shape": "torus", "center": c.tolist(),
                "axis": unit_np(rng.normal(size=3)).tolist(), "major_radius": s,
                "minor_radius": 0.3 * s}

    def surface_point(self, shape, rng):
        c, ax = vec(shape["center"]), vunit(vec(shape["axis"]))
        big, small = mpf(shape["major_radius"]), mpf(shape["minor_radius"])
        e1, e2 = basis(ax)
        phi, psi = (mpf(x) for x in rng.uniform(0, 2 * math.pi, 2))
        radial = vadd(vmul(mp.cos(phi), e1), vmul(mp.sin(phi), e2))
        n = vadd(vmul(mp.cos(psi), radial), vmul(mp.sin(psi), ax))
        return vadd(c, vadd(vmul(big, radial), vmul(small, n))), n
