"""A grid light of more than 16 points behind an opaque edge and a coloured filter.

POV-Ray's ``area_light`` (strategy ``grid``, docs/povray-semantics.md §4): shading and
attenuation from the light's centre, times the weighted visibility of an n₁ × n₂ grid
spanning the full axes with POV-Ray's recursive weights (:func:`.render_penumbra.
grid_weights`). The other grid scenes have at most 16 points; here the window light is a
3 × 16 grid (48 points: a renderer that traces its shadow rays in batches meets several
batches, and one that keeps a fixed 16-point buffer drops most of them), axis1 (2 long,
along x) at height h = 4 above a matte floor, axis2 (2 long) along y. Halfway up, z = 2:

* an opaque rectangle {x < −0.5} (20 wide): it blocks the rays toward the light's x = −1
  column from floor points with p_x < 0;
* a coloured transparent rectangle {x > 0.6, y > 0} (``kt·P``, no local shading): the rays
  toward the x = +1 column cross it where ``(p_x + 1)/2 > 0.6`` and ``(p_y + q_y)/2 > 0``,
  a staircase in p_y over the 16 points of the column.

A ray from floor point p to light point q crosses z = 2 at (p + q)/2, so in closed form

    V_c(p) = Σ_q w_q · T_c(q, p),  T = 0 (opaque crossed), kt·P_c (filter crossed), else 1,
    v_c = kd · P_floor,c · C_c · max(0, N·ŵ_centre) · V_c(p)

(no attenuation; one crossing of a rectangle filters once in either filter convention).
The camera looks straight down at the floor between the rectangles and the floor from
below them (z = 1.5), where it sees only the floor; every floor point's visibility is a
step function of p, so pixels whose footprint straddles a step (any of the 48 shadow
boundaries crossing the footprint: its four corners see different points) are not
judged. Inside a judged footprint the shading varies smoothly, so a centre sample and a
box average differ by at most |C − B|, estimated in closed form by a 4×4 midpoint mean
(:func:`box_allowance`). Pass: every judged pixel within
:func:`._imaging.pixel_tolerance` + that allowance. Skips where the adapter declares
``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_penumbra import grid_weights
from .render_weights import per_channel

W, H = 64, 64
KD = 0.8
FLOOR = (1.0, 0.9, 0.8)
LIGHT = (0.9, 1.0, 0.7)
CENTRE = np.array([0.0, 0.0, 4.0])
AXIS1, AXIS2 = np.array([2.0, 0.0, 0.0]), np.array([0.0, 2.0, 0.0])
GRID = (3, 16)
Z_MID = 2.0
OPAQUE_X = -0.5
FILTER_X, FILTER_Y = 0.6, 0.0
FILTER_KT, FILTER_P = 0.7, (1.0, 0.5, 0.2)
VIEW = View((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 80.0)


def scene(filter_convention: str = "object") -> dict:
    """Floor, the opaque and the coloured rectangle at z = 2, the 3 × 16 grid light (a
    rectangle is crossed once: the same filter in either ``filter_convention``)."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=2, depth_convention="povray"),
        {"floor": scenes.material(list(FLOOR), kd=KD),
         "blocker": scenes.material([0.5, 0.5, 0.5], kd=0.5),
         "filter": scenes.material(list(FILTER_P), kt=FILTER_KT)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.rectangle([-10.0, -10.0, Z_MID], [10.0 + OPAQUE_X, 0.0, 0.0],
                          [0.0, 20.0, 0.0], "blocker"),
         scenes.rectangle([FILTER_X, FILTER_Y, Z_MID], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0],
                          "filter")],
        [scenes.window_grid_light(CENTRE.tolist(), AXIS1.tolist(), AXIS2.tolist(), GRID,
                                  list(LIGHT))], filter_convention)


def light_points() -> tuple[np.ndarray, np.ndarray]:
    """Grid points (N, 3) spanning the full axes and their weights (N,)."""
    n1, n2 = GRID
    u = np.arange(n1) / (n1 - 1) - 0.5
    v = np.arange(n2) / (n2 - 1) - 0.5
    uu, vv = np.meshgrid(u, v, indexing="ij")
    pts = CENTRE + uu.ravel()[:, None] * AXIS1 + vv.ravel()[:, None] * AXIS2
    return pts, np.outer(grid_weights(n1), grid_weights(n2)).ravel()


