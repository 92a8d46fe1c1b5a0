"""Independent shape oracles, one module per shape of the scene format.

Each module defines a :class:`~optics_checks.shapes.base.ShapeOracle` subclass that knows
its shape from the definition alone (mpmath crossings, random instances, exact surface
points); importing this package imports every module and each oracle registers itself in
:data:`ORACLES` under its ``kind``. Nothing here imports an implementation. Adding a shape
to the format is one module here (docs/adding-a-shape.md); ``tests/test_shape_registry.py``
fails while a tracer shape has none.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from mpmath import mp, mpf

from ..exact import DIGITS, Vec, vdot, vec, vunit
from .base import FIELD_KINDS, ORACLES, SIZED, ShapeOracle

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")


def oracle(kind: str) -> ShapeOracle:
    """The oracle of a shape kind; ``ValueError`` naming the known kinds when there is none."""
    try:
        return ORACLES[kind]
    except KeyError:
        raise ValueError(f"no oracle for shape {kind!r} (known: {', '.join(sorted(ORACLES))})"
                         ) from None


def crossings(shape: Mapping[str, Any], o: Vec, d: Vec, frame: Any = None) -> list[tuple]:
    """Every ``(t, n)`` where ``o + t d`` meets ``shape``'s surface (``d`` unit, mp).

    Any order, duplicates possible; ``n`` is the unit outward normal. ``frame``: the
    oracle's ``frame(shape)`` at the same precision, or None (computed here).
    """
    spec = oracle(shape["shape"])
    # (an oracle written before frames takes three arguments: its frame is None)
    return spec.crossings(shape, o, d) if frame is None else spec.crossings(shape, o, d, frame)


def frames(shapes: Sequence[Mapping[str, Any]]) -> list[Any]:
    """The oracles' ``frame`` of each shape at :data:`DIGITS`, for :func:`nearest` asked
    about many rays of the same shapes (each shape's own arithmetic, done once)."""
    with mp.workdps(DIGITS):
        return [oracle(s["shape"]).frame(s) for s in shapes]


def nearest(shapes: Sequence[Mapping[str, Any]], o: Sequence[float] | Vec,
            d: Sequence[float] | Vec, t_min=0, frames: Sequence[Any] | None = None
            ) -> tuple[float, float]:
    """Nearest crossing ``t > t_min`` over ``shapes`` and ``|cos|`` there (``inf``, 1 if none).

    ``o`` may be an exact mp point (a surface point); ``d`` is normalised in high precision.
    ``frames``: :func:`frames` of ``shapes`` (None: each computed here).
    """
    with mp.workdps(DIGITS):
        o = [x if isinstance(x, mpf) else mpf(float(x)) for x in o]
        dv = vunit(vec(d))
        best, cos = mpf("inf"), mpf(1)
        for k, s in enumerate(shapes):
            for t, n in crossings(s, o, dv, None if frames is None else frames[k]):
                if t_min < t < best:
                    best, cos = t, abs(vdot(n, dv))
        return float(best), float(cos)


def entry(kind: str, *values: Any, **named: Any) -> dict[str, Any]:
    """A shape dict ``{"shape": kind, ...}``: positional values fill the fields in declared
    order, the others are given by name; sequences become lists."""
    spec = oracle(kind)
    given = dict(zip(spec.fields, values, strict=False), **named)
    missing = [k for k in spec.required if k not in given]
    unknown = sorted(set(given) - set(spec.fields)) or values[len(spec.fields):]
    if missing or unknown:
        raise TypeError(f"{kind} takes {', '.join(spec.fields)} (missing: {missing}, "
                        f"unknown: {list(unknown)})")
    return {"shape": kind, **{k: list(v) if isinstance(v, Sequence | np.ndarray)
                              and not isinstance(v, str) else v for k, v in given.items()}}


__all__ = ["FIELD_KINDS", "ORACLES", "SIZED", "ShapeOracle", "crossings", "entry", "frames",
           "nearest", "oracle"]
