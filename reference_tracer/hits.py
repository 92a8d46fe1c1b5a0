"""The hit record: where a batch of rays first meets the scene, prepared once for shading.

:meth:`reference_tracer.world.World.intersect` builds a :class:`Hits` for the rays that
hit something: the distance, the point refined onto the surface (so its error is a few
ulps, see :class:`reference_tracer.shapes.base.Shape`), the outward geometric normal,
the normal facing the incoming ray and which side was hit, the object, and the
object's material constants as rows per hit. The integrator, the path follower
(:mod:`reference_tracer.paths`) and the golden tools all read this one record.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .rays import spawn, spawn_both
from .vec import cols, dot

if TYPE_CHECKING:
    from .world import ObjectTable


def _row(name: str, doc: str) -> cached_property:
    def get(self: Hits) -> np.ndarray:
        return cols(getattr(self.table, name), self.obj)
    get.__doc__ = doc
    return cached_property(get)


@dataclass
class Hits:
    """The first hits of N rays of a batch (structure of arrays).

    Attributes
    ----------
    ray : ndarray of int, shape (N,)
        Index in the batch of the ray each hit belongs to (the rays missing every
        object are the others).
    t : ndarray, shape (N,)
        Distance along the ray.
    point : ndarray, shape (3, N)
        Hit points, refined onto their surfaces.
    normal : ndarray, shape (3, N)
        Unit outward geometric normals.
    facing : ndarray, shape (3, N)
        The normals turned toward the incoming rays (docs/chapter-formulas.md §1): ``N`` of the
        shading formulas.
    front : ndarray of bool, shape (N,)
        The ray meets the outside of the surface (``d·normal < 0``): it enters a solid.
    obj : ndarray of int, shape (N,)
        Object index (``scene.objects[obj]``).
    table : ObjectTable
        The world's per-object constants; the material rows below index it by ``obj``.
    """

    ray: np.ndarray
    t: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    facing: np.ndarray
    front: np.ndarray
    obj: np.ndarray
    table: ObjectTable

    @property
    def size(self) -> int:
        return self.obj.shape[0]

    color = _row("color", "Object colour (3, N).")
    ka = _row("ka", "Ambient coefficient (N,).")
    kd = _row("kd", "Diffuse coefficient (N,).")
    specular = _row("ks_color", "Specular colour S_s (3, N).")
    shininess = _row("n", "Blinn exponent n (N,).")
    kr = _row("kr", "Mirror weight (N,).")
    kt = _row("kt", "Transmission weight (N,).")
    filter = _row("filter", "Filter colour S = kt·color (3, N).")
    closed = _row("closed", "The object bounds a solid (N,).")
    magnitude = _row("magnitude", "Size of the numbers the hit came from (N,), for spawning.")

    def spawn(self, d: np.ndarray, sel: np.ndarray | None = None) -> np.ndarray:
        """Origins of rays leaving the hits (all, or ``sel``) along ``d`` (:func:`rays.spawn`)."""
        if sel is None:
            return spawn(self.point, self.normal, d, self.magnitude)
        return spawn(cols(self.point, sel), cols(self.normal, sel), d, self.magnitude[sel])

    @cached_property
    def origins(self) -> np.ndarray:
        """Both spawned origins of every hit (3, 2N) (:func:`rays.spawn_both`)."""
        return spawn_both(self.point, self.normal, self.magnitude)

    def spawn_many(self, d: np.ndarray, pts: np.ndarray, side: np.ndarray | None = None
                   ) -> np.ndarray:
        """Origins of rays leaving hits ``pts`` (one entry per ray) along ``d`` (3, len(pts)):
        :func:`rays.spawn` bit for bit, picking from :attr:`origins`. ``side`` (per ray,
        optional) is +1 or −1 where the side ``d`` leaves on is already known, 0 where not.
        """
        if side is None:
            below = ~(dot(cols(self.normal, pts), d) >= 0.0)  # as spawn's side test, NaN too
        else:
            below = side < 0
            free = np.flatnonzero(side == 0)
            if free.size:
                below[free] = ~(dot(cols(self.normal, pts[free]), cols(d, free)) >= 0.0)
        return cols(self.origins, pts + self.size * below)

    @cached_property
    def lit_origin(self) -> np.ndarray:
        """Origins of shadow rays toward lit samples (``N·L̂ > 0``): they all leave on the
        side ``facing`` points to, so one spawned point per hit serves them all."""
        return self.spawn(self.facing)
