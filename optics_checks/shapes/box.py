"""Axis-aligned box of centre ``center`` and edge lengths ``size`` (one or three)."""

from __future__ import annotations

from mpmath import mpf

from ..exact import vadd, vec, vmul
from .base import ShapeOracle, plane_t


class BoxOracle(ShapeOracle):
    kind = "box"
    fields = {"center": "point", "size": "size"}

    def frame(self, shape):
        c = vec(shape["center"])
        size = shape["size"]
        size = [size] * 3 if isinstance(size, int | float) else size
        h = [mpf(float(x)) / 2 for x in size]
        faces = []
        for i in range(3):  # the six faces, each a rectangle in its plane
            for sgn in (-1, 1):
                n = [mpf(0)] * 3
                n[i] = mpf(sgn)
                pt = list(c)
                pt[i] = c[i] + sgn * h[i]
                faces.append((i, n, pt))
        return c, h, faces

    def crossings(self, shape, o, d, frame=None):
        c, h, faces = self.frame(shape) if frame is None else frame
        out = []
        for i, n, pt in faces:
            t = plane_t(o, d, pt, n)
            if t is None:
                continue
            p = vadd(o, vmul(t, d))
            if all(abs(p[j] - c[j]) <= h[j] for j in range(3) if j != i):
                out.append((t, list(n)))
        return out

    def draw(self, s, c, rng):
        return {"shape": "box", "center": c.tolist(), "size": (s * rng.uniform(1, 3, 3)).tolist()}

    def surface_point(self, shape, rng):
        c, size = vec(shape["center"]), [mpf(x) / 2 for x in shape["size"]]
        i, sgn = int(rng.integers(3)), float(rng.choice([-1.0, 1.0]))
        p = [c[j] + mpf(rng.uniform(-0.9, 0.9)) * size[j] for j in range(3)]
        p[i] = c[i] + sgn * size[i]
        n = [mpf(0)] * 3
        n[i] = mpf(sgn)
        return p, n
