"""Scene files for the render-level checks, in this project's TOML format (one small helper).

Only this module knows the format's table and key names, so a change of the format is a
change here (the keys of each shape are declared by its oracle in :mod:`optics_checks.shapes`).
:func:`write_scene` serialises a plain dict; the builders return such dicts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import tomli_w

from . import shapes

WHITE = [1.0, 1.0, 1.0]


#: The scene format's top-level tables, in the order they are written.
SECTIONS = ("camera", "image", "shading", "materials", "objects", "lights", "photons")


def to_toml(scene: Mapping[str, Any]) -> str:
    """TOML text of a scene dict with keys camera, image, shading, materials, objects, lights.

    Written by ``tomli_w``; other keys of ``scene`` are not part of the format and are left
    out, and so are empty ``shading``, ``materials``, ``objects`` and ``lights``.
    """
    return tomli_w.dumps({k: scene[k] for k in SECTIONS
                          if k in ("camera", "image") or scene.get(k)})


def write_scene(path: str | Path, scene: Mapping[str, Any]) -> Path:
    """Write ``scene`` as TOML to ``path`` and return the path."""
    path = Path(path)
    path.write_text(to_toml(scene), encoding="utf-8")
    return path


def two_mirror_scene(theta_deg: float, alpha_deg: float, eye_deg: float, *, radius: float = 1.0,
                     eye_radius: float = 0.5, height: float = 2.0, ball: float = 0.08,
                     max_depth: int | None = None) -> dict[str, Any]:
    """Two vertical plane mirrors hinged on the z axis at 0 and θ, seen from above.

    The object is a small sphere of ambient-only white (radiance 1) at polar angle α and
    distance ``radius`` from the hinge, in the plane z = 0; the camera looks straight down
    from height ``height`` above the point at angle ``eye_deg`` and distance ``eye_radius``.
    Planes are infinite, which inside the wedge is the same as half-plane mirrors.
    """
    th, al, ey = (math.radians(x) for x in (theta_deg, alpha_deg, eye_deg))
    eye = [eye_radius * math.cos(ey), eye_radius * math.sin(ey)]
    depth = max_depth or math.ceil(180.0 / theta_deg) + 3
    return {
        "camera": {"position": [eye[0], eye[1], height], "look_at": [eye[0], eye[1], 0.0],
                   "up": [0.0, 1.0, 0.0], "fov": 90.0},
        # min_weight 0: every reflection traced (POV-Ray's adc_bailout 0, an exact export)
        "image": {"width": 128, "height": 128, "background": [0.0, 0.0, 0.0],
                  "max_depth": depth, "min_weight": 0.0},
        "materials": {
            "mirror": {"color": WHITE, "ka": 0.0, "kd": 0.0, "ks": 0.0, "kr": 1.0},
            "glow": {"color": WHITE, "ka": 1.0, "kd": 0.0, "ks": 0.0},
        },
        "objects": [
            plane([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], "mirror"),
            plane([0.0, 0.0, 0.0], [-math.sin(th), math.cos(th), 0.0], "mirror"),
            shape("sphere", [radius * math.cos(al), radius * math.sin(al), 0.0], ball,
                  mat="glow"),
        ],
        "lights": [{"type": "ambient", "color": WHITE}],
    }


def lit_floor_scene(lights: list[dict[str, Any]], extra_objects: Sequence[dict[str, Any]] = (),
                    extra_materials: Mapping[str, dict[str, Any]] | None = None,
                    filter_convention: str | None = None) -> dict[str, Any]:
    """A diffuse floor and a diffuse ball under the given lights (no ambient term).

    With ``filter_convention`` (``"object"`` or ``"surface"``) the scene sets
    ``[shading] filter`` to it, traces every ray (``min_weight = 0``) and lets
    index-matched crossings cost no level (``depth_convention = "povray"``), so that it
    exports to POV-Ray exactly when the convention is ``"surface"``.
    """
    mats = {"matte": {"color": [0.8, 0.7, 0.6], "ka": 0.0, "kd": 1.0, "ks": 0.0}}
    mats.update(extra_materials or {})
    im: dict[str, Any] = {"width": 96, "height": 72, "background": [0.0, 0.0, 0.0],
                          "max_depth": 5}
    if filter_convention is not None:
        im.update(depth_convention="povray", min_weight=0.0)
    return {
        "camera": {"position": [0.0, -6.0, 4.0], "look_at": [0.0, 0.0, 0.5],
                   "up": [0.0, 0.0, 1.0], "fov": 60.0},
        "image": im,
        **({"shading": {"filter": filter_convention}} if filter_convention else {}),
        "materials": mats,
        "objects": [
            plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "matte"),
            shape("sphere", [-1.2, 0.5, 0.6], 0.6, mat="matte"),
            *extra_objects,
        ],
        "lights": lights,
    }


def point_light(position: Sequence[float], color: Sequence[float],
                attenuation: Sequence[float] | None = None) -> dict[str, Any]:
    """A point light entry; ``attenuation = [C_const, C_lin, C_quad]`` when given."""
    light: dict[str, Any] = {"type": "point", "position": list(position), "color": list(color)}
    if attenuation is not None:
        light["attenuation"] = list(attenuation)
    return light


def filter_ball(center: Sequence[float], radius: float, color: Sequence[float]
                ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """An index-matched (ior 1) transparent ball: a pure filter, no refraction, no reflection."""
    mat = {"filter": {"color": list(color), "ka": 0.0, "kd": 0.0, "ks": 0.0, "kt": 0.9,
                      "ior": 1.0}}
    return shape("sphere", center, radius, mat="filter"), mat


# A small vocabulary for the render-physics checks (optics_checks.checks.render_*) --------
#
# The checks own the geometry (numbers) and predict pixel values from it; these helpers only
# turn it into the format's tables. Every image is written with min_weight = 0 (every ray
# traced: POV-Ray's adc_bailout 0), so that the scenes export to POV-Ray exactly.

#: Material defaults of the format (docs/scene-format.md, [materials.NAME]).
MATERIAL_DEFAULTS = {"color": WHITE, "ka": 0.2, "kd": 0.8, "ks": 0.5, "n": 20.0,
                     "plasticity": 1.0, "kr": 0.0, "kt": 0.0, "ior": 1.0}
#: A grid light's ``grid`` when left out (docs/scene-format.md, [[lights]]).
GRID_DEFAULTS = {"tube": (16, 1), "window": (8, 8)}


def camera(position: Sequence[float], look_at: Sequence[float], up: Sequence[float],
           fov: float) -> dict[str, Any]:
    """The ``[camera]`` table (``fov`` horizontal, degrees)."""
    return {"position": list(position), "look_at": list(look_at), "up": list(up),
            "fov": float(fov)}


def image(width: int, height: int, *, background: Sequence[float] = (0.0, 0.0, 0.0),
          max_depth: int = 5, depth_convention: str | None = None) -> dict[str, Any]:
    """The ``[image]`` table, always with ``min_weight = 0``."""
    im: dict[str, Any] = {"width": int(width), "height": int(height),
                          "background": list(background), "max_depth": int(max_depth),
                          "min_weight": 0.0}
    if depth_convention is not None:
        im["depth_convention"] = depth_convention
    return im


def material(color: Sequence[float] = WHITE, *, ka: float = 0.0, kd: float = 0.0,
             ks: float = 0.0, kr: float = 0.0, kt: float = 0.0, ior: float = 1.0,
             n: float | None = None) -> dict[str, Any]:
    """A material table; unlike the format's defaults every coefficient defaults to 0."""
    m: dict[str, Any] = {"color": list(color), "ka": ka, "kd": kd, "ks": ks}
    if kr:
        m["kr"] = kr
    if kt:
        m["kt"] = kt
    if ior != 1.0:
        m["ior"] = ior
    if n is not None:
        m["n"] = n
    return m


