"""The chapter's lights, one module each; :data:`LIGHTS` maps a scene ``type`` to its class.

``ambient`` is handled by the scene loader (it is a constant term, docs/chapter-formulas.md §3).
"""

from __future__ import annotations

from .area import AreaLight, SphereLight, TubeLight, WindowLight
from .base import Illumination, Light, ShadowTarget
from .directional import DirectionalLight
from .point import PointLight
from .spot import SpotLight

LIGHTS: dict[str, type[Light]] = {
    "directional": DirectionalLight,
    "point": PointLight,
    "spot": SpotLight,
    "sphere": SphereLight,
    "tube": TubeLight,
    "window": WindowLight,
}

__all__ = ["LIGHTS", "Illumination", "Light", "ShadowTarget", "DirectionalLight", "PointLight",
           "SpotLight", "AreaLight", "SphereLight", "TubeLight", "WindowLight"]
