"""This project's TOML scenes as Mitsuba 3 scene dicts (the Mitsuba adapter's ``render``).

The subset and its neutral parts are decided by :mod:`.scene_translation` (shared with
the Cycles and LuxCore adapters); this module maps each part to a Mitsuba dict.

Mitsuba renders light transport with a physically based model, so only scenes whose
appearance does not depend on the chapter's shading model translate. The subset:

=====================================  ==================================================
project                                Mitsuba 3
=====================================  ==================================================
camera (pinhole, horizontal fov)       ``perspective``, ``fov_axis = "x"``, ``look_at``
pixel centre sampling                  box reconstruction filter (the pixel's area);
                                       the sub-pixel estimators accept both
``max_depth`` (camera rays level 1)    ``path`` integrator ``max_depth`` (same count:
                                       an emitter seen after k bounces needs k + 1);
                                       Russian roulette off
background colour                      ``constant`` environment emitter
ambient-only material (ka > 0 only)    black ``diffuse`` + ``area`` emitter of radiance
                                       ka·P·(Σ ambient); one-sided: emits on the side of
                                       the shape's normal (rectangle: edge1 × edge2)
mirror (kr > 0 only)                   ``twosided`` ``conductor`` (perfect),
                                       ``specular_reflectance`` kr
clear glass (kt = 1, colour white)     ``dielectric`` ``int_ior`` = ior: **with Fresnel**
                                       (partial reflection at every crossing)
black (all zero)                       black ``diffuse``
sphere, rectangle, disk, cylinder      ``sphere``, ``rectangle``, ``disk``, ``cylinder``
                                       (+ two disks when capped)
box (axis-aligned)                     ``cube`` scaled and moved
plane                                  a ``rectangle`` 10⁴ units across, centred under
                                       the camera
=====================================  ==================================================

Everything else raises :class:`Inexpressible` (a :class:`~optics_checks.protocol.SkipCheck`,
so a check meeting it is reported as skipped with the reason): Lambert and Blinn terms
(the chapter's ``kd`` / ``ks`` have no 1/π, no radiometric light falloff and a Phong-family
lobe), point, spot, directional and area lights lighting such materials, tinted or
partial transparency (``kt·P ≠ 1``), ``kr`` and ``kt`` together, cone, torus and
half-cylinder shapes (no Mitsuba primitive). :data:`RENDER_LIMITS` names the properties
of the translated scenes that differ from the chapter, for checks that depend on them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .scene_translation import (
    PLANE_HALF,
    RENDER_LIMITS,
    Inexpressible,
    Material,
    Primitive,
    translate,
)

__all__ = ["PLANE_HALF", "RENDER_LIMITS", "SEED", "SPP", "Inexpressible", "scene_dict"]

#: Samples per pixel and sampler seed of every render (fixed: same scene → same image).
SPP = 128
SEED = 0


def _rgb(v) -> dict[str, Any]:
    return {"type": "rgb", "value": [float(x) for x in v]}


def _bsdf(m: Material) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """``(bsdf, emitter or None)`` of one translated material."""
    black = {"type": "diffuse", "reflectance": _rgb([0.0, 0.0, 0.0])}
    if m.kind == "mirror":
        return {"type": "twosided", "bsdf": {
            "type": "conductor", "material": "none",
            "specular_reflectance": _rgb(m.rgb)}}, None
    if m.kind == "glass":
        return {"type": "dielectric", "int_ior": m.ior, "ext_ior": 1.0}, None
    if m.kind == "lambert":
        return {"type": "diffuse", "reflectance": _rgb(m.rgb)}, None
    if m.kind == "emitter":
        return black, {"type": "area", "radiance": _rgb(m.rgb)}
    return black, None


def _shape(p: Primitive) -> dict[str, Any]:
    """The Mitsuba shape dict (without BSDF) of one primitive."""
    from mitsuba.scalar_rgb import ScalarTransform4f as T  # no global variant needed

    if p.kind == "sphere":
        return {"type": "sphere", "center": p.center.tolist(), "radius": p.radius}
    if p.kind == "cylinder":
        return {"type": "cylinder", "p0": p.p0.tolist(), "p1": p.p1.tolist(),
                "radius": p.radius}
    return {"type": p.kind, "to_world": T(p.to_world.tolist())}


def scene_dict(scene: Mapping[str, Any], width: int, height: int, spp: int = SPP,
               seed: int = SEED, physical: bool = False) -> dict[str, Any]:
    """The Mitsuba scene dict of a parsed project scene (``tomllib`` dict) at ``width`` ×
    ``height``.

    ``physical`` is :func:`.scene_translation.translate`'s opt-in (Lambertian ``kd`` and
    point/window lights as Mitsuba ``point`` and rectangle ``area`` emitters).

    Raises
    ------
    Inexpressible
        For a feature outside the subset in the module docstring.
    """
    from mitsuba.scalar_rgb import ScalarTransform4f as T  # no global variant needed

    tr = translate(scene, width, height, physical)
    cam = tr.camera
    out: dict[str, Any] = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": tr.max_depth,
                       "rr_depth": tr.max_depth + 1, "hide_emitters": False},
        "sensor": {
            "type": "perspective", "fov": cam.fov, "fov_axis": "x",
            "to_world": T().look_at(origin=cam.position.tolist(), target=cam.look_at.tolist(),
                                    up=cam.up.tolist()),
            "sampler": {"type": "independent", "sample_count": int(spp), "seed": int(seed)},
            "film": {"type": "hdrfilm", "width": tr.width, "height": tr.height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        },
    }
    if np.any(tr.background > 0.0):
        out["background"] = {"type": "constant", "radiance": _rgb(tr.background)}
    for k, j, prim, mat in tr.objects:
        if prim.kind == "rectangle":
            _resolvable_in_float32(k, prim.to_world)
        shp = _shape(prim)
        shp["bsdf"], emitter = _bsdf(mat)
        if emitter is not None:
            shp["emitter"] = emitter
        out[f"object{k}_{j}"] = shp
    for k, light in enumerate(tr.lights):
        if light.kind == "point":  # Mitsuba's point intensity is in W/sr
            out[f"light{k}"] = {"type": "point", "position": light.position.tolist(),
                                "intensity": _rgb(light.rgb)}
        else:
            out[f"light{k}"] = {"type": "rectangle", "to_world": T(light.to_world.tolist()),
                                "bsdf": {"type": "diffuse", "reflectance": _rgb([0, 0, 0])},
                                "emitter": {"type": "area", "radiance": _rgb(light.rgb)}}
    return out


def _resolvable_in_float32(k: int, to_world: np.ndarray) -> None:
    """:class:`Inexpressible` for a rectangle whose edges are parallel within float32's
    resolution (``|e1 × e2| ≤ 2⁻²³·|e1|·|e2|``, a legal scene down to the format's 1e-12):
    Mitsuba's scalar_rgb variant builds it in float32, where it has no area (measured: the
    plugin raises "DiscreteDistribution: no probability mass found")."""
    e1, e2 = (to_world[:3, i].astype(np.float32) for i in (0, 1))
    area = np.linalg.norm(np.cross(e1, e2))
    if not area > np.finfo(np.float32).eps * np.linalg.norm(e1) * np.linalg.norm(e2):
        raise Inexpressible(f"objects[{k}]: a rectangle whose edges are parallel within "
                            "float32's resolution (Mitsuba's float32 shape has no area)")

