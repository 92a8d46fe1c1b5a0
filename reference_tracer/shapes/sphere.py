"""Sphere ``|p − c| = r``."""

from __future__ import annotations

import numpy as np

from ..roots import quadratic_half_b
from ..vec import column, norm
from .base import BoundingSphere, Shape, length, point


class Sphere(Shape):
    """A sphere of centre ``centre`` and radius ``radius``.

    Notes
    -----
    The discriminant is ``r² − |o⊥|²`` with ``o⊥`` the component of ``o − c``
    perpendicular to the ray, formed as ``(r − |o⊥|)(r + |o⊥|)``. This is the
    "Precision Improvements for Ray/Sphere Intersection" form (Haines et al., Ray
    Tracing Gems ch. 7, also pbrt-v4): the textbook ``b² − c`` is exactly 0 in float64
    for an r = 0.1 sphere seen from 10⁷ units away (docs/verification-methods.md §0).
    """

    kind = "sphere"
    fields = {"center": point(), "radius": length()}
    max_roots = 2
    closed = True
    convex = True

    def __init__(self, center, radius: float):
        self.centre = column(center)
        self.radius = float(radius)

    @classmethod
    def povray(cls, p, sdl):
        return f"sphere {{ {sdl.vec(p['center'])}, {sdl.num(p['radius'])}", ""

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        oc = o - self.centre
        b_half = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2]
        perp = oc - b_half * d
        r = self.radius
        dist_perp = norm(perp)
        disc = (r - dist_perp) * (r + dist_perp)
        dist_o = norm(oc)
        c = (dist_o - r) * (dist_o + r)
        return quadratic_half_b(b_half, c, disc)

    def normal(self, p: np.ndarray) -> np.ndarray:
        return (p - self.centre) / self.radius

    def refine(self, p: np.ndarray) -> np.ndarray:
        v = p - self.centre
        return self.centre + v * (self.radius / norm(v))

    def contains(self, p: np.ndarray) -> np.ndarray:
        return norm(p - self.centre) < self.radius

    def bounding_sphere(self) -> BoundingSphere:
        return BoundingSphere(self.centre, self.radius)
