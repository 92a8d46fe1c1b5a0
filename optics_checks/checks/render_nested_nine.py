"""Nine nested clear slabs: a ray inside eight solids enters a ninth.

The eye, in air, looks along +x through nine strictly nested clear slabs
S1 ⊃ S2 ⊃ … ⊃ S9 (S_k: x ∈ [k, 20 − k], 1000 wide in y and z; ``kt = 1``, ``kr = 0``, no
local shading, no Fresnel) to an emitting plane x = 21 of radiance E. Every face is
parallel to x = 0 and each one's n1 is the index of the medium the ray is in, so
n·sin θ is conserved (Snell, docs/chapter-formulas.md §11): sin θ_k = sin θ0/n_k < 1
inside S_k, and back in the air the ray has its first direction. Every ray crosses the
18 faces and lands on the emitter: a uniform image E (``max_depth`` 19, one level per
face and the camera ray).

Unlike :mod:`.render_media_overlap`'s deep scene (where a ray steps into two touching
solids at once), no face here is shared: the ninth solid is entered by an ordinary
crossing, the first time a ray is inside more solids than eight. A renderer whose medium
stack does not grow on that crossing fails to render it, or loses a medium and refracts
with the wrong index (a different image). No solids overlap or touch, so POV-Ray's
interior list applies. Pass: every pixel within :func:`._imaging.pixel_tolerance` of E
(the margin ``1 − sin θ0`` is positive everywhere, so every pixel is judged). Skips where
the adapter declares ``render_limits["fresnel_free_glass"]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, render_all, require_render_model
from .render_camera_in_glass import judge_lit
from .render_image_output import scene_result

W = H = 16
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 84.0)
E = (0.6, 0.5, 0.8)
#: Indices of S1 … S9.
INDICES = (1.3, 1.6, 1.4, 1.9, 1.5, 1.7, 2.0, 2.1, 1.8)
EMITTER_X = 21.0
DEPTH = 2 * len(INDICES) + 1


def scene(filter_convention: str = "object") -> dict:
    """The nine nested slabs and the emitter."""
    mats = {f"s{k}": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n)
            for k, n in enumerate(INDICES, start=1)}
    objs = [scenes.box([10.0, 0.0, 0.0], [20.0 - 2.0 * k, 1000.0, 1000.0], f"s{k}")
            for k in range(1, len(INDICES) + 1)]
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=DEPTH),
        {**mats, "emitter": scenes.material(list(E), ka=1.0)},
        [*objs, scenes.plane([EMITTER_X, 0.0, 0.0], [-1.0, 0.0, 0.0], "emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def margin() -> np.ndarray:
    """``1 − sin θ0`` (H, W) at the pixel centres: > 0, every ray lit."""
    d = VIEW.rays(W, H)
    if np.any(np.abs(d[..., 1:]) >= d[..., :1]):  # pragma: no cover - a design guard
        raise AssertionError("a camera ray meets a side face first")
    return 1.0 - np.sqrt(np.maximum(0.0, 1.0 - d[..., 0] ** 2))


@check("render_nested_nine", "render", {"render"},
       "nine strictly nested clear slabs: a ray inside eight solids enters a ninth by an "
       "ordinary crossing; n·sin θ is conserved, so every ray reaches the emitter "
       "(uniform E)")
def render_nested_nine(s: Subject) -> Outcome:
    require_render_model(s, "fresnel_free_glass")
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"nested_nine": scene(conv)})["nested_nine"]
    part, note = judge_lit(s, "render_nested_nine", img, margin(), E, "nine nested")
    out = combine(part, notes=[note])
    out.scenes = [scene_result("nested_nine", part)]
    return out
