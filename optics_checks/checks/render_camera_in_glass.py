"""A camera inside a transparent medium: primary rays start in the medium of the eye.

The camera sits inside a clear slab of "water" (index n_w, faces x = −2 and x = 3, 1000
wide in y and z) and looks along +x through a clear glass slab (index n_g, x ∈ [1, 2])
immersed in it, then out of the water's face x = 3 toward an emitting plane x = 5 of
radiance E that fills everything beyond. Both are clear (``kt = 1``, ``kr = 0``: no
Fresnel, a sharp switch), the field of view is under 90° each way, so every camera ray
crosses the three faces x = 1, 2, 3 in turn (|d_y|, |d_z| < d_x). The faces are parallel,
so n·sin θ is conserved across them (Snell, docs/chapter-formulas.md §11): entering the
denser glass and leaving it back into water never reflect totally, and the ray leaves the
water iff ``n_w sin θ0 < 1``, with cos θ0 = d_x:

    lit iff ``d_x > √(1 − 1/n_w²)``   (exact),

and a lit ray lands on the emitter: the pixel is E. Every other ray is totally reflected
at x = 3; with ``max_depth = 4`` (camera ray, three refractions) its next crossing is past
the limit and neither solid has local shading: the pixel is 0. The image is a lit disc of
angular radius asin(1/n_w) about the view axis on black.

A renderer that starts camera rays in air wherever the eye is enters the glass from "air"
(sin θ1 = sin θ0/n_g instead of n_w sin θ0/n_g); back in the water the ray has
n_w sin θ2 = sin θ0 < 1 and it always leaves: the whole image is lit. Only pixels whose
whole footprint lies on one side of the predicted boundary (every 8-neighbour's centre on
the same side) are judged, so a centre-sampling and an area-averaging renderer are judged
alike. Pass: every judged pixel within :func:`._imaging.pixel_tolerance` of E or 0, for
(n_w, n_g) = (2, 2.5) and (1.6, 1.9) (disc radii 0.64 and 0.89 of the half-width).

A third scene (``camera_in_glass_offset_n2``, (2, 2.5)) moves the eye and its view to
``EYE_OFF`` = (0, 0, 2), along z, where the slabs are uniform: the same ray directions,
the same prediction. It adds a clear ball of the glass, radius 0.5, at the eye's mirror
image −``EYE_OFF``, inside the water and out of every traced ray's way (a camera ray at
x ≤ 0.5 has z ≥ 2 − 0.5·tan 42° > −1.5, the ball's top; reflected rays end at the depth
limit). An inside test reading |p + c| for |p − c| (function-level mutant 1632) puts the
eye in the ball (|e + c| = 0): camera rays start in glass, leave the water into the ball's
index and never reflect totally, so the whole image is lit.

A fourth (``camera_in_glass_disc_n2``, (2, 2.5), ``max_depth = 5`` for the one more
crossing) puts a clear disc of the glass (``DISC``: centre (0.5, 0, 0), normal +x,
radius 1) between the eye and the glass slab, met from behind by every camera ray (at
x = 0.5 a ray is within 0.5·√2·tan 42° < 1 of the axis). A disc is not a solid (the
objects table of docs/scene-format.md): it changes no medium, and a clear one is
invisible, so the prediction is unchanged. A renderer that takes it for a closed solid
it is leaving refracts n_g → n_w there, and only n_g sin θ0 < 1 leaves at x = 3 (a lit
disc of asin 0.4 for asin 0.5); the tracer so flagged (``Disk.closed`` True,
function-level mutant 1355) fails sooner, by an error: it asks the disc for an inside
test at the eye, which a disc does not have. The scene is left out where the adapter
declares ``render_limits["overlapping_solids"]`` (POV-Ray, whose disc has an interior,
the half-space behind it, overlapping the water here: every pixel lit, measured).
Skips where the adapter declares ``render_limits["fresnel_free_glass"]`` (as
:mod:`.render_tir_edge`).
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import SkipCheck, Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all, require_render_model
from .render_image_output import scene_result
from .render_weights import per_channel

W = H = 48
#: (n_water, n_glass)
INDICES = ((2.0, 2.5), (1.6, 1.9))
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 84.0)
#: The water slab holding the eye (x ∈ [−2, 3]) and the glass slab in it (x ∈ [1, 2]).
WATER = ((0.5, 0.0, 0.0), (5.0, 1000.0, 1000.0))
GLASS = ((1.5, 0.0, 0.0), (1.0, 999.0, 999.0))
EMITTER_X = 5.0
E = (0.9, 0.7, 0.5)
#: The offset scene's eye (its view looks along +x from it) and its decoy ball's radius.
EYE_OFF = (0.0, 0.0, 2.0)
DECOY_RADIUS = 0.5
OFFSET_PAIRS = (INDICES[0],)
#: The disc scene's clear disc of the glass (centre, normal, radius), met from behind.
DISC = ((0.5, 0.0, 0.0), (1.0, 0.0, 0.0), 1.0)


def scene(n_water: float, n_glass: float, filter_convention: str = "object",
          offset: bool = False, disc: bool = False) -> dict:
    """The eye inside the water slab, the glass slab in it, an emitting plane beyond (clear
    solids filter by 1 in either ``filter_convention``); ``offset``: the eye at
    ``EYE_OFF`` and a glass ball at −``EYE_OFF``, which no traced ray meets; ``disc``:
    the clear ``DISC`` of the glass before the glass slab (``max_depth`` 5)."""
    view, extra = VIEW, []
    if disc:
        extra = [scenes.shape("disk", *map(list, DISC[:2]), DISC[2], mat="glass")]
    if offset:
        view = View(EYE_OFF, (1.0, *EYE_OFF[1:]), VIEW.up, VIEW.fov)
        extra = [scenes.shape("sphere", [-x for x in EYE_OFF], DECOY_RADIUS, mat="glass")]
    return scenes.scene(
        view.table(), scenes.image(W, H, max_depth=5 if disc else 4),
        {"glass": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n_glass),
         "water": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n_water),
         "emitter": scenes.material(list(E), ka=1.0)},
        [scenes.box(list(WATER[0]), list(WATER[1]), "water"),
         scenes.box(list(GLASS[0]), list(GLASS[1]), "glass"),
         scenes.plane([EMITTER_X, 0.0, 0.0], [-1.0, 0.0, 0.0], "emitter"), *extra],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def margin(n: float) -> np.ndarray:
    """``d_x − √(1 − 1/n²)`` (H, W) at the pixel centres for the water index ``n`` (> 0:
    the ray leaves the water, lit)."""
    d = VIEW.rays(W, H)
    if np.any(np.abs(d[..., 1:]) >= d[..., :1]):  # pragma: no cover - a design guard
        raise AssertionError("a camera ray meets a side face first")
    return d[..., 0] - math.sqrt(1.0 - 1.0 / (n * n))


def judged_mask(m: np.ndarray) -> np.ndarray:
    """Pixels whose 8 neighbours' centres lie on their side of the boundary (H, W)."""
    side = m > 0
    h, w = side.shape
    pad = np.pad(side, 1, mode="edge")
    same = np.ones_like(side)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            same &= pad[1 + di : 1 + di + h, 1 + dj : 1 + dj + w] == side
    return same


