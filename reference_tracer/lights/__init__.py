"""The chapter's lights, one module each; :data:`LIGHTS` maps a scene ``type`` to its class.

Importing this package imports every module in it; each light class that declares its
scene fields (``from_table``) registers itself in :data:`LIGHTS` (see
:class:`reference_tracer.lights.base.Light`). ``ambient`` is a constant term
(docs/chapter-formulas.md §3), folded into the scene by the loader.
"""

from __future__ import annotations

import importlib
import pkgutil

from .ambient import AmbientLight
from .area import AreaLight, SphereLight, TubeLight, WindowLight
from .base import LIGHTS, Illumination, Light, ShadowTarget
from .directional import DirectionalLight
from .point import PointLight
from .spot import SpotLight

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")

__all__ = ["LIGHTS", "Illumination", "Light", "ShadowTarget", "AmbientLight", "DirectionalLight",
           "PointLight", "SpotLight", "AreaLight", "SphereLight", "TubeLight", "WindowLight"]
