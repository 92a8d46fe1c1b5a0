"""Scenes of the geometric (sub-pixel) render checks, as scene dicts of this project's format.

Each builder takes the geometry the check chose (the check predicts from the same
numbers) and returns a dict for :func:`optics_checks.scenes.write_scene`. The scenes are
written so that every renderer can show them without a shading model: emitters are
ambient-only materials under one ambient light of colour 1 (radiance = colour), mirrors
are ``kr = 1`` and nothing else, glass is clear (``kt = 1``). Emitting rectangles have
``edge1 × edge2`` toward the viewer, the side a one-sided (physically based) area
emitter lights. Images trace every ray (``min_weight = 0``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from . import scenes

WHITE = [1.0, 1.0, 1.0]
BLACK = [0.0, 0.0, 0.0]


def _emitter(color: Sequence[float] = WHITE) -> dict[str, Any]:
    return scenes.material(list(color), ka=1.0)


def _rect(spec: Mapping[str, Sequence[float]], mat: str) -> dict[str, Any]:
    return scenes.rectangle(spec["corner"], spec["edge1"], spec["edge2"], mat)


def edge_scene(cam: dict[str, Any], width: int, height: int, emitter: Mapping[str, Any],
               *, max_depth: int = 2, extra_materials: Mapping[str, dict] | None = None,
               extra_objects: Sequence[dict[str, Any]] = (),
               background: Sequence[float] = BLACK,
               filter_convention: str | None = None) -> dict[str, Any]:
    """A white emitting rectangle (``corner, edge1, edge2``), seen directly or through
    ``extra_objects`` (mirrors, glass), on a black background."""
    mats = {"emitter": _emitter(), **(extra_materials or {})}
    return scenes.scene(cam, scenes.image(width, height, background=background,
                                          max_depth=max_depth),
                        mats, [*extra_objects, _rect(emitter, "emitter")],
                        [scenes.ambient_light(WHITE)], filter_convention)


def glass(ior: float) -> dict[str, Any]:
    """Clear glass: ``kt = 1``, no reflection, no local shading."""
    return scenes.material(WHITE, kt=1.0, ior=ior)


def mirror() -> dict[str, Any]:
    """A perfect mirror: ``kr = 1`` and nothing else."""
    return scenes.material(WHITE, kr=1.0)


def corridor_scene(cam: dict[str, Any], width: int, height: int, half_width: float,
                   marker: Sequence[float], radius: float, max_depth: int) -> dict[str, Any]:
    """Two parallel plane mirrors ``x = ±half_width`` facing each other, and a small
    glowing sphere between them."""
    return scenes.scene(
        cam, scenes.image(width, height, max_depth=max_depth),
        {"mirror": mirror(), "glow": _emitter()},
        [scenes.plane([half_width, 0.0, 0.0], [-1.0, 0.0, 0.0], "mirror"),
         scenes.plane([-half_width, 0.0, 0.0], [1.0, 0.0, 0.0], "mirror"),
         {"shape": "sphere", "center": list(marker), "radius": radius, "material": "glow"}],
        [scenes.ambient_light(WHITE)])


def highlight_scene(cam: dict[str, Any], width: int, height: int, center: Sequence[float],
                    radius: float, light: Sequence[float], *, ks: float, shininess: float,
                    color: Sequence[float], plasticity: float) -> dict[str, Any]:
    """A sphere with a Blinn highlight only (``kd = ka = 0``) under one white point light."""
    mat = scenes.material(list(color), ks=ks, n=shininess)
    if plasticity != 1.0:
        mat["plasticity"] = plasticity
    return scenes.scene(
        cam, scenes.image(width, height, max_depth=1), {"shiny": mat},
        [{"shape": "sphere", "center": list(center), "radius": radius, "material": "shiny"}],
        [scenes.point_light(light, WHITE)])


def tir_box_scene(cam: dict[str, Any], width: int, height: int, center: Sequence[float],
                  size: Sequence[float], ior: float, emitter: Mapping[str, Any],
                  filter_convention: str) -> dict[str, Any]:
    """A glass box (``kt = 1``), a red emitting rectangle and a blue background; four
    levels (entry, inner face, exit, background)."""
    return scenes.scene(
        cam, scenes.image(width, height, background=[0.0, 0.0, 1.0], max_depth=4),
        {"glass": glass(ior), "emitter": _emitter([1.0, 0.0, 0.0])},
        [scenes.box(center, size, "glass"), _rect(emitter, "emitter")],
        [scenes.ambient_light(WHITE)], filter_convention)


# Scenes of the shading-rule checks (render_lobe, render_weights, render_combined) ---------

def uniform_mirror_scene(cam: dict[str, Any], width: int, height: int, mirror_point,
                         mirror_normal, kr: float, emitter_point, emitter_normal,
                         emitter_color: Sequence[float]) -> dict[str, Any]:
    """A plane mirror of weight ``kr`` (no local shading) filling the view, reflecting an
    emitting plane that fills every reflected ray's view: every pixel is ``kr·E``."""
    mirror_mat = scenes.material(WHITE, kr=kr)
    return scenes.scene(
        cam, scenes.image(width, height, max_depth=2),
        {"mirror": mirror_mat, "emitter": _emitter(emitter_color)},
        [scenes.plane(list(mirror_point), list(mirror_normal), "mirror"),
         scenes.plane(list(emitter_point), list(emitter_normal), "emitter")],
        [scenes.ambient_light(WHITE)])


def filter_slab_scene(cam: dict[str, Any], width: int, height: int,
                      slabs: Sequence[tuple[Sequence[float], float, Sequence[float],
                                            Sequence[float]]],
                      emitter_point, emitter_normal, emitter_color: Sequence[float],
                      filter_convention: str) -> dict[str, Any]:
    """Index-matched transparent boxes ``(colour, kt, centre, size)`` (no local shading)
    in front of an emitting plane; index-matched crossings cost no level."""
    mats = {"emitter": _emitter(emitter_color)}
    objs = []
    for i, (col, kt, center, size) in enumerate(slabs):
        mats[f"slab{i}"] = scenes.material(list(col), kt=kt)
        objs.append(scenes.box(list(center), list(size), f"slab{i}"))
    objs.append(scenes.plane(list(emitter_point), list(emitter_normal), "emitter"))
    return scenes.scene(cam, scenes.image(width, height, max_depth=2,
                                          depth_convention="povray"),
                        mats, objs, [scenes.ambient_light(WHITE)], filter_convention)


def lit_plane_scene(cam: dict[str, Any], width: int, height: int, floor: Mapping[str, Any],
                    lights: Sequence[dict[str, Any]],
                    extra_materials: Mapping[str, dict] | None = None,
                    extra_objects: Sequence[dict[str, Any]] = (),
                    filter_convention: str | None = None) -> dict[str, Any]:
    """The floor ``z = 0`` of material ``floor`` under ``lights`` (ambient entries too),
    with optional extra objects; index-matched crossings cost no level."""
    return scenes.scene(
        cam, scenes.image(width, height, max_depth=3, depth_convention="povray"),
        {"floor": dict(floor), **(extra_materials or {})},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"), *extra_objects],
        list(lights), filter_convention)
