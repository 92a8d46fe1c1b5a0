"""Analytic shapes, one module each, and the registry the scene loader reads.

Each registry entry names the shape class and the parameters a scene file gives it,
with the kind of value each one is (see :data:`PARAM_KINDS`). Parameter names are the
constructor's keyword arguments.
"""

from __future__ import annotations

from .base import BoundingSphere, Shape, ShapeParameterError
from .box import Box
from .cone import Cone
from .cylinder import Cylinder
from .disk import Disk
from .half_cylinder import HalfCylinder
from .plane import Plane
from .rectangle import Rectangle
from .sphere import Sphere
from .torus import Torus

#: Parameter kinds the scene loader validates before a shape is built:
#: ``point`` a finite 3-vector; ``direction`` a finite non-zero 3-vector;
#: ``positive`` a finite float > 0; ``size3`` a positive float or three positive floats;
#: ``bool`` a TOML boolean.
PARAM_KINDS = ("point", "direction", "positive", "size3", "bool")

#: kind -> (class, {parameter: (value kind, default or None when required)})
SHAPES: dict[str, tuple[type[Shape], dict[str, tuple[str, object]]]] = {
    "sphere": (Sphere, {"center": ("point", None), "radius": ("positive", None)}),
    "plane": (Plane, {"point": ("point", (0.0, 0.0, 0.0)), "normal": ("direction", None)}),
    "rectangle": (Rectangle, {"corner": ("point", None), "edge1": ("direction", None),
                              "edge2": ("direction", None)}),
    "box": (Box, {"center": ("point", None), "size": ("size3", None)}),
    "disk": (
        Disk,
        {"center": ("point", None), "normal": ("direction", None), "radius": ("positive", None)},
    ),
    "cylinder": (
        Cylinder,
        {
            "base": ("point", None),
            "top": ("point", None),
            "radius": ("positive", None),
            "capped": ("bool", True),
        },
    ),
    "cone": (
        Cone,
        {
            "base": ("point", None),
            "apex": ("point", None),
            "radius": ("positive", None),
            "capped": ("bool", True),
        },
    ),
    "torus": (
        Torus,
        {
            "center": ("point", None),
            "axis": ("direction", None),
            "major_radius": ("positive", None),
            "minor_radius": ("positive", None),
        },
    ),
    "half_cylinder": (HalfCylinder, {"base": ("point", None), "top": ("point", None),
                                     "radius": ("positive", None),
                                     "flat_normal": ("direction", None)}),
}

__all__ = [
    "SHAPES",
    "PARAM_KINDS",
    "BoundingSphere",
    "Shape",
    "ShapeParameterError",
    "Box",
    "Cone",
    "Cylinder",
    "Disk",
    "HalfCylinder",
    "Plane",
    "Rectangle",
    "Sphere",
    "Torus",
]
