"""A 17-point grid light whose last point alone is seen through a coloured filter.

POV-Ray's ``area_light`` (strategy ``grid``, docs/povray-semantics.md §4): shading and
attenuation from the light's centre, times the weighted visibility of the grid (POV-Ray's
recursive weights, :func:`.render_penumbra.grid_weights`). The light is a tube from
a = (−2, 0, 4) to b = (2, 0, 4) with ``grid = [17, 1]``: points q_k = a + k/16·(b − a),
0.25 apart. A coloured transparent rectangle {x > 1.14} (``kt·P_f``, no local shading) at
z = 2 covers the light's +x end; a shadow ray from floor point p to q_k crosses z = 2 at
(p + q_k)/2, so it is filtered iff p_x + q_k,x > 2.28. The camera (z = 1.5, looking straight
down) sees the floor for |p_x| < 0.41, where only the last point b (q_x = 2) is ever seen
through the filter (p_x > 0.28), never q_15 (q_x = 1.75 needs p_x > 0.53):

    V_c(p) = Σ_k w_k·T_c(q_k, p),  T = kt·P_f,c for k = 16 where p_x > 0.28, else 1,
    v_c = kd·P_c·C_c·max(0, N·ŵ_centre)·V_c(p)

(no attenuation; one crossing of a rectangle filters once in either filter convention).
A renderer that traces a grid's shadow rays in batches of 16 (or any size dividing 16)
meets a last batch of one ray per sample, and the only one that crosses a coloured filter;
one that sizes that batch's sum by the earlier batches' colour channels (grey) fails, as
does one that drops it. Pixels whose footprint meets the line p_x = 0.28 are not judged;
inside the others the value is smooth, so a centre sample and a box average differ by at
most :func:`.render_grid_light.footprint_allowance`. Pass: every judged pixel within
:func:`._imaging.pixel_tolerance` plus that allowance. Skips where the adapter declares
``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_grid_light import footprint_allowance
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_penumbra import grid_weights
from .render_weights import per_channel

W = H = 16
KD = 0.8
FLOOR = (1.0, 0.9, 0.8)
LIGHT = (0.9, 1.0, 0.7)
START, END = np.array([-2.0, 0.0, 4.0]), np.array([2.0, 0.0, 4.0])
N_POINTS = 17
Z_MID, FILTER_X = 2.0, 1.14
FILTER_KT, FILTER_P = 0.7, (1.0, 0.5, 0.2)
VIEW = View((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 30.0)


def scene(filter_convention: str = "object") -> dict:
    """The floor, the coloured rectangle at z = 2 and the 17 × 1 tube grid light."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=2, depth_convention="povray"),
        {"floor": scenes.material(list(FLOOR), kd=KD),
         "filter": scenes.material(list(FILTER_P), kt=FILTER_KT)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.rectangle([FILTER_X, -10.0, Z_MID], [10.0, 0.0, 0.0], [0.0, 20.0, 0.0],
                          "filter")],
        [{"type": "tube", "start": START.tolist(), "end": END.tolist(), "strategy": "grid",
          "grid": [N_POINTS, 1], "color": list(LIGHT)}], filter_convention)


def light_points() -> tuple[np.ndarray, np.ndarray]:
    """The grid points (17, 3) from start to end and their weights (17,)."""
    k = np.arange(N_POINTS) / (N_POINTS - 1)
    return START + k[:, None] * (END - START), grid_weights(N_POINTS) * grid_weights(1)[0]


def predicted(p: np.ndarray) -> np.ndarray:
    """Values (M, 3) at floor points p (M, 3) (the module docstring's formula)."""
    pts, w = light_points()
    crossed = (p[:, None, 0] + pts[None, :, 0]) / 2.0 > FILTER_X  # (M, 17)
    t = np.where(crossed[..., None], FILTER_KT * np.asarray(FILTER_P), 1.0)  # (M, 17, 3)
    vis = np.einsum("k,mkc->mc", w, t)
    wc = 0.5 * (START + END) - p
    cos_c = np.maximum(0.0, wc[:, 2] / np.linalg.norm(wc, axis=1))[:, None]  # N = +z
    # kd·P·C·max(0, N·ŵ_c)·V, the grid's visibility V, docs/chapter-formulas.md §2
    return KD * np.asarray(FLOOR) * np.asarray(LIGHT) * cos_c * vis


def boundaries() -> np.ndarray:
    """The floor x of every filter boundary 2·FILTER_X − q_x (17,)."""
    pts, _ = light_points()
    return 2.0 * FILTER_X - pts[:, 0]


def judged_mask(p: np.ndarray) -> np.ndarray:
    """Pixels (M,) whose footprint meets no filter boundary."""
    half = VIEW.footprint(W, H) / 2.0
    return np.all(np.abs(p[:, None, 0] - boundaries()[None, :]) > half + 1e-9, axis=1)


@check("render_grid_remainder", "render", {"render"},
       "a 17-point grid light whose last point alone is seen through a coloured filter: "
       "every pixel = kd·P·C·cos·Σ w_q T(q), the one-point remainder of a 16-point batch "
       "tinted")
def render_grid_remainder(s: Subject) -> Outcome:
    require_chapter_shading(s)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"grid_remainder": scene(conv)})["grid_remainder"]
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    flat = predicted(p)
    pred = flat.reshape(H, W, 3)
    keep = judged_mask(p).reshape(H, W)
    err = np.where(keep[..., None], np.abs(img - pred), 0.0)
    bound = pixel_tolerance(s, pred) + footprint_allowance(VIEW, W, H, predicted, p,
                                                           flat).reshape(H, W, 3)
    part = per_channel(s, "render_grid_remainder", img, err, bound,
                       "|pixel − kd·P·C·cos·V|", {"value": img, "predicted": pred})
    tinted = keep & (p[:, 0] > boundaries()[-1]).reshape(H, W)
    out = combine(part, notes=[f"{int(keep.sum())} px judged, {int(tinted.sum())} of them "
                               "seeing the last grid point through the filter"])
    out.scenes = [scene_result("grid_remainder", part)]
    return out
