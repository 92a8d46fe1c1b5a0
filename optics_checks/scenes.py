"""Scene files for the render-level checks, in this project's TOML format (one small helper).

Only this module knows the format's key names, so a change of the format is a change
here. :func:`write_scene` serialises a plain dict; the builders return such dicts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

WHITE = [1.0, 1.0, 1.0]


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, Sequence):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _table(name: str, t: Mapping[str, Any], header: str = "[{}]") -> list[str]:
    return [header.format(name)] + [f"{k} = {_value(v)}" for k, v in t.items()] + [""]


def to_toml(scene: Mapping[str, Any]) -> str:
    """TOML text of a scene dict with keys camera, image, materials, objects, lights."""
    lines = _table("camera", scene["camera"]) + _table("image", scene["image"])
    for name, mat in scene.get("materials", {}).items():
        lines += _table(f"materials.{name}", mat)
    for obj in scene.get("objects", []):
        lines += _table("objects", obj, "[[{}]]")
    for light in scene.get("lights", []):
        lines += _table("lights", light, "[[{}]]")
    return "\n".join(lines)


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
        "image": {"width": 128, "height": 128, "background": [0.0, 0.0, 0.0],
                  "max_depth": depth},
        "materials": {
            "mirror": {"color": WHITE, "ka": 0.0, "kd": 0.0, "ks": 0.0, "kr": 1.0},
            "glow": {"color": WHITE, "ka": 1.0, "kd": 0.0, "ks": 0.0},
        },
        "objects": [
            {"shape": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 1.0, 0.0],
             "material": "mirror"},
            {"shape": "plane", "point": [0.0, 0.0, 0.0],
             "normal": [-math.sin(th), math.cos(th), 0.0], "material": "mirror"},
            {"shape": "sphere", "center": [radius * math.cos(al), radius * math.sin(al), 0.0],
             "radius": ball, "material": "glow"},
        ],
        "lights": [{"type": "ambient", "color": WHITE}],
    }


def lit_floor_scene(lights: list[dict[str, Any]], extra_objects: Sequence[dict[str, Any]] = (),
                    extra_materials: Mapping[str, dict[str, Any]] | None = None
                    ) -> dict[str, Any]:
    """A diffuse floor and a diffuse ball under the given lights (no ambient term)."""
    mats = {"matte": {"color": [0.8, 0.7, 0.6], "ka": 0.0, "kd": 1.0, "ks": 0.0}}
    mats.update(extra_materials or {})
    return {
        "camera": {"position": [0.0, -6.0, 4.0], "look_at": [0.0, 0.0, 0.5],
                   "up": [0.0, 0.0, 1.0], "fov": 60.0},
        "image": {"width": 96, "height": 72, "background": [0.0, 0.0, 0.0], "max_depth": 5},
        "materials": mats,
        "objects": [
            {"shape": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0],
             "material": "matte"},
            {"shape": "sphere", "center": [-1.2, 0.5, 0.6], "radius": 0.6, "material": "matte"},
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
    return {"shape": "sphere", "center": list(center), "radius": radius,
            "material": "filter"}, mat
