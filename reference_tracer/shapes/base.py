"""The contract every shape satisfies.

A shape answers three questions for a batch of rays or points, all as ``(3, N)``
float64 structure-of-arrays batches (see :mod:`reference_tracer.vec`):

``roots(o, d)``
    Every ray parameter ``t`` at which the ray ``o + t d`` (``d`` unit) crosses the
    surface, as a ``(K, N)`` array sorted ascending along axis 0 and padded with
    ``+inf`` (``K = max_roots``). Negative roots are included; callers keep the ones
    in their own ``(t_min, t_max)`` window. Nearest-hit search and the crossing count
    of coloured shadows (one filter per surface crossing) both come from this one query.
``normal(p)``
    The unit outward geometric normal at points ``p`` on the surface.
``refine(p)``
    ``p`` moved onto the surface (a projection), so that the hit point's error is a
    few ulps of ``max |p_i|`` whatever the ray's origin distance; the ray-spawning
    offset of :func:`reference_tracer.rays.spawn` is sized for that error.

``closed`` shapes bound a solid and answer ``contains(p)``; that is what carries a
medium (an index of refraction) and what lets a transparent blocker filter once per
object. ``convex`` shapes are never re-hit by a ray leaving them outward (``flat``
ones from either side): the pbrt "reintersect" property, which the tests check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class ShapeParameterError(ValueError):
    """A shape parameter that passed type checks but is geometrically invalid.

    ``field`` names the parameter, so the scene loader can report
    ``objects[3].apex must differ from base``.
    """

    def __init__(self, field: str, message: str):
        super().__init__(f"{field} {message}")
        self.field = field
        self.message = message


@dataclass(frozen=True)
class BoundingSphere:
    """Centre ``(3, 1)`` column and radius of a sphere that encloses a bounded shape."""

    centre: np.ndarray
    radius: float


class Shape:
    """Base class; subclasses set ``kind``, ``max_roots`` and ``closed``."""

    kind: str = "shape"
    max_roots: int = 2
    closed: bool = True
    #: A ray leaving the surface into the outside never meets it again: closed convex
    #: solids (from outside) and flat shapes (from either side). Lets shadow rays skip
    #: testing a shape against its own lit points.
    convex: bool = False
    flat: bool = False

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def normal(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def refine(self, p: np.ndarray) -> np.ndarray:
        """Default: the hit point as computed (shapes with a cheap projection override)."""
        return p

    def contains(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError(f"{self.kind} is not a closed shape")

    def bounding_sphere(self) -> BoundingSphere | None:
        """A sphere enclosing the shape, or None when it is unbounded (plane)."""
        return None

    def may_shadow(self, p: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray | None:
        """For an unbounded shape: which points ``p`` (3, N) it may shadow from a light
        inside the sphere (centre, radius); None when it cannot tell (test every ray).
        Bounded shapes are culled by their bounding sphere instead."""
        return None

    def magnitude(self) -> float:
        """Size of the numbers the shape's roots are computed from (its bounding sphere's
        farthest coordinate); the spawn offset covers rounding at that magnitude, not
        only at the hit point's (a point near the middle of a cylinder 1e7 long carries
        the error of coordinates near 1e7)."""
        bs = self.bounding_sphere()
        if bs is None:
            return 0.0
        return float(np.max(np.abs(bs.centre))) + bs.radius


def sort_roots(r: np.ndarray) -> np.ndarray:
    """Sort a ``(K, N)`` root stack ascending along axis 0 (NaN treated as a miss)."""
    r = np.where(np.isnan(r), np.inf, r)
    if r.shape[0] == 2:
        lo = np.minimum(r[0], r[1])
        hi = np.maximum(r[0], r[1])
        return np.stack((lo, hi))
    return np.sort(r, axis=0)
