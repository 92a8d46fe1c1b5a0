"""A background behind a lit floor, a light within 1 of it and a one-row grid light.

Three rules that no other render scene reaches (docs/render-checks.md, "Rule coverage",
the held-out 40): the background colour goes only to rays that escape (every other scene
with a background has no object in front of it, or no ray escaping); a light direction
is a unit vector at any distance (every other light is farther than 1 from what it
lights); a grid light may have a single row (every other grid has n₁, n₂ ≥ 2). The camera
looks straight down from z = 1.5 at a matte rectangle z = 0 covering x < X_EDGE (kd, colour
P); beyond it the background B = (0.3, 0.2, 0.1) is seen. Two lights, no occluder, no
attenuation:

* a point light of colour C₁ at L = (0.1, 0.2, 0.5), within 1 of the nearby floor;
* a 1 × 4 window grid light of colour C₂ centred at Q = (−0.4, 0, 3) (axis1 along x, axis2
  2 long along y): POV-Ray's area light shades from its centre (docs/povray-semantics.md
  §4), and with nothing in the way its visibility is 1.

So, docs/chapter-formulas.md §2 with N = +z:

    v = kd·P·(C₁·L_z/|L − p| + C₂·Q_z/|Q − p|)   on the floor,   v = B   beyond it.

Pixels whose footprint meets the edge x = X_EDGE are not judged; inside a judged floor
footprint the value is smooth, so a centre sample and a box average differ by at most
:func:`.render_grid_light.footprint_allowance`, and the background is constant. Pass: every
judged pixel within :func:`._imaging.pixel_tolerance` plus that allowance. The background
added to hit rays adds B to every floor pixel; a direction normalised only beyond distance
1 scales the point light's cosine by |L − p| < 1 near it; a renderer that cannot shade a
one-row grid fails to render. Skips where the adapter declares
``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, pixel_tolerance, render_all
from .render_grid_light import footprint_allowance
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_weights import per_channel

W = H = 24
KD = 0.8
FLOOR = (1.0, 0.9, 0.8)
BACKGROUND = (0.3, 0.2, 0.1)
X_EDGE = 0.3
NEAR, C_NEAR = np.array([0.1, 0.2, 0.5]), (0.5, 0.4, 0.3)
ROW, C_ROW = np.array([-0.4, 0.0, 3.0]), (0.4, 0.5, 0.6)
ROW_GRID = (1, 4)
VIEW = View((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 80.0)


def scene() -> dict:
    """The half floor, the near point light and the one-row grid light, over B."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=1, background=list(BACKGROUND)),
        {"floor": scenes.material(list(FLOOR), kd=KD)},
        [scenes.rectangle([-10.0, -10.0, 0.0], [10.0 + X_EDGE, 0.0, 0.0], [0.0, 20.0, 0.0],
                          "floor")],
        [scenes.point_light(NEAR.tolist(), list(C_NEAR)),
         scenes.window_grid_light(ROW.tolist(), [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], ROW_GRID,
                                  list(C_ROW))])


def predicted_floor(p: np.ndarray) -> np.ndarray:
    """Floor values (M, 3) at points p (M, 3) on z = 0 (the module docstring's formula)."""
    def cos_to(c: np.ndarray) -> np.ndarray:
        v = c - p
        return v[:, 2] / np.linalg.norm(v, axis=1)

    # kd·P·C·max(0, N·L̂) per light, no attenuation, docs/chapter-formulas.md §2
    return KD * np.asarray(FLOOR) * (np.asarray(C_NEAR) * cos_to(NEAR)[:, None]
                                     + np.asarray(C_ROW) * cos_to(ROW)[:, None])


@check("render_background_row", "render", {"render"},
       "a background beside a lit floor adds nothing to the floor; a light within 1 of the "
       "floor and a 1 × 4 grid light shade as kd·P·Σ C·cos")
def render_background_row(s: Subject) -> Outcome:
    require_chapter_shading(s)
    img = render_all(s, {"background_row": scene()})["background_row"]
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    on = p[:, 0] < X_EDGE
    floor = predicted_floor(p)
    flat = np.where(on[:, None], floor, np.asarray(BACKGROUND))
    pred = flat.reshape(H, W, 3)
    keep = (np.abs(p[:, 0] - X_EDGE) > VIEW.footprint(W, H) / 2 + 1e-9).reshape(H, W)
    err = np.where(keep[..., None], np.abs(img - pred), 0.0)
    allow = np.where(on[:, None], footprint_allowance(VIEW, W, H, predicted_floor, p, floor),
                     0.0)
    bound = pixel_tolerance(s, pred) + allow.reshape(H, W, 3)
    part = per_channel(s, "render_background_row", img, err, bound,
                       "|pixel − kd·P·Σ C·cos| on the floor, |pixel − B| beyond it",
                       {"value": img, "predicted": pred})
    near = on & (np.linalg.norm(NEAR - p, axis=1) < 1.0) & keep.reshape(-1)
    out = combine(part, notes=[f"{int(keep.sum())} px judged: {int((keep.reshape(-1) & on).sum())} "
                               f"floor ({int(near.sum())} within 1 of the point light), "
                               f"{int((keep.reshape(-1) & ~on).sum())} background"])
    out.scenes = [scene_result("background_row", part)]
    return out