def shape(kind: str, *values: Any, mat: str, **optional: Any) -> dict[str, Any]:
    """An ``[[objects]]`` entry of shape ``kind``: positional values fill its fields in the
    order its oracle declares them (:mod:`optics_checks.shapes`), the rest by name."""
    return {**shapes.entry(kind, *values, **optional), "material": mat}


def plane(point: Sequence[float], normal: Sequence[float], mat: str) -> dict[str, Any]:
    """An infinite plane; its solid side is opposite ``normal``."""
    return shape("plane", point, normal, mat=mat)


def box(center: Sequence[float], size: Sequence[float], mat: str) -> dict[str, Any]:
    """An axis-aligned box."""
    return shape("box", center, size, mat=mat)


def rectangle(corner: Sequence[float], edge1: Sequence[float], edge2: Sequence[float],
              mat: str) -> dict[str, Any]:
    """A flat two-sided parallelogram ``corner + s·edge1 + t·edge2``, s, t in [0, 1]."""
    return shape("rectangle", corner, edge1, edge2, mat=mat)


def cone(base: Sequence[float], apex: Sequence[float], radius: float, mat: str
         ) -> dict[str, Any]:
    """A closed (capped) cone: base disc centre, apex, base radius."""
    return shape("cone", base, apex, radius, mat=mat)


def ambient_light(color: Sequence[float]) -> dict[str, Any]:
    """An ambient light entry."""
    return {"type": "ambient", "color": list(color)}


def directional_light(direction: Sequence[float], color: Sequence[float]) -> dict[str, Any]:
    """A directional light; ``direction`` is the way the light travels."""
    return {"type": "directional", "direction": list(direction), "color": list(color)}


def spot_light(position: Sequence[float], direction: Sequence[float], color: Sequence[float],
               *, profile: str, attenuation: Sequence[float] | None = None,
               **shape: float) -> dict[str, Any]:
    """A spotlight: ``profile="povray"`` with ``radius``, ``falloff``, ``tightness`` or
    ``profile="chapter"`` with ``angle`` (full opening), ``c_max``, ``c_min``."""
    light: dict[str, Any] = {"type": "spot", "position": list(position),
                             "direction": list(direction), "color": list(color),
                             "profile": profile, **shape}
    if attenuation is not None:
        light["attenuation"] = list(attenuation)
    return light


