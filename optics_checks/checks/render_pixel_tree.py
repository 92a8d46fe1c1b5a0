"""One pixel whose own ray tree outgrows what a tracer may hold as one generation.

:mod:`.render_branching_tree`'s model (glass slabs with ``kr`` and ``kt`` both > 0, white,
``ka`` = 0.02, no ``kd``, ``ks``; parallel faces, no total reflection, so the face a ray
meets next depends only on its region and direction) with the eye *inside* the stack: eight
slabs z ∈ [2k + 1, 2k + 2], k = −4 … 3, the eye at z = ½ in the gap (0, 1) between the
fourth and the fifth, looking up (+z). Rays now leave the stack only past its outer slabs,
so the tree of one camera ray fills up: with ``max_depth`` = 15 its level 15 holds 15,596
hitting rays (31,516 in all), and the image is a single pixel. The value is the dynamic
programme's (:func:`.render_branching_tree.tree` started in the eye's gap):

    v = ka·A·Σ_{L ≤ 15} Σ_{rays of level L that hit} w.

A tracer that splits a generation too large for its memory must then split one pixel's
rays (the reference splits by pixel ranges, and by halves when a generation is one
pixel's: its ``ray_cap`` is about 10,800 here, lowered by a black sphere light of 16
points that casts shadows and shades nothing, kd = ks = 0); one that can split only by
pixels never finishes, one that loses a part renders too little. The value is the same over the
pixel's footprint, so centre sampling and area averaging agree. Pass: the pixel within
:func:`._imaging.pixel_tolerance` of v. Skips where the adapter declares
``render_limits["chapter_shading"]`` or ``["fresnel_free_glass"]``.
"""

from __future__ import annotations

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from . import render_branching_tree as bt
from ._imaging import View

SLABS, BELOW = 8, 4  # slabs k = −4 … 3 at z ∈ [2k + 1, 2k + 2]; the eye above the 4th
DEPTH = 15  # 16 is the tracer's limit: a control adding a level must still render
START = 2 * BELOW  # the gap region holding the eye (regions counted from below)
KA = 0.02  # Σ w ≈ 55 here: the pixel stays below 1 (an output that clips at 1 can show it)
VIEW = View((0.0, 0.0, 0.5), (0.0, 0.0, 1.5), (0.0, 1.0, 0.0), 10.0)


def scene(filter_convention: str = "object") -> dict:
    """The eight slabs around the upward-looking eye, the ambient and the black sphere light."""
    return scenes.scene(
        VIEW.table(), scenes.image(1, 1, max_depth=DEPTH),
        {"slab": scenes.material([1.0, 1.0, 1.0], ka=KA, kr=bt.KR, kt=bt.KT, ior=bt.IOR)},
        [scenes.box([0.0, 0.0, 2.0 * k + 1.5], [200.0, 200.0, 1.0], "slab")
         for k in range(-BELOW, SLABS - BELOW)],
        [scenes.ambient_light(list(bt.AMBIENT)),
         {"type": "sphere", "center": [0.0, 0.0, -20.0], "radius": 0.5, "samples": 16,
          "color": [0.0, 0.0, 0.0]}],
        filter_convention)


@check("render_pixel_tree", "render", {"render"},
       "one pixel inside eight glass slabs with kr and kt: its own tree (15,596 rays at "
       "level 15) is traced whole: the pixel = ka·A·Σ w over the hits")
def render_pixel_tree(s: Subject) -> Outcome:
    return bt.judge_tree(s, "pixel_tree", scene, KA, SLABS, DEPTH, START)
