"""Infinite plane ``n̂·p = offset``; its solid side is ``n̂·p < offset`` (as in POV-Ray)."""

from __future__ import annotations

import numpy as np

from ..vec import column, dot, normalize
from .base import Shape, direction, point


class Plane(Shape):
    """A plane through ``point`` with unit normal ``normal`` (normalised here)."""

    kind = "plane"
    fields = {"point": point((0.0, 0.0, 0.0)), "normal": direction()}
    max_roots = 1
    closed = True
    convex = True
    flat = True

    def __init__(self, point, normal):
        self.n = normalize(column(normal))
        self.offset = float(dot(self.n, column(point))[0])

    @classmethod
    def povray(cls, p, sdl):
        n = np.asarray(p["normal"], dtype=np.float64)
        n = n / np.linalg.norm(n)
        d = float(np.dot(n, np.asarray(p["point"], dtype=np.float64)))
        # docs/povray-semantics.md §7: n̂·p = d after POV-Ray normalises n; write n̂ to keep
        # d exact
        return f"plane {{ {sdl.vec(n)}, {sdl.num(d)}", ""

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        denom = dot(self.n, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (self.offset - dot(self.n, o)) / denom
        return np.where(denom != 0.0, t, np.inf)[None, :]

    def normal(self, p: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.n, p.shape)

    def refine(self, p: np.ndarray) -> np.ndarray:
        return p - (dot(self.n, p) - self.offset) * self.n

    def may_shadow(self, p: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
        """Only where the light's sphere is not wholly on the point's side of the plane.

        Points exactly on the plane (its own shading points) spawn their shadow rays to
        the light's side, so they count as on that side.
        """
        s_l = float(dot(self.n, centre)[0]) - self.offset
        s_p = dot(self.n, p) - self.offset
        return ~(((s_l > radius) & (s_p >= 0.0)) | ((s_l < -radius) & (s_p <= 0.0)))

    def contains(self, p: np.ndarray) -> np.ndarray:
        return dot(self.n, p) < self.offset
