"""This project's TOML scenes as Mitsuba 3 scene dicts (the Mitsuba adapter's ``render``).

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

from ..protocol import SkipCheck

#: Samples per pixel and sampler seed of every render (fixed: same scene → same image).
SPP = 128
SEED = 0

#: Half-size of the rectangle standing in for an infinite plane.
PLANE_HALF = 5e3

#: What the translation cannot reproduce, by the name checks ask for.
RENDER_LIMITS = {
    "chapter_shading": "Mitsuba has no chapter shading model (Lambert without 1/π, Blinn "
                       "highlights, ambient term, lights without radiometric falloff)",
    "fresnel_free_glass": "Mitsuba's dielectric always applies Fresnel: the transmitted "
                          "share fades continuously to 0 at the critical angle, so a "
                          "kt = 1, kr = 0 glass's sharp TIR switch is not expressible",
}


class Inexpressible(SkipCheck):
    """A scene feature Mitsuba's physically based model cannot express (message = which)."""


def _rgb(v) -> dict[str, Any]:
    return {"type": "rgb", "value": [float(x) for x in v]}


def _frame(origin, x, y, z) -> list[list[float]]:
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, origin
    return m.tolist()


def _basis(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from .mitsuba import orthonormal_frame

    nz = np.asarray(normal, dtype=np.float64)
    nz = nz / np.linalg.norm(nz)
    s, t = orthonormal_frame(nz[None])
    return s[0], t[0], nz


def _material(name: str, m: Mapping[str, Any], ambient: np.ndarray
              ) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """``(bsdf, emitter or None)`` of one material, or :class:`Inexpressible`."""
    get = lambda k, d=0.0: float(m.get(k, d))  # noqa: E731
    color = np.asarray(m.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
    ka, kd, ks = get("ka", 0.2), get("kd", 0.8), get("ks", 0.5)
    kr, kt = get("kr"), get("kt")
    if kd > 0.0 or ks > 0.0:
        raise Inexpressible(f"material {name!r}: kd/ks shading "
                            f"({RENDER_LIMITS['chapter_shading']})")
    black = {"type": "diffuse", "reflectance": _rgb([0.0, 0.0, 0.0])}
    glow = ka * color * ambient
    if kr > 0.0 or kt > 0.0:
        if np.any(glow > 0.0):
            raise Inexpressible(f"material {name!r}: an emitting mirror or glass")
        if kr > 0.0 and kt > 0.0:
            raise Inexpressible(f"material {name!r}: kr and kt together")
        if kr > 0.0:
            return {"type": "twosided", "bsdf": {
                "type": "conductor", "material": "none",
                "specular_reflectance": _rgb([kr] * 3)}}, None
        if kt != 1.0 or np.any(color != 1.0):
            raise Inexpressible(f"material {name!r}: tinted or partial transparency "
                                f"(kt·P = {(kt * color).tolist()})")
        return {"type": "dielectric", "int_ior": get("ior", 1.0), "ext_ior": 1.0}, None
    if np.any(glow > 0.0):
        return black, {"type": "area", "radiance": _rgb(glow)}
    return black, None


def _shape(obj: Mapping[str, Any], camera_pos: np.ndarray) -> list[dict[str, Any]]:
    """Mitsuba shape dicts (without BSDF) of one object, or :class:`Inexpressible`."""
    from mitsuba import ScalarTransform4f as T

    kind = obj["shape"]
    if kind == "sphere":
        return [{"type": "sphere", "center": [float(x) for x in obj["center"]],
                 "radius": float(obj["radius"])}]
    if kind == "rectangle":  # Mitsuba's rectangle is [-1, 1]² in its local xy plane
        c, e1, e2 = (np.asarray(obj[k], np.float64) for k in ("corner", "edge1", "edge2"))
        nz = np.cross(e1, e2)
        return [{"type": "rectangle",
                 "to_world": T(_frame(c + (e1 + e2) / 2, e1 / 2, e2 / 2,
                                      nz / np.linalg.norm(nz)))}]
    if kind == "disk":
        s, t, nz = _basis(obj["normal"])
        r = float(obj["radius"])
        return [{"type": "disk", "to_world": T(_frame(obj["center"], r * s, r * t, nz))}]
    if kind == "box":
        size = np.broadcast_to(np.asarray(obj["size"], np.float64), (3,))
        return [{"type": "cube", "to_world": T(_frame(obj["center"], [size[0] / 2, 0, 0],
                                                      [0, size[1] / 2, 0],
                                                      [0, 0, size[2] / 2]))}]
    if kind == "plane":
        s, t, nz = _basis(obj["normal"])
        p0 = np.asarray(obj.get("point", [0.0, 0.0, 0.0]), np.float64)
        centre = camera_pos - ((camera_pos - p0) @ nz) * nz  # under the camera
        return [{"type": "rectangle",
                 "to_world": T(_frame(centre, PLANE_HALF * s, PLANE_HALF * t, nz))}]
    if kind == "cylinder":
        base, top = (np.asarray(obj[k], np.float64) for k in ("base", "top"))
        r = float(obj["radius"])
        out = [{"type": "cylinder", "p0": base.tolist(), "p1": top.tolist(), "radius": r}]
        if obj.get("capped", True):
            for c, nrm in ((base, base - top), (top, top - base)):
                s, t, nz = _basis(nrm)
                out.append({"type": "disk", "to_world": T(_frame(c, r * s, r * t, nz))})
        return out
    raise Inexpressible(f"shape {kind!r} has no Mitsuba primitive")


def scene_dict(scene: Mapping[str, Any], width: int, height: int, spp: int = SPP,
               seed: int = SEED) -> dict[str, Any]:
    """The Mitsuba scene dict of a parsed project scene (``tomllib`` dict) at ``width`` ×
    ``height``.

    Raises
    ------
    Inexpressible
        For a feature outside the subset in the module docstring.
    """
    from mitsuba import ScalarTransform4f as T

    cam = scene["camera"]
    im = scene.get("image", {})
    ambient = np.zeros(3)
    for light in scene.get("lights", []):
        if light["type"] == "ambient":
            ambient += np.asarray(light.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
    if scene.get("media") or scene.get("fog"):
        raise Inexpressible("participating media")
    pos = np.asarray(cam["position"], np.float64)
    max_depth = int(im.get("max_depth", 5))
    out: dict[str, Any] = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": max_depth, "rr_depth": max_depth + 1,
                       "hide_emitters": False},
        "sensor": {
            "type": "perspective", "fov": float(cam.get("fov", 60.0)), "fov_axis": "x",
            "to_world": T().look_at(origin=pos.tolist(), target=list(cam["look_at"]),
                                    up=list(cam.get("up", [0.0, 0.0, 1.0]))),
            "sampler": {"type": "independent", "sample_count": int(spp), "seed": int(seed)},
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height),
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        },
    }
    background = np.asarray(im.get("background", [0.0, 0.0, 0.0]), np.float64)
    if np.any(background > 0.0):
        out["background"] = {"type": "constant", "radiance": _rgb(background)}
    mats = {name: _material(name, m, ambient)
            for name, m in scene.get("materials", {}).items()}
    for k, obj in enumerate(scene.get("objects", [])):
        if obj.get("material") not in mats:
            raise Inexpressible(f"objects[{k}]: unknown material {obj.get('material')!r}")
        bsdf, emitter = mats[obj["material"]]
        for j, shp in enumerate(_shape(obj, pos)):
            shp["bsdf"] = bsdf
            if emitter is not None:
                shp["emitter"] = emitter
            out[f"object{k}_{j}"] = shp
    return out
