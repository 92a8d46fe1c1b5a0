"""Terms that only show in combination: ambient with several lights, a highlight in a shadow.

* ``render_ambient_lights``: a matte floor (ka, kd, coloured) under two ambient entries,
  two point lights, a directional light and a spotlight pointing away from the floor (it
  must add nothing: the floor is behind it), all of different colours. Rendering is linear
  in the lights and the ambient term is added once per point, not once per light
  (docs/chapter-formulas.md §3: ``C = Σ_ambient La·S_a + Σ_lights …``), so

      I(ambients + lights) = I(ambients only) + Σ_j I(light j only),

  pixel by pixel, and the ambient-only image is uniform, ``ka·P·Σ La`` (several ambient
  entries add). The tolerance is the sum of the pixel tolerances of the images involved.
* ``render_highlight_in_shadow``: a floor with a diffuse and a Blinn term under a point
  light, then a spotlight, whose every shadow ray crosses one index-matched coloured slab
  (filter S = kt·P; the camera is under the slab and never sees it). The shadow
  multiplies the whole light (docs/chapter-formulas.md §3: ``F = colour × … ×
  visibility`` multiplies the diffuse and the specular term), so the image with the
  slab is ``V·`` the image without it, per channel at every pixel, highlight included:
  ``V = S`` (``object`` convention) or ``S²`` (``surface``). Each scene must show a
  highlight (brighter than any diffuse value can be).

Both are relations between images of one renderer, linear in each pixel's value, so a
centre-sampling and an area-averaging renderer satisfy them alike. Both need the chapter's
shading and skip where the adapter declares ``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import numpy as np

from .. import render_scenes, scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_highlight import require_chapter_shading
from .render_weights import per_channel

W, H = 64, 48

# Ambient with several lights -----------------------------------------------------------
TOP = View((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0)
MATTE = scenes.material([0.9, 0.8, 0.7], ka=0.4, kd=0.6)
AMBIENTS = ((0.2, 0.25, 0.3), (0.1, 0.05, 0.0))
LIGHTS = (scenes.point_light([1.0, 0.5, 2.0], [1.0, 0.5, 0.2]),
          scenes.point_light([-1.0, -0.5, 3.0], [0.2, 0.6, 1.0]),
          scenes.directional_light([0.3, 0.2, -1.0], [0.5, 0.5, 0.5]),
          # a spotlight pointing away from the floor: every floor point is behind it
          scenes.spot_light([0.0, 0.0, 1.0], [0.0, 0.1, 1.0], [1.0, 1.0, 1.0],
                            profile="povray", radius=30.0, falloff=60.0))
#: Index in LIGHTS of the light that must add nothing.
AWAY = 3

# A highlight inside a coloured shadow --------------------------------------------------
SIDE = View((-3.0, 0.0, 1.5), (-1.2, 0.0, 0.0), (0.0, 0.0, 1.0), 50.0)
SHINY_KD, SHINY_KS, SHINY_P = 0.3, 0.7, (0.9, 0.9, 0.9)
SHINY = scenes.material(list(SHINY_P), kd=SHINY_KD, ks=SHINY_KS, n=20.0)
SPOT_LIGHT = scenes.point_light([2.5, 0.0, 4.0], [1.0, 1.0, 1.0])
#: The same light as a spotlight aimed at the highlight (POV-Ray profile, exact export),
#: white by default (no ``color``: a default read wrong shows).
CONE_LIGHT = {k: v for k, v in scenes.spot_light(
    [2.5, 0.0, 4.0], [-4.0, 0.0, -4.0], [1.0, 1.0, 1.0], profile="povray", radius=25.0,
    falloff=40.0, tightness=2.0).items() if k != "color"}
#: (colour, kt): the slab z ∈ [2.5, 2.6], 40 × 40, between the floor and the light.
SLAB_COLOR, SLAB_KT = (1.0, 0.5, 0.2), 0.8


def ambient_scenes(s: Subject) -> dict[str, dict]:
    """Everything, the ambients alone, each light alone."""
    amb = [scenes.ambient_light(list(a)) for a in AMBIENTS]
    out = {"ambient_all": render_scenes.lit_plane_scene(TOP.table(), W, H, MATTE,
                                                        [*amb, *LIGHTS]),
           "ambient_only": render_scenes.lit_plane_scene(TOP.table(), W, H, MATTE, amb)}
    for j, light in enumerate(LIGHTS):
        out[f"ambient_light{j}"] = render_scenes.lit_plane_scene(TOP.table(), W, H, MATTE,
                                                                 [light])
    return out


def shadow_scenes(s: Subject) -> dict[str, dict]:
    """The shiny floor with and without the slab, in the declared filter convention."""
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    slab = scenes.box([0.0, 0.0, 2.55], [40.0, 40.0, 0.1], "slab")
    mat = {"slab": scenes.material(list(SLAB_COLOR), kt=SLAB_KT)}
    out = {}
    for tag, light in (("point", SPOT_LIGHT), ("spot", CONE_LIGHT)):
        out[f"shiny_lit_{tag}"] = render_scenes.lit_plane_scene(
            SIDE.table(), W, H, SHINY, [light], filter_convention=conv)
        out[f"shiny_shadowed_{tag}"] = render_scenes.lit_plane_scene(
            SIDE.table(), W, H, SHINY, [light], mat, [slab], filter_convention=conv)
    return out


@check("render_ambient_lights", ("render", "shading"), {"render"},
       "ambient + several lights = ambient alone + each light alone, pixel by pixel, and "
       "the ambient alone is ka·P·Σ ambient: the ambient term is added once, not per light")
def render_ambient_lights(s: Subject) -> Outcome:
    require_chapter_shading(s)
    imgs = render_all(s, ambient_scenes(s))
    parts = []
    # ambient term S_a·Σ La, docs/chapter-formulas.md §3
    amb = MATTE["ka"] * np.asarray(MATTE["color"]) * np.sum(AMBIENTS, axis=0)
    only = imgs["ambient_only"]
    parts.append(per_channel(s, "render_ambient_lights_only", only, np.abs(only - amb),
                              pixel_tolerance(s, np.broadcast_to(amb, only.shape)),
                              "|ambient-only pixel − ka·P·Σ La|",
                              {"value": only, "predicted": np.broadcast_to(amb, only.shape)}))
    singles = [imgs[f"ambient_light{j}"] for j in range(len(LIGHTS))]
    total = only + sum(singles)
    full = imgs["ambient_all"]
    if not all(np.any(x > 0) for j, x in enumerate(singles) if j != AWAY):
        return Outcome(False, message="the single-light images are black: vacuous")
    # a spotlight lights nothing behind it (docs/chapter-formulas.md §8: 0 outside the cone)
    away = singles[AWAY]
    parts.append(per_channel(s, "render_ambient_lights_away", away, np.abs(away),
                              pixel_tolerance(s, np.zeros_like(away)),
                              "|pixel| under a spotlight pointing away",
                              {"value": away}))
    bound = pixel_tolerance(s, full) + pixel_tolerance(s, only) + sum(
        pixel_tolerance(s, x) for x in singles)
    parts.append(per_channel(s, "render_ambient_lights_all", full, np.abs(full - total),
                              bound, "|I(all) − I(ambient) − Σ I(light j)|",
                              {"all": full, "sum_of_parts": total}))
    notes = [f"ambient alone {np.round(only.reshape(-1, 3).mean(0), 6).tolist()} vs "
             f"{np.round(amb, 6).tolist()}; all − parts at most "
             f"{float(np.max(np.abs(full - total))):.2g}"]
    return combine(*parts, notes=notes)


@check("render_highlight_in_shadow", ("render", "shading"), {"render"},
       "under a coloured filter's shadow the whole light is filtered, highlight included: "
       "shadowed = V·unshadowed per channel at every pixel (V = S or S², as declared)")
def render_highlight_in_shadow(s: Subject) -> Outcome:
    require_chapter_shading(s)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, shadow_scenes(s))
    # visibility = the filter's product along the shadow ray, docs/chapter-formulas.md §2
    v = (SLAB_KT * np.asarray(SLAB_COLOR)) ** (1 if conv == "object" else 2)
    # diffuse values are at most kd·P·C; a highlight adds up to ks (docs/chapter-formulas.md §3)
    diffuse_max = SHINY_KD * max(SHINY_P)
    parts, notes = [], []
    for tag in ("point", "spot"):
        lit, shadowed = imgs[f"shiny_lit_{tag}"], imgs[f"shiny_shadowed_{tag}"]
        if float(np.max(lit)) < diffuse_max + 0.5 * SHINY_KS:
            parts.append(Outcome(False, message=f"{tag} light: no highlight: brightest pixel "
                                 f"{float(np.max(lit)):.3g} < {diffuse_max + 0.5 * SHINY_KS:.3g}"
                                 " (the check would be vacuous)"))
            continue
        pred = v * lit
        bound = pixel_tolerance(s, shadowed) + v * pixel_tolerance(s, lit)
        parts.append(per_channel(s, f"render_highlight_in_shadow_{tag}", shadowed,
                                  np.abs(shadowed - pred), bound,
                                  f"|shadowed − V·unshadowed| ({tag} light)",
                                  {"shadowed": shadowed, "predicted": pred}))
        r, c = np.unravel_index(np.argmax(lit[..., 1]), lit.shape[:2])
        notes.append(f"{tag} light: at the highlight ({r}, {c}) "
                     f"{np.round(shadowed[r, c], 5).tolist()} vs "
                     f"{np.round(pred[r, c], 5).tolist()}")
    notes.insert(0, f"V = {np.round(v, 4).tolist()} ({conv})")
    return combine(*parts, notes=notes)
