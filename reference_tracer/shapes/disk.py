"""Disc ``n̂·(p − c) = 0, |p − c| ≤ r``: flat and two-sided, not a solid."""

from __future__ import annotations

import numpy as np

from ..vec import column, dot, normalize
from .base import BoundingSphere, Shape, direction, length, plane_side, point


class Disk(Shape):
    """A disc of centre ``center``, normal ``normal`` (normalised here) and ``radius``.

    POV-Ray's ``disc { <c>, <n>, r }`` (docs/povray-semantics.md §7). The rim is
    included (``≤ r``).
    """

    kind = "disk"
    fields = {"center": point(), "normal": direction(), "radius": length()}
    max_roots = 1
    closed = False
    convex = True
    flat = True

    def __init__(self, center, normal, radius: float):
        self.centre = column(center)
        self.n = normalize(column(normal))
        self.radius = float(radius)

    @classmethod
    def povray(cls, p, sdl):
        return (f"disc {{ {sdl.vec(p['center'])}, {sdl.vec(p['normal'])}, "
                f"{sdl.num(p['radius'])}", "")

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        oc = o - self.centre
        denom = dot(self.n, d)
        ok = denom != 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -dot(self.n, oc) / np.where(ok, denom, 1.0)
        # ray–plane t, then the in-plane offset from the centre (pbrt-v4 Disk::BasicIntersect)
        off = oc + t * d
        inside = dot(off, off) <= self.radius * self.radius
        return np.where(ok & inside, t, np.inf)[None, :]

    def separated(self, o: np.ndarray, p: np.ndarray, centre: np.ndarray,
                  radius: float) -> np.ndarray:
        """Shape.separated: every direction from ``p`` to the light crosses the plane the
        same way (``plane_side``: ``n̂·d`` of one strict sign σ) and the origin's
        numerator ``n̂·(o − c)``, computed as :meth:`roots` computes it, is 0 or of sign
        σ: then every root ``t = −n̂·(o − c) / n̂·d`` is ≤ 0 (or −0), never in ``(0, t_max)``."""
        side = plane_side(self.n, p, centre, radius)
        h = dot(self.n, o - self.centre)
        return ((side > 0) & (h >= 0.0)) | ((side < 0) & (h <= 0.0))

    def normal(self, p: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.n, p.shape)

    def refine(self, p: np.ndarray) -> np.ndarray:
        return p - dot(self.n, p - self.centre) * self.n

    def bounding_sphere(self) -> BoundingSphere:
        return BoundingSphere(self.centre, self.radius)
