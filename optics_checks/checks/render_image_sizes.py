"""One uniform scene at several image sizes: every pixel the same closed form, whatever the
number of rays traced together.

A matte floor z = 0 seen straight from above (:data:`VIEW`, the view of
:mod:`.render_falloff`) under a directional light travelling along −(1, 0, 1)/√2, so
``cos θ = N·L̂ = 1/√2`` at every floor point. Every shadow ray leaves the visible floor
(|x| ≤ 6·tan 25° = 2.8) at 45° toward +x and crosses a clear, index-matched, coloured slab
x ∈ [3, 3.5] (0.1 ≤ z ≤ 100.1, 1000 wide in y), which no camera ray reaches. Its filter is
``S = k_t·colour`` (docs/chapter-formulas.md §2: once per object, or once per surface
crossing, S², in the declared ``shadow_filter`` convention), so every pixel is

    v = kd·C·L·S·cos θ + ka·C·ambient      (docs/chapter-formulas.md §2, §3).

The images are 1×1, 3×1, 1×3, 7×1 and 48×36 pixels: a renderer that decides a scale, a
guard or an array's layout from the batch (three rays mistaken for three colour rows, say)
fails at the size where it happens. Tolerance: :func:`._imaging.pixel_tolerance`.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import PIXEL_TOLERANCE_NOTE, convention, pixel_tolerance, render_all
from .render_falloff import VIEW

#: (width, height) of the images: 1, 3 (both ways), 7 and 1728 rays.
SIZES = ((1, 1), (3, 1), (1, 3), (7, 1), (48, 36))
KD, KA = 0.6, 0.1
COLOR = np.array([0.9, 0.8, 0.7])
AMBIENT = np.array([0.3, 0.3, 0.3])
LIGHT_COLOR = np.array([1.0, 1.0, 1.0])
#: The way the light travels; toward the light is L̂ = (1, 0, 1)/√2.
LIGHT_DIRECTION = (-1.0, 0.0, -1.0)
SLAB_KT = 0.9
SLAB_COLOR = np.array([1.0, 0.5, 0.25])
#: (centre, size) of the filter slab x ∈ [3, 3.5], z ∈ [0.1, 100.1].
SLAB = ((3.25, 0.0, 50.1), (0.5, 1000.0, 100.0))


def scene(width: int, height: int, filter_convention: str = "object") -> dict:
    """The floor, the light and the filter slab at ``width`` × ``height`` pixels."""
    slab = {"color": SLAB_COLOR.tolist(), "ka": 0.0, "kd": 0.0, "ks": 0.0, "kt": SLAB_KT,
            "ior": 1.0}
    return scenes.scene(
        VIEW.table(), scenes.image(width, height),
        {"floor": scenes.material(COLOR.tolist(), ka=KA, kd=KD), "slab": slab},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.box(list(SLAB[0]), list(SLAB[1]), "slab")],
        [scenes.directional_light(list(LIGHT_DIRECTION), LIGHT_COLOR.tolist()),
         scenes.ambient_light(AMBIENT.tolist())], filter_convention)


def predicted(filter_convention: str = "object") -> np.ndarray:
    """v (3,) = kd·C·L·S·cos θ + ka·C·ambient, S = k_t·colour once per object or per
    crossing (two crossings) (docs/chapter-formulas.md §2, §3)."""
    s = SLAB_KT * SLAB_COLOR
    if filter_convention == "surface":
        s = s * s
    return KD * COLOR * LIGHT_COLOR * s * math.sqrt(0.5) + KA * COLOR * AMBIENT


@check("render_image_sizes", "render", {"render"},
       "a matte floor under a directional light filtered by a coloured slab, rendered at "
       "1×1, 3×1, 1×3, 7×1 and 48×36 pixels: every pixel equals kd·C·L·S·cos θ + ambient "
       "whatever the number of rays traced together")
def render_image_sizes(s: Subject) -> Outcome:
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, {f"image_size_{w}x{h}": scene(w, h, conv) for w, h in SIZES})
    pred = predicted(conv)
    parts = []
    for w, h in SIZES:
        img = imgs[f"image_size_{w}x{h}"]
        err = np.abs(img - pred).reshape(-1)  # every channel of every pixel a case
        tol = np.broadcast_to(pixel_tolerance(s, pred), img.shape).reshape(-1)
        rows, cols = np.divmod(np.arange(w * h), w)
        ctx = {"size": np.tile([w, h], (3 * w * h, 1)), "row": np.repeat(rows, 3),
               "col": np.repeat(cols, 3), "channel": np.tile(np.arange(3), w * h),
               "rendered": img.reshape(-1), "predicted": np.tile(pred, w * h)}
        parts.append(worst_case(err, tol, ctx, f"|v − kd·C·L·S·cos θ − ambient| ({w}×{h})"))
    out = combine(*parts)
    out.message += PIXEL_TOLERANCE_NOTE
    return out
