"""A single camera ray leaving a solid straight into a touching one.

The *touching* scene of :mod:`.render_media_overlap` (the eye inside slab A, n_A = 2, whose
face x = 2 touches slab B, n_B = 1.4, in front of an ambient-lit emitter E), rendered as a
1 × 1 image, so every generation holds one ray and the ray that leaves A is the only one
leaving (the held-out mutant 393 skipped the touching rule for exactly that generation).
The camera looks along (cos θ₀, sin θ₀, 0) with a 2° field: leaving A into B keeps
n·sin θ, so the ray goes on iff n_A sin θ₀ < n_B (docs/chapter-formulas.md §11); a zero
air gap instead reflects it totally once n_A sin θ₀ > 1. Two images:

* sin θ₀ = 0.6: 1.2 < 1.4, lit, the pixel is E (an air gap gives TIR: black);
* sin θ₀ = 0.8: 1.6 > 1.4, TIR at x = 2 and at x = −2 (1.6 > 1), black.

The pixel's footprint spans sin θ₀ ± 0.015, inside one side of both criteria, so a centre
sample and an area average agree. Pass: each pixel within
:func:`._imaging.pixel_tolerance` of E or 0. Skips where the adapter declares
``fresnel_free_glass`` or ``overlapping_solids`` in ``render_limits``.
"""

from __future__ import annotations

import math

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all, require_render_model
from .render_image_output import scene_result
from .render_media_overlap import TOUCHING, E
from .render_media_overlap import scene as media_scene
from .render_weights import per_channel

SINES = {"lit": 0.6, "tir": 0.8}
FOV = 2.0


def scene(sin0: float, filter_convention: str = "object") -> dict:
    """The touching slabs seen by one pixel along sin θ₀ = ``sin0``."""
    sc = media_scene("touching", filter_convention)
    c = math.sqrt(1.0 - sin0 * sin0)
    sc["camera"] = View((0.0, 0.0, 0.0), (c, sin0, 0.0), (0.0, 0.0, 1.0), FOV).table()
    sc["image"]["width"] = sc["image"]["height"] = 1
    return sc


def lit(sin0: float) -> bool:
    """No total reflection leaving A into B: n_A sin θ₀ < n_B (docs/chapter-formulas.md §11)."""
    return TOUCHING[0] * sin0 < TOUCHING[1]


@check("render_lone_leaving", "render", {"render"},
       "a one-pixel image whose only ray leaves a solid into a touching one: lit (E) iff "
       "n_A sin θ0 < n_B, with no air gap")
def render_lone_leaving(s: Subject) -> Outcome:
    require_render_model(s, "fresnel_free_glass", "overlapping_solids")
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, {f"lone_{k}": scene(v, conv) for k, v in SINES.items()})
    parts, per_scene, notes = [], [], []
    for k, v in SINES.items():
        img = imgs[f"lone_{k}"]
        # lit iff no face reflects totally, docs/chapter-formulas.md §11
        pred = np.broadcast_to(np.asarray(E) if lit(v) else np.zeros(3), img.shape)
        part = per_channel(s, f"render_lone_leaving_{k}", img, np.abs(img - pred),
                           pixel_tolerance(s, pred), f"|pixel − {'E' if lit(v) else '0'}| "
                           f"(sin θ0 = {v:g})", {"value": img, "predicted": pred})
        parts.append(part)
        per_scene.append(scene_result(f"lone_{k}", part))
        notes.append(f"sin θ0 = {v:g}: {'lit' if lit(v) else 'TIR'} predicted, pixel "
                     f"{np.round(img.reshape(-1), 4).tolist()}")
    out = combine(*parts, notes=notes)
    out.scenes = per_scene
    return out
