"""Analytic shapes, one module each, and the registry the scene loader and exporter read.

Each shape class that declares ``fields`` registers itself in :data:`SHAPES` under its
``kind`` (see :mod:`reference_tracer.shapes.base`), in the module named by that kind.
Looking a kind up imports only its module, so a render loads its scene's shapes and no
others; listing :data:`SHAPES` imports them all. Adding a shape is adding one module here
(docs/adding-a-shape.md). Shape classes are also reachable by name
(``from reference_tracer.shapes import Sphere``), which imports every module.
"""

from __future__ import annotations

from typing import Any

from .base import SHAPES, BoundingSphere, Field, Shape, ShapeParameterError


def __getattr__(name: str) -> Any:
    classes = {cls.__name__: cls for cls in SHAPES.values()}  # imports every shape module
    try:
        return classes[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def build(params: dict[str, Any]) -> Shape:
    """The shape described by a parameter dict with a ``shape`` key (the scene's form)."""
    return SHAPES[params["shape"]].from_params(params)


__all__ = ["SHAPES", "BoundingSphere", "Field", "Shape", "ShapeParameterError", "build"]
