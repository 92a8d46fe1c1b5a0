"""Analytic shapes, one module each, and the registry the scene loader reads.

Each registry entry names the shape class and the parameters a scene file gives it,
with the kind of value each one is (see :data:`PARAM_KINDS`). Parameter names are the
constructor's keyword arguments.
"""

from __future__ import annotations

from .base import BoundingSphere, Shape, ShapeParameterError
from .plane import Plane
from .sphere import Sphere

#: Parameter kinds the scene loader validates before a shape is built:
#: ``point`` a finite 3-vector; ``direction`` a finite non-zero 3-vector;
#: ``positive`` a finite float > 0; ``size3`` a positive float or three positive floats;
#: ``bool`` a TOML boolean.
PARAM_KINDS = ("point", "direction", "positive", "size3", "bool")

#: kind -> (class, {parameter: (value kind, default or None when required)})
SHAPES: dict[str, tuple[type[Shape], dict[str, tuple[str, object]]]] = {
    "sphere": (Sphere, {"center": ("point", None), "radius": ("positive", None)}),
    "plane": (Plane, {"point": ("point", (0.0, 0.0, 0.0)), "normal": ("direction", None)}),
}

__all__ = ["SHAPES", "PARAM_KINDS", "BoundingSphere", "Shape", "ShapeParameterError", "Plane", "Sphere"]
