"""A totally reflected ray stays inside its solid: the next solid it enters is entered from
that solid's medium, not from the air beyond the face that reflected it.

The camera of :mod:`.render_camera_in_glass` (same view, image and lit-or-black
judgement) sits inside a clear block A of index n_a (faces x = −3 and x = 3, 1000 wide in
y and z), looking along +x. Behind the eye, inside A, are a clear slab B of the lower index
n_b (x ∈ [−2, −1.5]) and, beyond it, an emitting plane x = −2.5 facing +x. All faces are
parallel, so n·sin θ is conserved (Snell, docs/chapter-formulas.md §11), with θ0 the camera
ray's angle (cos θ0 = d_x):

* at A's face x = 3 a ray leaves into the air iff n_a sin θ0 < 1, and meets nothing
  (black); otherwise it reflects totally, back along −x, still inside A;
* at B's face x = −1.5 it enters B from A: it reflects totally again iff
  n_a sin θ0 > n_b (then, bouncing between B and x = 3 past ``max_depth = 4``, black);
  otherwise it crosses B back into A with the same direction and lands on the emitter, E.

So the image is a lit ring: lit iff ``√(1 − (n_b/n_a)²) < d_x < √(1 − 1/n_a²)`` (exact).
A renderer that lets a totally reflected ray carry the medium stack of the crossing it did
not make (the ray "left" A, so it is in the air) enters B from index 1: it never reflects
totally there, and every ray outside the inner disc is lit. Pixels whose 8 neighbours'
centres are not all on their side of either boundary are not judged (a centre-sampling
and an area-averaging renderer alike). Pass: every judged pixel within the pixel
tolerance of E or 0, for (n_a, n_b) = (2.5, 1.5) and (2.2, 1.3) (the ring between
23.6° and 36.9°, and 27.0° and 36.2°, off axis: both circles inside the image, whose
edges are 42° off axis, so no boundary meets a border pixel, whose footprint the
neighbour rule cannot bound on its outer side). Skips where the adapter declares
``render_limits["fresnel_free_glass"]``.
"""

from __future__ import annotations

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from . import render_camera_in_glass as in_glass
from .render_eye_inner_solid import block_scene

#: (n_a, n_b): the eye's block and the slab behind the eye inside it.
INDICES = ((2.5, 1.5), (2.2, 1.3))
BLOCK = ((0.0, 0.0, 0.0), (6.0, 1000.0, 1000.0))  # x ∈ [−3, 3]
SLAB = ((-1.75, 0.0, 0.0), (0.5, 999.0, 999.0))  # x ∈ [−2, −1.5]
EMITTER_X = -2.5


def scene(n_block: float, n_slab: float, filter_convention: str = "object") -> dict:
    """The eye inside block A, the less dense slab B behind it, the emitter beyond B."""
    return block_scene(n_block, n_slab, BLOCK, SLAB, EMITTER_X, 1.0, filter_convention)


def ring_margin(n_block: float, n_slab: float) -> np.ndarray:
    """(H, W), > 0 inside the lit ring: the smaller of the margins to its two circles."""
    return np.minimum(in_glass.margin(n_block / n_slab), -in_glass.margin(n_block))


@check("render_tir_medium", "render", {"render"},
       "the eye inside a dense clear block: a ray totally reflected at its far face stays "
       "in it and enters a less dense slab from the block's index (lit ring "
       "asin(1/n_a) < θ0 < asin(n_b/n_a)): a total reflection changes no medium")
def render_tir_medium(s: Subject) -> Outcome:
    return in_glass.judge_eye_in_medium(s, "tir_medium", scene, INDICES, ring_margin,
                                        lambda na, nb: f"n_a = {na:g}, n_b = {nb:g}")