def window_grid_light(center: Sequence[float], axis1: Sequence[float],
                      axis2: Sequence[float], grid: Sequence[int] | None,
                      color: Sequence[float]) -> dict[str, Any]:
    """A rectangular light with strategy ``grid`` (POV-Ray's ``area_light``); ``grid``
    None leaves the key out (:data:`GRID_DEFAULTS` applies)."""
    out = {"type": "window", "center": list(center), "axis1": list(axis1),
           "axis2": list(axis2), "strategy": "grid", "color": list(color)}
    if grid is not None:
        out["grid"] = [int(g) for g in grid]
    return out


def scene(cam: dict[str, Any], img: dict[str, Any], materials: Mapping[str, dict[str, Any]],
          objects: Sequence[dict[str, Any]], lights: Sequence[dict[str, Any]],
          filter_convention: str | None = None) -> dict[str, Any]:
    """A scene dict; ``filter_convention`` (``"object"`` or ``"surface"``) sets
    ``[shading] filter``."""
    out: dict[str, Any] = {"camera": cam, "image": img, "materials": dict(materials),
                           "objects": list(objects), "lights": list(lights)}
    if filter_convention is not None:
        out["shading"] = {"filter": filter_convention}
    return out


def read_scene(path: str | Path) -> dict[str, Any]:
    """A scene file parsed into a plain dict (the inverse of :func:`write_scene`)."""
    import safe_io

    return safe_io.read_toml(path)


def with_max_depth_change(sc: Mapping[str, Any], delta: int) -> dict[str, Any]:
    """A copy of ``sc`` whose ``image.max_depth`` (default 5) changes by ``delta`` (≥ 1)."""
    out = dict(sc)
    im = dict(sc.get("image", {}))
    im["max_depth"] = max(1, int(im.get("max_depth", 5)) + delta)
    out["image"] = im
    return out


#: The largest attenuation coefficient a scene may hold (docs/hostile-input.md, "Documented
#: limits").
ATTENUATION_MAX = 1e12


def with_inverse_linear(sc: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``sc`` whose quadratic attenuation terms are made linear.

    ``[c, l, q]`` becomes ``[c, l + q·d_ref, 0]`` with ``d_ref`` the light's distance to
    ``camera.look_at``: the same attenuation at that distance, inverse-linear elsewhere.
    A linear term beyond the format's largest coefficient is set to that largest one, so
    that the edited scene stays legal (still inverse-linear, no longer equal at ``d_ref``).
    """
    out = dict(sc)
    look = sc["camera"]["look_at"]
    lights = []
    for light in sc.get("lights", []):
        light = dict(light)
        att = light.get("attenuation")
        if att is not None and att[2] != 0.0:
            pos = light.get("position", light.get("center", look))
            d_ref = math.dist(pos, look)
            linear = min(att[1] + att[2] * d_ref, ATTENUATION_MAX)
            light["attenuation"] = [att[0], linear, 0.0]
        lights.append(light)
    out["lights"] = lights
    return out


def brightness_bound(sc: Mapping[str, Any]) -> list[float]:
    """Largest value per channel that the lights and materials of ``sc`` can produce.

    Local term of a material: ``ka·P·ambient + Σ_lights colour·A_max·(kd·P + ks)`` with
    ``A_max = 1/C_const`` (attenuation decreases with distance; spot profiles and
    shadow filters are ≤ 1; a highlight is at most ``ks`` times the light). A ray is
    continued by reflection and transmission with total weight at most
    ``w = max(kr + kt)`` (under total internal reflection the transmitted share goes to
    the reflected ray), for at most ``max_depth`` levels, and may end on the background:
    bound = max(local, background) · Σ_{k=0..max_depth} w^k.
    """
    ambient = [0.0, 0.0, 0.0]
    lights = []
    for light in sc.get("lights", []):
        col = light.get("color", WHITE)
        if light["type"] == "ambient":
            ambient = [a + c for a, c in zip(ambient, col, strict=True)]
            continue
        c0 = light.get("attenuation", [1.0, 0.0, 0.0])[0]
        lights.append([c / c0 if c0 > 0 else math.inf for c in col])
    locals_, weight = [], 0.0
    for m in sc.get("materials", {}).values():
        m = {**MATERIAL_DEFAULTS, **m}
        p, pl = m["color"], m["plasticity"]
        spec = [m["ks"] * (pl + (1.0 - pl) * pc) for pc in p]
        locals_.append([m["ka"] * p[k] * ambient[k]
                        + sum(li[k] * (m["kd"] * p[k] + spec[k]) for li in lights)
                        for k in range(3)])
        weight = max(weight, m["kr"] + m["kt"])
    bg = sc["image"].get("background", [0.0, 0.0, 0.0])
    depth = int(sc["image"].get("max_depth", 5))
    series = sum(weight**k for k in range(depth + 1))
    return [max([bg[k]] + [lo[k] for lo in locals_]) * series for k in range(3)]


def with_lights_off(sc: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``sc`` with every light (ambient included) of colour 0."""
    out = dict(sc)
    out["lights"] = [{**light, "color": [0.0, 0.0, 0.0]} for light in sc.get("lights", [])]
    return out