def judge_lit(s: Subject, key: str, img: np.ndarray, m: np.ndarray,
              emitted: tuple[float, float, float], label: str) -> tuple[Outcome, str]:
    """A lit-or-black image judged where :func:`judged_mask` keeps it: ``emitted`` where
    ``m > 0``, else 0, each pixel within the pixel tolerance; the outcome and a note."""
    keep = judged_mask(m)
    # lit iff no face reflects totally (no TIR), docs/chapter-formulas.md §11
    pred = np.where((m > 0)[..., None], np.asarray(emitted), 0.0)
    err = np.where(keep[..., None], np.abs(img - pred), 0.0)
    part = per_channel(s, key, img, err, pixel_tolerance(s, pred),
                       f"|pixel − prediction| ({label})", {"value": img, "predicted": pred})
    lit = img[..., 1] > 0.5 * emitted[1]
    return part, (f"{label}: {int(keep.sum())} px judged, {int(lit.sum())} lit vs "
                  f"{int((m > 0).sum())} predicted")


@check("render_camera_in_glass", "render", {"render"},
       "the eye inside a clear water slab, looking through a glass slab in it: a camera ray "
       "leaves the water iff d_x > √(1 − 1/n_w²) (lit disc of radius asin(1/n_w)), else it "
       "reflects totally (black): camera rays start in the medium containing the eye")
def render_camera_in_glass(s: Subject) -> Outcome:
    out = judge_eye_in_medium(s, "camera_in_glass", scene)
    off = judge_eye_in_medium(s, "camera_in_glass_offset",
                              lambda n, n2, conv: scene(n, n2, conv, offset=True),
                              OFFSET_PAIRS, label=lambda n, _: f"n_w = {n:g}, eye off the origin")
    parts = [out, off]
    try:  # a disc is a solid with an interior where overlapping solids are declared
        require_render_model(s, "overlapping_solids")
    except SkipCheck:
        notes = ["the disc scene left out (render_limits['overlapping_solids'])"]
    else:
        notes = []
        parts.append(judge_eye_in_medium(
            s, "camera_in_glass_disc", lambda n, n2, conv: scene(n, n2, conv, disc=True),
            OFFSET_PAIRS, label=lambda n, _: f"n_w = {n:g}, a clear disc"))
    return combine(*parts, notes=notes)


def judge_eye_in_medium(s: Subject, stem: str, make_scene,
                        pairs: tuple[tuple[float, float], ...] = INDICES,
                        margin_of=lambda n, _: margin(n),
                        label=lambda n, _: f"n_w = {n:g}") -> Outcome:
    """Render ``make_scene(n, n2, filter_convention)`` (scenes ``{stem}_n{n}``) for each
    index pair (n, n2) of ``pairs`` and judge each lit or black (:func:`judge_lit`, lit
    where ``margin_of(n, n2) > 0``): the body of this check, of ``render_plane_medium``
    (whose medium is a plane's) and of the fourth round's ``render_eye_inner_solid`` and
    ``render_tir_medium``."""
    require_render_model(s, "fresnel_free_glass")
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    names = {n: f"{stem}_n{n:g}" for n, _ in pairs}
    imgs = render_all(s, {names[n]: make_scene(n, n2, conv) for n, n2 in pairs})
    parts, notes, per_scene = [], [], []
    for n, n2 in pairs:
        part, note = judge_lit(s, f"render_{names[n]}", imgs[names[n]], margin_of(n, n2), E,
                               label(n, n2))
        parts.append(part)
        per_scene.append(scene_result(names[n], part))
        notes.append(note)
    out = combine(*parts, notes=notes)
    out.scenes = per_scene
    return out
