"""Axis-aligned box ``max_i |p_i − c_i| / h_i = 1`` (centre ``c``, half-sizes ``h``)."""

from __future__ import annotations

import numpy as np

from ..vec import column
from .base import BoundingSphere, Shape, point, size3


class Box(Shape):
    """An axis-aligned box of centre ``center`` and edge lengths ``size``.

    ``size`` is one float (a cube) or three. POV-Ray's ``box { <a>, <b> }`` is the
    box with centre ``(a + b)/2`` and size ``|b − a|`` (docs/povray-semantics.md §7).
    """

    kind = "box"
    fields = {"center": point(), "size": size3()}
    max_roots = 2
    closed = True
    convex = True

    def __init__(self, center, size):
        self.centre = column(center)
        self.half = 0.5 * np.broadcast_to(np.asarray(size, dtype=np.float64), (3,)).reshape(3, 1)
        self.lo = self.centre - self.half
        self.hi = self.centre + self.half

    @classmethod
    def povray(cls, p, sdl):
        c = np.asarray(p["center"], dtype=np.float64)
        h = np.asarray(p["size"], dtype=np.float64) * 0.5
        return f"box {{ {sdl.vec(c - h)}, {sdl.vec(c + h)}", ""

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        # slab method (Kay & Kajiya 1986); a ray parallel to a slab (d_i = ±0) is
        # inside it for every t or for none, decided from the origin alone
        parallel = d == 0.0
        some = bool(parallel.any())  # rare: most batches skip the special case
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / (np.where(parallel, 1.0, d) if some else d)
            t_a = (self.lo - o) * inv
            t_b = (self.hi - o) * inv
        near, far = np.minimum(t_a, t_b), np.maximum(t_a, t_b)
        if some:
            inside = (o >= self.lo) & (o <= self.hi)
            inf = np.asarray(np.inf, dtype=t_a.dtype)  # keeps the render's precision
            near = np.where(parallel, np.where(inside, -inf, inf), near)
            far = np.where(parallel, np.where(inside, inf, -inf), far)
        t0 = np.max(near, axis=0)
        t1 = np.min(far, axis=0)
        hit = t0 <= t1
        return np.stack((np.where(hit, t0, np.inf), np.where(hit, t1, np.inf)))

    def _face(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Axis of the face nearest ``p`` (largest normalised distance) and its side."""
        rel = (p - self.centre) / self.half
        axis = np.argmax(np.abs(rel), axis=0)
        side = np.where(np.take_along_axis(rel, axis[None, :], axis=0)[0] >= 0.0, 1.0, -1.0)
        return axis, side

    def normal(self, p: np.ndarray) -> np.ndarray:
        axis, side = self._face(p)
        n = np.zeros(p.shape, dtype=p.dtype)
        n[axis, np.arange(p.shape[1])] = side
        return n

    def refine(self, p: np.ndarray) -> np.ndarray:
        # clamp into the box, then snap the nearest face's coordinate onto its plane
        q = np.clip(p, self.lo, self.hi)
        axis, side = self._face(q)
        cols = np.arange(p.shape[1])
        plane = np.where(side > 0.0, self.hi[axis, 0], self.lo[axis, 0])
        q[axis, cols] = plane
        return q

    def contains(self, p: np.ndarray) -> np.ndarray:
        return np.all(np.abs(p - self.centre) < self.half, axis=0)

    def bounding_sphere(self) -> BoundingSphere:
        return BoundingSphere(self.centre, float(np.linalg.norm(self.half)))
