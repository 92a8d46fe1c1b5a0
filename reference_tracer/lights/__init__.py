"""The chapter's lights, one module each; :data:`LIGHTS` maps a scene ``type`` to its class.

Each light class that declares its scene fields (``from_table``) registers itself in
:data:`LIGHTS` (see :class:`reference_tracer.lights.base.Light`); looking a type up imports
only the module declaring it, so a render loads its scene's lights and no others. Light
classes are also reachable by name (``from reference_tracer.lights import PointLight``).
``ambient`` is a constant term (docs/chapter-formulas.md §3), folded into the scene by
the loader.
"""

from __future__ import annotations

import importlib
from typing import Any

from .base import LIGHTS, Illumination, Light, ShadowTarget

#: class name -> module, for ``from reference_tracer.lights import <Class>``
_MODULE_OF_CLASS = {"AmbientLight": "ambient", "DirectionalLight": "directional",
                    "PointLight": "point", "SpotLight": "spot", "AreaLight": "area",
                    "SphereLight": "area", "TubeLight": "area", "WindowLight": "area"}


def __getattr__(name: str) -> Any:
    module = _MODULE_OF_CLASS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{module}"), name)


__all__ = ["LIGHTS", "Illumination", "Light", "ShadowTarget", *_MODULE_OF_CLASS]
