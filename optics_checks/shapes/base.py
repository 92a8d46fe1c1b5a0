"""The contract of a shape oracle, and the registry that finds them.

A shape oracle knows one shape of the scene format (the dicts of
:meth:`optics_checks.protocol.Implementation.intersect`, e.g. ``{"shape": "sphere",
"center": [...], "radius": r}``) from its definition alone, independently of any
implementation:

``kind`` and ``fields``
    The format's name and keys, in order, each with its value kind: ``point`` (a
    position), ``vector`` (a displacement, whose length matters), ``direction`` (only
    its direction matters), ``length``, ``size`` (one or three lengths) or ``flag``;
    ``defaults`` gives the optional keys. Declaring ``fields`` registers the oracle in
    :data:`ORACLES`.
``crossings(shape, o, d, frame=None)``
    Every ``(t, n)`` where the line ``o + t d`` meets the surface, with the unit outward
    normal there, in mpmath (exact inputs, :data:`~optics_checks.exact.DIGITS`
    digits). ``frame``: what ``frame(shape)`` returned at the same precision, when the
    caller asks about many lines of one shape.
``frame(shape)``
    What ``crossings`` computes of the shape alone (its centre, unit axis, ...), at the
    working precision: computed once, the same numbers as inside ``crossings``.
``draw(s, c, rng)``
    A random instance of size ~``s`` near ``c`` (float64 parameters).
``surface_point(shape, rng)``
    A random exact (mp) point on the surface and its outward unit normal: the sampler
    of the self-intersection cases (:mod:`optics_checks.stability.spawned`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from mpmath import mp

from ..exact import Vec, vdot, vsub

#: kind -> oracle instance; filled by :meth:`ShapeOracle.__init_subclass__`.
ORACLES: dict[str, ShapeOracle] = {}

#: Value kinds of :attr:`ShapeOracle.fields`.
FIELD_KINDS = ("point", "vector", "direction", "length", "size", "flag")

#: Field kinds that carry the shape's size or position (its magnitude).
SIZED = ("point", "vector", "length", "size")


class ShapeOracle:
    """Base class; subclasses set ``kind``, ``fields`` and implement the three methods."""

    kind: ClassVar[str] = "shape"
    fields: ClassVar[Mapping[str, str]] = {}
    defaults: ClassVar[Mapping[str, Any]] = {}
    #: Surface points per scale in the self-intersection sweep (fewer for costly oracles).
    spawn_points: ClassVar[int] = 2

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "fields" in vars(cls):
            bad = {k: v for k, v in cls.fields.items() if v not in FIELD_KINDS}
            if bad or cls.kind in ORACLES:
                raise TypeError(f"shape oracle {cls.kind!r}: unknown field kinds {bad} or "
                                "declared twice")
            ORACLES[cls.kind] = cls()

    @property
    def required(self) -> tuple[str, ...]:
        """The keys a shape dict must give, in order."""
        return tuple(k for k in self.fields if k not in self.defaults)

    def value(self, shape: Mapping[str, Any], key: str) -> Any:
        """``shape[key]``, or its default."""
        return shape[key] if key in shape else self.defaults[key]

    def frame(self, shape: Mapping[str, Any]) -> Any:
        """What :meth:`crossings` needs of ``shape`` alone, at the working precision
        (None: nothing)."""
        return None

    def crossings(self, shape: Mapping[str, Any], o: Vec, d: Vec, frame: Any = None
                  ) -> list[tuple]:
        raise NotImplementedError  # pragma: no cover

    def draw(self, s: float, c: np.ndarray, rng: np.random.Generator) -> dict:
        raise NotImplementedError  # pragma: no cover

    def surface_point(self, shape: Mapping[str, Any], rng: np.random.Generator
                      ) -> tuple[Vec, Vec]:
        raise NotImplementedError  # pragma: no cover


# --- exact helpers shared by the oracles --------------------------------------------------

def quad_roots(a, b_half, c) -> list:
    """Real roots of ``a t² + 2 b_half t + c`` (exact arithmetic; ``a`` may be 0)."""
    if a == 0:
        return [] if b_half == 0 else [-c / (2 * b_half)]
    disc = b_half * b_half - a * c
    if disc < 0:
        return []
    s = mp.sqrt(disc)
    return [(-b_half - s) / a, (-b_half + s) / a]


def plane_t(o: Vec, d: Vec, point: Vec, n: Vec):
    """``t`` where the line meets the plane through ``point`` with normal ``n`` (None: parallel)."""
    den = vdot(n, d)
    return None if den == 0 else vdot(n, vsub(point, o)) / den


def unit_np(v: Sequence[float]) -> np.ndarray:
    """``v/|v|`` in float64."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)
