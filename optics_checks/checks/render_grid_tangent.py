"""A grid light across a convex solid's tangent plane, and a light whose shadow rays all miss.

One small scene (docs/chapter-formulas.md §2, POV-Ray's grid: docs/povray-semantics.md §4):
the camera looks straight down (z = 1.5) at the top face z = 0 of a matte opaque box
(x, y ∈ [−1, 1], z ∈ [−2, 0]) and sees nothing else. Two lights, no ambient:

* a POV-Ray grid light (strategy ``grid``: shading and attenuation from its centre, the
  visibility a weighted average over its points) at centre c = (3, 0, 1) with axis1 =
  (0, 1, 0), axis2 = (0, 0, 3) and a 2 × 4 grid: its rows lie at z = −½, ½, 3/2, 5/2, so the
  box top's tangent plane z = 0 cuts the light. A shadow ray from a top-face point toward a
  row below the plane goes into the box and leaves it through the side x = 1 (at
  z > −¼ > −2): the box shadows its own points from that row. Toward a row above, the ray
  leaves outward and meets nothing. The visibility is the grid weight of the three upper
  rows, V = ¾, at every top-face point;
* a sphere light (4 points, wherever the implementation puts them on the sphere) of radius
  ρ = 10⁻³ at s = (−2, 1, 3), above the face: the box cannot shadow its own lit points (a
  ray leaving a convex solid outward never comes back) and nothing else is there, so its
  visibility is 1. A renderer that decides before tracing that no shadow ray can be
  blocked must still light these points. Each point q of the sphere is within the angle
  δ = asin(ρ/|s − p|) of the direction to s, so its N·q̂ lies in [cos(θ_s + δ), cos(θ_s − δ)],
  θ_s the angle between N and s − p: the average over any points on the sphere does too.

So, with N = +z and no attenuation,

    v = kd·P·(C_g·max(0, N·ŵ_c)·V + C_s·c_s),  c_s ∈ [cos(θ_s + δ), cos(θ_s − δ)].

A renderer that spawns every shadow ray of such a hit on the side its normal faces (the
side the light's centre is on) lets the lower row through (V = 1); one that treats the
missing shadow rays as blocked loses the point light. The value varies smoothly over each
pixel, so a centre sample and a box average differ by at most the closed-form allowance
of :func:`.render_grid_light.footprint_allowance` (a 4×4 midpoint mean). Pass: every pixel
within :func:`._imaging.pixel_tolerance` plus that allowance of the interval the sphere
light's c_s spans (its width, ~4·10⁻⁴ of the value, is what this check resolves of the
sphere light's visibility). Skips where the adapter
declares ``render_limits["chapter_shading"]``.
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

W = H = 12
KD = 0.8
TOP = (1.0, 0.9, 0.8)
GRID_COLOR, SPHERE_COLOR = (0.9, 1.0, 0.7), (0.3, 0.2, 0.4)
CENTRE = np.array([3.0, 0.0, 1.0])
AXIS1, AXIS2 = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 3.0])
GRID = (2, 4)
SPHERE, RHO = np.array([-2.0, 1.0, 3.0]), 1e-3
VIEW = View((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 30.0)


def scene(filter_convention: str = "object") -> dict:
    """The box, the grid light across its top's tangent plane and the sphere light above."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=2, depth_convention="povray"),
        {"box": scenes.material(list(TOP), kd=KD)},
        [scenes.box([0.0, 0.0, -1.0], [2.0, 2.0, 2.0], "box")],
        [scenes.window_grid_light(CENTRE.tolist(), AXIS1.tolist(), AXIS2.tolist(), GRID,
                                  list(GRID_COLOR)),
         {"type": "sphere", "center": SPHERE.tolist(), "radius": RHO, "samples": 4,
          "color": list(SPHERE_COLOR)}], filter_convention)


def visibility() -> float:
    """The grid weight of the rows above the tangent plane z = 0 (the box shadows the
    rest: every ray toward a row below enters it and leaves through its side x = 1)."""
    n1, n2 = GRID
    rows_z = CENTRE[2] + (np.arange(n2) / (n2 - 1) - 0.5) * AXIS2[2]
    w = np.outer(grid_weights(n1), grid_weights(n2))
    return float(w[:, rows_z > 0.0].sum())


def predicted(p: np.ndarray, spread: float = 0.0) -> np.ndarray:
    """Values (M, 3) at top-face points p (M, 3) (the module docstring's formula), the
    sphere light's c_s taken at θ_s − spread·δ (spread −1, 0, 1: the interval's low end,
    the direction to its centre, the high end)."""
    wc, ws = CENTRE - p, SPHERE - p
    cos_c = np.maximum(0.0, wc[:, 2] / np.linalg.norm(wc, axis=1))[:, None]  # N = +z
    d = np.linalg.norm(ws, axis=1)
    theta = np.arccos(ws[:, 2] / d) - spread * np.arcsin(RHO / d)
    c_s = np.maximum(0.0, np.cos(theta))[:, None]
    # kd·P·C·max(0, N·L̂)·V per light, docs/chapter-formulas.md §2
    return KD * np.asarray(TOP) * (np.asarray(GRID_COLOR) * cos_c * visibility()
                                   + np.asarray(SPHERE_COLOR) * c_s)


@check("render_grid_tangent", "render", {"render"},
       "a grid light cut by a convex solid's tangent plane: the solid shadows its own "
       "points from the rows behind the plane (V = ¾); a sphere light whose shadow rays "
       "can meet nothing lights them (V = 1)")
def render_grid_tangent(s: Subject) -> Outcome:
    require_chapter_shading(s)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"grid_tangent": scene(conv)})["grid_tangent"]
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    flat = predicted(p)
    pred = flat.reshape(H, W, 3)
    lo, hi = (predicted(p, k).reshape(H, W, 3) for k in (-1.0, 1.0))
    err = np.maximum(0.0, np.maximum(img - hi, lo - img))  # outside [lo, hi]
    bound = pixel_tolerance(s, pred) + footprint_allowance(VIEW, W, H, predicted, p,
                                                           flat).reshape(H, W, 3)
    part = per_channel(s, "render_grid_tangent", img, err, bound,
                       "distance of the pixel from kd·P·(C_g·cos_c·V + C_s·[c_s range])",
                       {"value": img, "predicted": pred})
    out = combine(part, notes=[f"V = {visibility():g} (rows above z = 0)"])
    out.scenes = [scene_result("grid_tangent", part)]
    return out
