"""Half-cylinder: the capped cylinder from ``base`` to ``top`` cut by the plane through its
axis with outward normal ``flat_normal``; the solid keeps ``f̂·(p − base) ≤ 0``.

``f̂`` is ``flat_normal``'s part perpendicular to the axis, normalised (the format accepts
a ``flat_normal`` within 1e-9 of perpendicular).
"""

from __future__ import annotations

import math

from mpmath import mp, mpf

from ..exact import axis, vadd, vcross, vdot, vec, vmul, vnorm, vsub, vunit
from .base import ShapeOracle, plane_t, quad_roots


def _frame(shape):
    """Base, unit axis, height, radius, flat normal f̂ and ê = axis × f̂ (mp)."""
    base, top, r = vec(shape["base"]), vec(shape["top"]), mpf(float(shape["radius"]))
    ax, hgt = axis(base, top)
    f = vec(shape["flat_normal"])
    f = vunit(vsub(f, vmul(vdot(f, ax), ax)))
    return base, ax, hgt, r, f, vcross(ax, f)


class HalfCylinderOracle(ShapeOracle):
    kind = "half_cylinder"
    fields = {"base": "point", "top": "point", "radius": "length", "flat_normal": "direction"}

    def frame(self, shape):
        base, ax, hgt, r, f, e = _frame(shape)
        caps = ((base, vmul(-1, ax)), (vadd(base, vmul(hgt, ax)), ax))
        return base, ax, hgt, r, f, e, r * r, 1 / r, caps

    def crossings(self, shape, o, d, frame=None):
        base, ax, hgt, r, f, e, rr, inv, caps = self.frame(shape) if frame is None else frame

        def local(t):  # (z along the axis, x along ê, y above the cut plane) of o + t d
            q = vsub(vadd(o, vmul(t, d)), base)
            return q, vdot(q, ax), vdot(q, e), vdot(q, f)

        out = []
        ob = vsub(o, base)
        op = vsub(ob, vmul(vdot(ob, ax), ax))
        dp = vsub(d, vmul(vdot(d, ax), ax))
        for t in quad_roots(vdot(dp, dp), vdot(op, dp), vdot(op, op) - rr):
            q, z, _, y = local(t)
            if 0 <= z <= hgt and y <= 0:  # the curved half of the wall
                out.append((t, vmul(inv, vsub(q, vmul(z, ax)))))
        for centre, n in caps:
            t = plane_t(o, d, centre, n)
            if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), centre)) <= r \
                    and local(t)[3] <= 0:  # a half-disc cap
                out.append((t, list(n)))
        t = plane_t(o, d, base, f)
        if t is not None:
            _, z, x, _ = local(t)
            if 0 <= z <= hgt and abs(x) <= r:  # the flat face, a rectangle in the cut plane
                out.append((t, list(f)))
        return out

    def draw(self, s, c, rng):
        # axis along a coordinate axis and flat_normal in the other two: both stay exactly
        # perpendicular after rounding to any dtype (the format requires perpendicular)
        k = int(rng.integers(3))
        a = [0.0, 0.0, 0.0]
        a[k] = 1.0
        phi = rng.uniform(0, 2 * math.pi)
        f = [0.0, 0.0, 0.0]
        f[(k + 1) % 3], f[(k + 2) % 3] = math.cos(phi), math.sin(phi)
        return {"shape": "half_cylinder", "base": [c[i] - s * a[i] for i in range(3)],
                "top": [c[i] + s * a[i] for i in range(3)], "radius": 0.6 * s,
                "flat_normal": f}

    def surface_point(self, shape, rng):
        base, ax, hgt, r, f, e = _frame(shape)
        part = rng.uniform()
        z = mpf(rng.uniform(0.1, 0.9)) * hgt
        if part < 0.25:  # the flat face
            x = mpf(rng.uniform(-0.9, 0.9)) * r
            return vadd(base, vadd(vmul(z, ax), vmul(x, e))), f
        phi = mpf(rng.uniform(0.05, 0.95)) * mp.pi  # a direction on the solid's side
        radial = vsub(vmul(mp.cos(phi), e), vmul(mp.sin(phi), f))
        if part < 0.7:  # the curved face
            return vadd(base, vadd(vmul(z, ax), vmul(r, radial))), radial
        rho = r * mpf(rng.uniform(0, 0.9))
        if rng.uniform() < 0.5:  # the top cap
            return vadd(base, vadd(vmul(hgt, ax), vmul(rho, radial))), ax
        return vadd(base, vmul(rho, radial)), vmul(-1, ax)
