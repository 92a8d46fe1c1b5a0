"""Infinite plane ``n̂·p = offset``; its solid side is ``n̂·p < offset`` (as in POV-Ray)."""

from __future__ import annotations

import numpy as np

from ..vec import column, dot, normalize
from .base import Shape


class Plane(Shape):
    """A plane through ``point`` with unit normal ``normal`` (normalised here)."""

    kind = "plane"
    max_roots = 1
    closed = True
    convex = True
    flat = True

    def __init__(self, point, normal):
        self.n = normalize(column(normal))
        self.offset = float(dot(self.n, column(point))[0])

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        denom = dot(self.n, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (self.offset - dot(self.n, o)) / denom
        return np.where(denom != 0.0, t, np.inf)[None, :]

    def normal(self, p: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.n, p.shape)

    def refine(self, p: np.ndarray) -> np.ndarray:
        return p - (dot(self.n, p) - self.offset) * self.n

    def contains(self, p: np.ndarray) -> np.ndarray:
        return dot(self.n, p) < self.offset
