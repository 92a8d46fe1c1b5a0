"""Rectangle (parallelogram) ``corner + u·edge1 + v·edge2``, u, v ∈ [0, 1]; flat, two-sided.

The chapter's mirrors are rectangles hinged on a common edge (docs/chapter-formulas.md §12).
"""

from __future__ import annotations

import numpy as np

from ..vec import column, cross, dot, norm
from .base import BoundingSphere, Shape, ShapeParameterError, plane_side, point, vector


class Rectangle(Shape):
    """A flat parallelogram; not closed (it bounds no solid)."""

    kind = "rectangle"
    fields = {"corner": point(), "edge1": vector(), "edge2": vector()}
    max_roots = 1
    closed = False
    convex = True
    flat = True

    def __init__(self, corner, edge1, edge2):
        self.corner = column(corner)
        self.e1 = column(edge1)
        self.e2 = column(edge2)
        nrm = cross(self.e1, self.e2)
        area = float(norm(nrm)[0])
        if area <= 1e-12 * float(norm(self.e1)[0] * norm(self.e2)[0]):
            raise ShapeParameterError("edge2", "must not be parallel to edge1")
        self.n = nrm / area
        self.offset = float(dot(self.n, self.corner)[0])
        # Dual basis: u = (p − corner)·g1, v = (p − corner)·g2 for p in the plane
        self.g1 = cross(self.e2, self.n) / area
        self.g2 = cross(self.n, self.e1) / area

    @classmethod
    def povray(cls, p, sdl):
        c = np.asarray(p["corner"], dtype=np.float64)
        e1 = np.asarray(p["edge1"], dtype=np.float64)
        e2 = np.asarray(p["edge2"], dtype=np.float64)
        pts = ", ".join(sdl.vec(q) for q in (c, c + e1, c + e1 + e2, c + e2, c))
        # a flat, two-sided parallelogram: a closed 4-sided polygon
        return f"polygon {{ 5, {pts}", ""

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        denom = dot(self.n, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (self.offset - dot(self.n, o)) / denom
        rel = o + np.where(np.isfinite(t), t, 0.0) * d - self.corner
        u, v = dot(rel, self.g1), dot(rel, self.g2)
        inside = (denom != 0.0) & (u >= 0.0) & (u <= 1.0) & (v >= 0.0) & (v <= 1.0)
        return np.where(inside, t, np.inf)[None, :]

    def separated(self, o: np.ndarray, p: np.ndarray, centre: np.ndarray,
                  radius: float) -> np.ndarray:
        """Shape.separated, as Disk.separated: ``n̂·d`` of one strict sign σ toward the
        whole light (``plane_side``) and the numerator ``offset − n̂·o`` of :meth:`roots`
        0 or of sign −σ, so every root ``t`` is ≤ 0 (or −0)."""
        side = plane_side(self.n, p, centre, radius)
        num = self.offset - dot(self.n, o)
        return ((side > 0) & (num <= 0.0)) | ((side < 0) & (num >= 0.0))

    def normal(self, p: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.n, p.shape)

    def refine(self, p: np.ndarray) -> np.ndarray:
        return p - (dot(self.n, p) - self.offset) * self.n

    def bounding_sphere(self) -> BoundingSphere:
        c = self.corner + 0.5 * (self.e1 + self.e2)
        r = 0.5 * float(max(norm(self.e1 + self.e2)[0], norm(self.e1 - self.e2)[0]))
        return BoundingSphere(c, r)
