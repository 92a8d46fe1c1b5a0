"""The eye inside a dense solid, looking at a less dense slab inside it: the eye's medium is
the one the first crossing refracts from.

A variant of :mod:`.render_camera_in_glass` (the same camera, image and lit-or-black
judgement) with the indices the other way round: the eye sits inside a clear block A of
index n_a (faces x = −2 and x = 10, 1000 wide in y and z), looking along +x through a clear
slab B of the lower index n_b (x ∈ [1, 2]) inside it, at an emitting plane x = 5 of
radiance E that is also inside A. The faces are parallel, so n·sin θ is conserved (Snell,
docs/chapter-formulas.md §11): a ray entering B from A reflects totally iff
n_a sin θ0 > n_b, and otherwise leaves B back into A with its first direction and lands
on the emitter:

    lit iff ``d_x > √(1 − (n_b/n_a)²)``   (exact),

a disc of angular radius asin(n_b/n_a) (``render_camera_in_glass.margin`` with the ratio
n_a/n_b). A totally reflected ray goes back to A's face x = −2, where n_a sin θ0 > n_b > 1
reflects it totally again; with ``max_depth = 4`` it is past the limit before it meets
anything that shades: black.

:mod:`.render_camera_in_glass` cannot tell a renderer that knows the eye is inside its
solid but reads the eye's medium as air (for example one row too deep on its medium
stack) from a correct one: there every solid's far face is crossed from inside it, which
gives the right index, and the final direction is the same. Here the first crossing is
into B, from the eye's medium: read as air, no ray reflects totally and the whole image
is lit. Pass: every judged pixel within the pixel tolerance of E or 0 (pixels whose
8-neighbours' centres lie on both sides of the boundary are not judged), for
(n_a, n_b) = (2.5, 1.25) and (2.4, 1.5) (disc radii 0.64 and 0.89 of the half-width, as in
:mod:`.render_camera_in_glass`). Skips where the adapter declares
``render_limits["fresnel_free_glass"]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from . import render_camera_in_glass as in_glass

#: (n_a, n_b): the eye's block and the slab inside it; n_a/n_b = 2 and 1.6.
INDICES = ((2.5, 1.25), (2.4, 1.5))
BLOCK = ((4.0, 0.0, 0.0), (12.0, 1000.0, 1000.0))  # x ∈ [−2, 10]
SLAB = ((1.5, 0.0, 0.0), (1.0, 999.0, 999.0))  # x ∈ [1, 2]


def block_scene(n_block: float, n_slab: float, block, slab, emitter_x: float,
                emitter_normal_x: float, filter_convention: str = "object") -> dict:
    """The eye inside a clear box ``block`` (centre, size) of index ``n_block`` holding a
    clear box ``slab`` of index ``n_slab`` and an emitting plane x = ``emitter_x`` facing
    ``emitter_normal_x`` (±1) along x (the scenes of this check and ``render_tir_medium``)."""
    return scenes.scene(
        in_glass.VIEW.table(), scenes.image(in_glass.W, in_glass.H, max_depth=4),
        {"block": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n_block),
         "slab": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n_slab),
         "emitter": scenes.material(list(in_glass.E), ka=1.0)},
        [scenes.box(list(block[0]), list(block[1]), "block"),
         scenes.box(list(slab[0]), list(slab[1]), "slab"),
         scenes.plane([emitter_x, 0.0, 0.0], [emitter_normal_x, 0.0, 0.0], "emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def scene(n_block: float, n_slab: float, filter_convention: str = "object") -> dict:
    """The eye inside block A, the less dense slab B in it, the emitter in A beyond B."""
    return block_scene(n_block, n_slab, BLOCK, SLAB, in_glass.EMITTER_X, -1.0,
                       filter_convention)


def disc_margin(n_block: float, n_slab: float) -> np.ndarray:
    """(H, W), > 0 inside the lit disc sin θ0 < n_b/n_a."""
    return in_glass.margin(n_block / n_slab)


@check("render_eye_inner_solid", "render", {"render"},
       "the eye inside a dense clear block looking at a less dense slab inside it: a ray "
       "entering the slab reflects totally iff n_a·sin θ0 > n_b (lit disc of radius "
       "asin(n_b/n_a)): the first crossing refracts from the eye's own medium")
def render_eye_inner_solid(s: Subject) -> Outcome:
    return in_glass.judge_eye_in_medium(s, "eye_inner", scene, INDICES, disc_margin,
                                        lambda na, nb: f"n_a = {na:g}, n_b = {nb:g}")
