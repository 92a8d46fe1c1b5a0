"""The reference tracer's own algorithms evaluated in float32: a data run, not a target.

``--impl reference32`` declares ``dtype = float32`` and runs the tracer's code on float32
arrays: while a call is in progress, the tracer modules see a numpy namespace whose
``float64`` is ``float32`` (so their explicit casts and ``finfo`` epsilons become
single precision) and whose array constructors default to float32; ``vec.EPS`` and the
Dekker splitter of ``roots`` are swapped for their float32 values. Python-float
literals stay "weak" under NumPy 2's promotion rules, so the arithmetic stays float32.
The result shows which hard cases need more than float32 for the same algorithms;
it is reported as data (docs/stability.md) and is not expected
to pass. Not thread-safe (it patches module globals for the duration of a call).
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import types
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from .reference import ReferenceAdapter

_MODULES = ("vec", "roots", "rays", "optics", "sampling", "world", "shapes.base")


def _modules() -> list[str]:
    """The tracer modules whose ``np`` is swapped: :data:`_MODULES` and every registered
    shape's module (from the registry, so a new shape cannot silently run in float64)."""
    from reference_tracer.shapes import SHAPES

    return [*_MODULES, *sorted({cls.__module__.removeprefix("reference_tracer.")
                                for cls in SHAPES.values()})]


def _default32(f: Callable[..., np.ndarray]) -> Callable[..., np.ndarray]:
    @functools.wraps(f)
    def g(*args: Any, **kwargs: Any) -> np.ndarray:
        if kwargs.get("dtype") in (None, float, np.float64):
            kwargs["dtype"] = np.float32
        return f(*args, **kwargs)
    return g


class _Numpy32(types.ModuleType):
    """numpy, except that float64 means float32 and constructors default to float32."""

    float64 = np.float32

    def __init__(self) -> None:
        super().__init__("numpy32")
        for name in ("zeros", "ones", "empty", "full"):
            setattr(self, name, _default32(getattr(np, name)))

    def __getattr__(self, name: str) -> Any:
        return getattr(np, name)


_NP32 = _Numpy32()


@contextlib.contextmanager
def _float32() -> Iterator[None]:
    mods = [importlib.import_module(f"reference_tracer.{m}") for m in _modules()]
    saved = [(m, m.__dict__.get("np")) for m in mods]
    vec, roots, rays = (importlib.import_module(f"reference_tracer.{m}")
                        for m in ("vec", "roots", "rays"))
    eps32 = float(np.finfo(np.float32).eps)
    consts = [(vec, "EPS", eps32), (rays, "EPS", eps32),
              (roots, "_SPLIT", 4097.0),  # 2**12 + 1, Dekker's splitter for float32
              (roots, "_REAL_TOL", 16.0 * float(np.sqrt(np.finfo(np.float32).eps)))]
    old = [(m, k, getattr(m, k)) for m, k, _ in consts]
    try:
        for m, _ in saved:
            m.np = _NP32
        for m, k, v in consts:
            setattr(m, k, v)
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        for m, npmod in saved:
            m.np = npmod
        for m, k, v in old:
            setattr(m, k, v)


def _f32(a: Any) -> Any:
    if isinstance(a, dict):
        return {k: _f32(v) for k, v in a.items()}
    if isinstance(a, list):
        return [_f32(v) for v in a]
    if isinstance(a, bool | str | int) and not isinstance(a, float):
        return a
    return np.asarray(a, dtype=np.float32)


class Reference32Adapter(ReferenceAdapter):
    """:class:`ReferenceAdapter` with every call evaluated in float32 (see module doc)."""

    name = "reference_tracer_float32"
    dtype = np.float32

    def __init__(self) -> None:
        super().__init__()
        self.__dict__.pop("render", None)  # no float32 renderer

    def _shape(self, spec: dict):
        shape = super()._shape({k: (v if isinstance(v, bool | str) else np.asarray(v, np.float32))
                                for k, v in spec.items()})
        for k, v in vars(shape).items():  # parameters were stored as float64 columns/floats
            if isinstance(v, np.ndarray) and v.dtype == np.float64:
                setattr(shape, k, v.astype(np.float32))
        return shape


def _wrap(name: str) -> Callable[..., Any]:
    base = getattr(ReferenceAdapter, name)

    @functools.wraps(base)
    def call(self: Reference32Adapter, *args: Any) -> Any:
        with _float32():
            out = base(self, *(_f32(a) if not isinstance(a, int) or isinstance(a, bool) else a
                               for a in args))
        if isinstance(out, tuple):
            return tuple(np.asarray(x, dtype=np.float64) if np.asarray(x).dtype.kind == "f"
                         else np.asarray(x) for x in out)
        return np.asarray(out, dtype=np.float64)
    return call


for _name in ("reflect", "refract", "fresnel", "sample_sphere", "intersect", "intersect_spawned",
              "solve_quadratic", "solve_quartic", "normalize"):
    setattr(Reference32Adapter, _name, _wrap(_name))