def predicted(p: np.ndarray, pts: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Values (M, 3) at floor points p (M, 3) (the module docstring's formula)."""
    vis = np.einsum("n,mnc->mc", w, _transmit(p, pts))
    wc = CENTRE - p
    cos = np.maximum(0.0, wc[:, 2] / np.linalg.norm(wc, axis=1))  # N·ŵ_centre, N = +z
    # kd·P·C·max(0, N·L̂)·V, docs/chapter-formulas.md §2
    return KD * np.asarray(FLOOR) * np.asarray(LIGHT) * cos[:, None] * vis


def _offsets(fractions: np.ndarray) -> np.ndarray:
    """Floor offsets (K, 3) of the points at pixel fractions (K, 2) (x right, y up, in
    pixels) from a pixel's centre: the floor is parallel to the image plane, so the map
    from pixel to floor is affine with the footprint as its scale."""
    _, right, up = VIEW.basis()
    fp = VIEW.footprint(W, H)
    return fp * (fractions[:, :1] * right + fractions[:, 1:] * up)


def _transmit(p: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """T (M, N, 3) of the shadow ray from each floor point to each light point."""
    s = (Z_MID - p[:, 2:3]) / (pts[None, :, 2] - p[:, 2:3])  # where it crosses z = Z_MID
    cx = p[:, :1] + s * (pts[None, :, 0] - p[:, :1])
    cy = p[:, 1:2] + s * (pts[None, :, 1] - p[:, 1:2])
    opaque = cx < OPAQUE_X
    filt = (cx > FILTER_X) & (cy > FILTER_Y)
    return np.where(opaque[..., None], 0.0,
                    np.where(filt[..., None], FILTER_KT * np.asarray(FILTER_P), 1.0))


def judged_mask(p: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Pixels (M,) whose whole footprint sees every light point alike: each shadow edge
    on the floor is a straight line and the filter's region a quadrant, so the four
    corners of the footprint agreeing is enough."""
    corners = _offsets(np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]]))
    first = _transmit(p + corners[0], pts)
    same = np.ones(len(p), dtype=bool)
    for c in corners[1:]:
        same &= np.all(_transmit(p + c, pts) == first, axis=(1, 2))
    return same


def footprint_allowance(view: View, width: int, height: int,
                        predict: Callable[[np.ndarray], np.ndarray], p: np.ndarray,
                        centre: np.ndarray) -> np.ndarray:
    """``16/15·|centre − B₄|`` (M, 3): B₄ the 4×4 midpoint mean of ``predict`` over each
    footprint of floor points ``p`` (M, 3) seen straight down (the floor parallel to the
    image plane). The shading varies smoothly inside a judged footprint, so a centre
    sample and a box average differ by |C − B|, and the midpoint rule's error is a 16th
    of it (h² convergence): the allowance covers any estimator between the two."""
    _, right, up = view.basis()
    fp = view.footprint(width, height)
    k = (np.arange(4) + 0.5) / 4 - 0.5
    b4 = np.mean([predict(p + fp * (a * right + b * up)) for b in k for a in k], axis=0)
    return 16.0 / 15.0 * np.abs(centre - b4)


def box_allowance(p: np.ndarray, pts: np.ndarray, w: np.ndarray, centre: np.ndarray
                  ) -> np.ndarray:
    """:func:`footprint_allowance` of this scene's prediction."""
    return footprint_allowance(VIEW, W, H, lambda q: predicted(q, pts, w), p, centre)


@check("render_grid_light", "render", {"render"},
       "a 3 × 16 grid light (48 points) behind an opaque edge and a coloured filter: every "
       "pixel = kd·P·C·cos·Σ w_q T(q), the grid's weighted visibility with the filter colour")
def render_grid_light(s: Subject) -> Outcome:
    require_chapter_shading(s)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"grid_light_3x16": scene(conv)})["grid_light_3x16"]
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    pts, w = light_points()
    flat = predicted(p, pts, w)
    pred = flat.reshape(H, W, 3)
    keep = judged_mask(p, pts).reshape(H, W)
    err = np.where(keep[..., None], np.abs(img - pred), 0.0)
    bound = pixel_tolerance(s, pred) + box_allowance(p, pts, w, flat).reshape(H, W, 3)
    part = per_channel(s, "render_grid_light", img, err, bound,
                       "|pixel − kd·P·C·cos·V|", {"value": img, "predicted": pred})
    filtered = keep & (np.abs(pred[..., 2] / np.maximum(pred[..., 0], 1e-300)
                              - FLOOR[2] * LIGHT[2] / (FLOOR[0] * LIGHT[0])) > 1e-6)
    out = combine(part, notes=[f"{int(keep.sum())} px judged, {int(filtered.sum())} of them "
                               "behind the coloured filter"])
    out.scenes = [scene_result("grid_light_3x16", part)]
    return out
