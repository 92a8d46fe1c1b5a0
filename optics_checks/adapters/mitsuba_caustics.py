"""The caustic scenes (docs/caustics.md §7) as Mitsuba 3 scenes for its particle tracer.

A scene with a ``[photons]`` table is a caustic scene. It is measured only as ratios,
``P/P0`` against the same renderer's image of the unobstructed screen, so the chapter's
unit conventions cancel and the screen can be Mitsuba's Lambertian ``diffuse`` (its
radiance is ``kd·E/π``, the chapter's ``kd·E``: a constant factor). The translation:

=======================================  =================================================
project                                  Mitsuba 3
=======================================  =================================================
matte material (kd only, no ks, no ka)   ``diffuse``, reflectance kd·P
glass kr = kt = 1, white, fresnel = true ``dielectric`` ``int_ior`` = ior (Fresnel at
                                         every crossing, every internal path)
mirror (kr only)                         ``twosided`` ``conductor`` (as :mod:`.mitsuba_scene`)
directional light                        ``directional``, irradiance = colour
plane                                    a ``rectangle`` just larger than the rest of the
                                         scene (the directional emitter shoots at the
                                         scene's bounding sphere: a 10⁴ plane would waste
                                         nearly every particle)
integrator                               ``ptracer`` (light paths connected to the camera):
                                         a pinhole camera cannot find a directional light
                                         through a smooth dielectric
=======================================  =================================================

Anything else (``fresnel = false`` glass, point lights, ks) raises
:class:`.mitsuba_scene.Inexpressible` with the reason.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .mitsuba_scene import _bsdf, _rgb, _shape, scene_dict
from .scene_translation import Inexpressible, basis, frame_matrix, material, primitives

#: Light paths per pixel of a caustic render.
SPP = 256
#: Path segments of the particle tracer (the ball's direct path needs 3, the cup 2).
MAX_DEPTH = 8


def _caustic_material(name: str, m: Mapping[str, Any], fresnel: bool) -> dict[str, Any]:
    get = lambda k, d=0.0: float(m.get(k, d))  # noqa: E731
    color = np.asarray(m.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
    kd, ks, kr, kt = get("kd", 0.8), get("ks", 0.5), get("kr"), get("kt")
    if ks > 0.0:
        raise Inexpressible(f"material {name!r}: a highlight (ks) in a caustic scene")
    if kt > 0.0:
        if not (fresnel and kr == 1.0 and kt == 1.0 and np.all(color == 1.0) and kd == 0.0):
            raise Inexpressible(f"material {name!r}: only clear glass with kr = kt = 1 and "
                                "[photons] fresnel = true is Mitsuba's dielectric")
        return {"type": "dielectric", "int_ior": get("ior", 1.0), "ext_ior": 1.0}
    if kr > 0.0:
        if kd > 0.0:
            raise Inexpressible(f"material {name!r}: kr and kd together")
        return _bsdf(material(name, {**m, "kd": 0.0, "ks": 0.0, "ka": 0.0}, np.zeros(3)))[0]
    return {"type": "diffuse", "reflectance": _rgb(kd * color)}


def caustic_scene_dict(scene: Mapping[str, Any], width: int, height: int, spp: int = SPP,
                       seed: int = 0) -> dict[str, Any]:
    """The Mitsuba scene dict of a caustic scene (parsed TOML); ``ValueError`` for a scene
    the format refuses (:func:`.scene_gate.refuse_forbidden`)."""
    from mitsuba import ScalarTransform4f as T

    from .scene_gate import refuse_forbidden

    refuse_forbidden(scene)
    cam = scene["camera"]
    pos = np.asarray(cam["position"], np.float64)
    fresnel = bool(scene["photons"].get("fresnel", False))
    # the sensor as every translated scene has it (camera, box-filtered film, sampler)
    sensor = scene_dict({"camera": cam, "image": scene.get("image", {})}, width, height, spp,
                        seed)["sensor"]
    out: dict[str, Any] = {
        "type": "scene",
        "integrator": {"type": "ptracer", "max_depth": MAX_DEPTH, "rr_depth": MAX_DEPTH + 1,
                       "hide_emitters": True},
        "sensor": sensor,
    }
    for k, light in enumerate(scene.get("lights", [])):
        if light["type"] != "directional":
            raise Inexpressible(f"lights[{k}]: only directional lights in a caustic scene")
        out[f"light{k}"] = {"type": "directional", "direction": list(light["direction"]),
                            "irradiance": _rgb(light.get("color", [1.0, 1.0, 1.0]))}
    objects = scene.get("objects", [])
    # the size of the bounded part of the scene, camera included
    pts = [pos]
    for obj in objects:
        for key in ("center", "base", "top", "corner"):
            if key in obj:
                pts.append(np.asarray(obj[key], np.float64))
    extent = max(float(np.max(np.abs(np.array(pts)))), 1.0)
    extent += max([float(o.get("radius", 0.0)) for o in objects] + [0.0])
    mats = scene.get("materials", {})
    for k, obj in enumerate(objects):
        bsdf = _caustic_material(obj["material"], mats[obj["material"]], fresnel)
        if obj["shape"] == "plane":
            s, t, nz = basis(obj["normal"])
            p0 = np.asarray(obj.get("point", [0.0, 0.0, 0.0]), np.float64)
            centre = pos - ((pos - p0) @ nz) * nz
            half = 1.5 * extent
            shapes = [{"type": "rectangle",
                       "to_world": T(frame_matrix(centre, half * s, half * t, nz).tolist())}]
        else:
            shapes = [_shape(p) for p in primitives(obj, pos)]
        for j, shp in enumerate(shapes):
            shp["bsdf"] = bsdf
            out[f"object{k}_{j}"] = shp
    return out
