"""Analytic shapes, one module each, and the registry the scene loader and exporter read.

Importing this package imports every module in it; each shape class that declares
``fields`` registers itself in :data:`SHAPES` under its ``kind`` (see
:mod:`reference_tracer.shapes.base`). Adding a shape is adding one module here
(docs/adding-a-shape.md). Shape classes are also reachable by name
(``from reference_tracer.shapes import Sphere``).
"""

from __future__ import annotations

import importlib
import pkgutil
from typing import Any

from .base import SHAPES, BoundingSphere, Field, Shape, ShapeParameterError

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")

#: Shape classes by class name (``Sphere``, ``HalfCylinder``, ...).
_CLASSES = {cls.__name__: cls for cls in SHAPES.values()}


def __getattr__(name: str) -> Any:
    try:
        return _CLASSES[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def build(params: dict[str, Any]) -> Shape:
    """The shape described by a parameter dict with a ``shape`` key (the scene's form)."""
    return SHAPES[params["shape"]].from_params(params)


__all__ = ["SHAPES", "BoundingSphere", "Field", "Shape", "ShapeParameterError", "build",
           *sorted(_CLASSES)]
