"""Generations at the depth limit: rays at and below ``max_depth`` in one batch, and one ray.

A tracer that traces a generation (every ray of one recursion step) at once must treat each
ray by its own level. Two scenes (docs/chapter-formulas.md §11's recursion), no lights but
an ambient 1, every coefficient that is not named 0:

* ``mixed`` (``depth_convention = "povray"``: an index-matched crossing costs no level;
  ``max_depth = 3``, the camera ray being level 1): the eye looks along +x through a clear
  pane x ∈ [1, 2] whose upper half (z > 0) is glass (index 1.5, two levels) and lower half
  index-matched (index 1, none), at a thin target slab x ∈ [4, 4.5] (index 1, ``ka = 1``,
  colour C, ``kt = ½``) before a background B. A ray through the glass meets the target at
  level 3 = the limit, in the same generation as the rays through the matched half (level
  1), which go on through the target. Its pixel is the target's ambient term alone: **C**
  (the clear glass filters by 1). A tracer that lets a ray at the limit reflect (weight 1
  instead of nothing) adds the target again through the glass' back face; one that lets it
  refract adds the target's back face and B. Judged: the pixels whose 8 neighbours' centres
  have d_z > 0 (every ray of their footprint crosses the glass half only).
* ``single`` (1×1 pixel, fov 10°): the eye looks along +x at a mirror plane x = 2
  (``kr = 0.6``) that sends the one camera ray back to an emitting plane x = −2 (radiance
  E, behind the eye): **0.6·E**. A generation of exactly one reflected ray must be traced.

Pass: every judged pixel within :func:`._imaging.pixel_tolerance` of the prediction.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_image_output import scene_result
from .render_weights import per_channel

W = H = 24
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 60.0)
C = (0.6, 0.3, 0.8)
B = (0.2, 0.9, 0.4)
E = (0.7, 0.5, 0.9)
KR = 0.6
SINGLE_VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 10.0)


def mixed_scene(filter_convention: str = "object") -> dict:
    """The half-glass, half-matched pane before the ambient target slab."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, background=B, max_depth=3, depth_convention="povray"),
        {"glass": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=1.5),
         "matched": scenes.material([1.0, 1.0, 1.0], kt=1.0),
         "target": scenes.material(list(C), ka=1.0, kt=0.5)},
        [scenes.box([1.5, 0.0, 500.0], [1.0, 1000.0, 1000.0], "glass"),
         scenes.box([1.5, 0.0, -500.0], [1.0, 1000.0, 1000.0], "matched"),
         scenes.box([4.25, 0.0, 0.0], [0.5, 1000.0, 1000.0], "target")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def single_scene(filter_convention: str = "object") -> dict:
    """One pixel: a mirror before the eye, an emitter behind it."""
    return scenes.scene(
        SINGLE_VIEW.table(), scenes.image(1, 1, max_depth=2),
        {"mirror": scenes.material([1.0, 1.0, 1.0], kr=KR),
         "emitter": scenes.material(list(E), ka=1.0)},
        [scenes.plane([2.0, 0.0, 0.0], [-1.0, 0.0, 0.0], "mirror"),
         scenes.plane([-2.0, 0.0, 0.0], [1.0, 0.0, 0.0], "emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def mixed_mask() -> np.ndarray:
    """Pixels whose 8 neighbours' centres look upward (d_z > 0): through the glass only."""
    up = np.pad(VIEW.rays(W, H)[..., 2] > 0, 1, mode="edge")
    keep = np.ones((H, W), bool)
    for di in (0, 1, 2):
        for dj in (0, 1, 2):
            keep &= up[di : di + H, dj : dj + W]
    return keep


@check("render_generations", "render", {"render"},
       "a ray at max_depth beside rays below it in one generation ends there (pixel = the "
       "target's ambient C alone); a generation of one reflected ray is traced (0.6·E)")
def render_generations(s: Subject) -> Outcome:
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, {"generations_mixed": mixed_scene(conv),
                          "generations_single": single_scene(conv)})
    parts, per_scene = [], []
    keep = mixed_mask()
    # a ray at the depth limit has no children, docs/chapter-formulas.md §11
    cases = (("mixed", np.broadcast_to(np.asarray(C), (H, W, 3)), keep),
             ("single", np.full((1, 1, 3), KR) * np.asarray(E), np.ones((1, 1), bool)))
    for name, pred, mask in cases:
        img = imgs[f"generations_{name}"]
        err = np.where(mask[..., None], np.abs(img - pred), 0.0)
        part = per_channel(s, f"render_generations_{name}", img, err,
                           pixel_tolerance(s, pred), f"|pixel − prediction| ({name})",
                           {"value": img, "predicted": pred})
        parts.append(part)
        per_scene.append(scene_result(f"generations_{name}", part))
    out = combine(*parts, notes=[f"mixed: {int(keep.sum())} px judged (the glass half)"])
    out.scenes = per_scene
    return out
