"""The tracer's floating-point precision: a dtype passed through, never patched in.

A render runs in the dtype of its scene (``[image] precision``, default ``float64``;
``float32`` is a study mode that shows what single precision costs). Every function
computes in the dtype of the float arrays it is given, and takes the constants that
depend on the precision (machine epsilon, Dekker's splitter, safe ranges, tiny floors)
from :func:`of`, so no module keeps a float64-only number. Shapes and lights are
converted by :func:`cast_attributes` (every float attribute, whatever the class: a new
shape module needs no list), and :meth:`reference_tracer.world.World` probes each
shape in the render's dtype so one that still computes in float64 is refused loudly.
"""

from __future__ import annotations

import copy
import types
from dataclasses import dataclass

import numpy as np

#: Scene and CLI names of the supported precisions.
NAMES = ("float64", "float32")


@dataclass(frozen=True)
class Precision:
    """Constants of one floating-point format.

    ``eps`` machine epsilon; ``split`` Dekker's splitter ``2^⌈p/2⌉ + 1`` (p mantissa
    bits); ``tiny`` a positive floor for divisions and offsets; ``safe_lo``/``safe_hi``
    the squared lengths between which ``x² + y² + z²`` neither under- nor overflows.
    """

    dtype: type
    eps: float
    split: float
    tiny: float
    safe_lo: float
    safe_hi: float


FLOAT64 = Precision(np.float64, float(np.finfo(np.float64).eps), 134217729.0, 1e-300,
                    1e-280, 1e280)
FLOAT32 = Precision(np.float32, float(np.finfo(np.float32).eps), 4097.0, 1e-37, 1e-30, 1e30)

_BY_DTYPE = {np.dtype(np.float64): FLOAT64, np.dtype(np.float32): FLOAT32}


def named(name: str) -> Precision:
    """The precision called ``name`` (one of :data:`NAMES`)."""
    return FLOAT32 if name == "float32" else FLOAT64


def of(x) -> Precision:
    """The precision of array ``x`` (float64 for anything that is not float32)."""
    return _BY_DTYPE.get(getattr(x, "dtype", None), FLOAT64)


def float_array(x) -> np.ndarray:
    """``x`` as a float array: float32 stays float32, anything else becomes float64."""
    a = np.asarray(x)
    return a if a.dtype == np.float32 else a.astype(np.float64, copy=False)


def cast_attributes(obj, dtype):
    """A copy of ``obj`` whose float attributes (arrays, numpy and Python float scalars,
    tuples of them, and those of the objects it holds) are in ``dtype``; ``obj`` itself
    when ``dtype`` is float64."""
    if np.dtype(dtype) == np.float64:
        return obj
    out = copy.copy(obj)
    for k, v in vars(obj).items():
        setattr(out, k, _cast(v, dtype))
    return out


def _cast(v, dtype):
    if isinstance(v, np.ndarray) and v.dtype.kind == "f":
        return v.astype(dtype)
    if isinstance(v, float | np.floating) and not isinstance(v, bool):
        return dtype(v)
    if isinstance(v, tuple) and v and all(isinstance(x, float | np.ndarray) for x in v):
        return tuple(_cast(x, dtype) for x in v)
    if hasattr(v, "__dict__") and not isinstance(v, type | types.ModuleType | types.FunctionType
                                                  | types.MethodType):
        return cast_attributes(v, dtype)  # a part made of another object (a shape's shapes)
    return v
