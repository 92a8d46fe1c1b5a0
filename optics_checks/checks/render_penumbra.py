"""Soft-shadow penumbra of a rectangular (window) light behind a straight occluding edge.

A window light of full edge ``a`` (along x) at height ``h`` shines past an opaque
half-plane ``{z = z_o, x < x_e}`` onto a matte floor; the camera looks straight down from
between the occluder and the floor. The light uses strategy ``grid`` — POV-Ray's
``area_light``, shared by both renderers: shading and attenuation from the light's centre
times the weighted visibility of an n₁ × n₂ grid spanning the full axes, with POV-Ray's
recursive corner-average weights (docs/povray-semantics.md §4; uniform for n = 2^k, the
trapezoid rule for n = 2^k + 1). So a floor point ``p`` has

    v = kd·P·C·max(0, N·ŵ_c)·V(p),   V(p) = Σ_uv w_u w_v [q_uv visible from p],

a staircase in ``p_x``, exact for the estimator (no sampling noise). The default-grid
window is also rendered turned a quarter in its plane (axis2 across the edge), so the
default's count is judged along both axes. Predictions:

* the edge's shadow seen from light point ``q`` falls at ``x_e + (x_e − q_x)·z_o/(h − z_o)``;
  over the light's extreme points this spans the penumbra, of width ``a·z_o/(h − z_o)``
  (similar triangles); measured along the centre row between the last fully dark and
  first fully lit pixels, within 1 px;
* the shadow fraction ``v/shade`` equals the staircase at every pixel, to the output's
  quantisation;
* at sample points along the row it equals the analytic area visibility (the grid's
  continuous limit, :func:`optics_checks.analytic.grid_limit`) within the estimator's
  stated error: the largest gap between the staircase and the linear ramp, computed from
  the weights (1/8 for 8 uniform points, 1/8 for the 5-point trapezoid).
"""

from __future__ import annotations

import math

import numpy as np

from .. import analytic, scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import PREDICTED, View, column_mask, pixel_tolerance, render_all, save_failure

W, H = 96, 72
KD = 0.8
CENTRE = np.array([0.0, 0.0, 4.0])
AXIS1, AXIS2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.5, 0.0])
Z_OCC, X_EDGE = 2.0, 0.3
#: The window's documented default grid (8 × 8, left out of the scene: along the edge the
#: 8 columns see alike, so it shades as 8 × 2 would) and a 5 × 2 grid.
GRIDS = (scenes.GRID_DEFAULTS["window"], (5, 2))
#: The default-grid window turned a quarter in its plane (axis1 along the edge, axis2
#: across it), so the default's axis2 count is judged too (held-out mutant 586).
TURNED = (AXIS2, AXIS1)
VIEW = View((0.6, 0.0, 1.5), (0.6, 0.0, 0.0), (0.0, 1.0, 0.0), 90.0)
OCCLUDER = analytic.HalfPlaneOccluder(height=Z_OCC, edge=X_EDGE)


def scene(grid: tuple[int, int], axes: tuple[np.ndarray, np.ndarray] = (AXIS1, AXIS2)
          ) -> dict:
    """Floor, an opaque rectangle {z = z_o, x < x_e} (20 wide), and the grid window light
    of ``axes``."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H),
        {"floor": scenes.material([1.0, 1.0, 1.0], kd=KD),
         "blocker": scenes.material([0.5, 0.5, 0.5], kd=0.5)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.rectangle([-10.0, -10.0, Z_OCC], [10.0 + X_EDGE, 0.0, 0.0], [0.0, 20.0, 0.0],
                          "blocker")],
        [scenes.window_grid_light(CENTRE.tolist(), axes[0].tolist(), axes[1].tolist(),
                                  None if tuple(grid) == GRIDS[0] else grid, [1.0, 1.0, 1.0])])


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes this check renders (for :mod:`.render_energy_bound`)."""
    return {f"penumbra_{name}": scene(grid, axes) for name, (grid, axes) in CASES.items()}


#: Scene name suffix -> (grid, window axes).
CASES = {**{f"{n1}x{n2}": ((n1, n2), (AXIS1, AXIS2)) for n1, n2 in GRIDS},
         "8x8_turned": (GRIDS[0], TURNED)}


def grid_weights(n: int) -> np.ndarray:
    """POV-Ray's per-axis area-light weights (docs/povray-semantics.md §4).

    Recursive 4-corner averages, regions split at the floor/ceil of their midpoints, down
    to single cells.

    Written independently of ``reference_tracer.sampling.povray_grid_weights`` on
    purpose: a check's prediction must not reuse the code of an implementation it checks.
    """
    w = np.zeros(n)

    def visit(lo: int, hi: int, share: float) -> None:
        if hi - lo <= 1:
            w[lo] += share / 2.0
            w[hi] += share / 2.0
            return
        mid = (lo + hi) / 2.0
        visit(lo, math.floor(mid), share / 2.0)
        visit(math.ceil(mid), hi, share / 2.0)

    if n == 1:
        w[0] = 1.0
    else:
        visit(0, n - 1, 1.0)
    return w


def _grid_points(grid: tuple[int, int], axes: tuple[np.ndarray, np.ndarray] = (AXIS1, AXIS2)
                 ) -> tuple[np.ndarray, np.ndarray]:
    n1, n2 = grid
    u = np.arange(n1) / (n1 - 1) - 0.5 if n1 > 1 else np.zeros(1)
    v = np.arange(n2) / (n2 - 1) - 0.5 if n2 > 1 else np.zeros(1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    pts = CENTRE + uu.ravel()[:, None] * axes[0] + vv.ravel()[:, None] * axes[1]
    return pts, np.outer(grid_weights(n1), grid_weights(n2)).ravel()


def predicted(grid: tuple[int, int], axes: tuple[np.ndarray, np.ndarray] = (AXIS1, AXIS2)
              ) -> tuple[np.ndarray, np.ndarray]:
    """Centre shading (H, W) and grid visibility V (H, W) at each pixel's floor point."""
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    wc = CENTRE - p
    shade = KD * np.maximum(0.0, wc[:, 2] / np.linalg.norm(wc, axis=1))  # kd·max(0, N·ŵ_c)
    pts, w = _grid_points(grid, axes)
    vis = np.zeros(len(p))
    for q, wq in zip(pts, w, strict=True):
        vis += wq * OCCLUDER.visible(p.T, np.broadcast_to(q[:, None], p.T.shape))
    return shade.reshape(H, W), vis.reshape(H, W)


def stated_error(grid: tuple[int, int], across: int = 0) -> float:
    """sup over x of |staircase − linear ramp| along the penumbra (estimator vs its limit),
    of the grid's count along the axis ``across`` the edge."""
    n1 = grid[across]
    x = np.arange(n1) / (n1 - 1) if n1 > 1 else np.zeros(1)
    cum = np.cumsum(grid_weights(n1))
    right = np.append(x[1:], 1.0)
    return float(np.max(np.maximum(np.abs(cum - x), np.abs(cum - right))))


@check("render_penumbra", "render", {"render"},
       "window light (grid) past a straight edge: penumbra width a·z_o/(h − z_o) within 1 px, "
       "shadow fraction = the grid's weighted visibility, and the analytic area visibility "
       "within the estimator's stated error")
def render_penumbra(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    a = float(np.linalg.norm(AXIS1))  # the window's extent across the edge (both cases)
    width_pred = a * Z_OCC / (CENTRE[2] - Z_OCC)  # similar triangles
    # the edge's shadow seen from light point q falls at x_e + (x_e − q_x)·z_o/(h − z_o)
    lo_pred = X_EDGE + (X_EDGE - (CENTRE[0] + a / 2)) * Z_OCC / (CENTRE[2] - Z_OCC)
    hi_pred = lo_pred + width_pred
    px = VIEW.footprint(W, H)
    p = VIEW.floor_points(W, H)
    j = H // 2
    xs = p[j, :, 0]
    parts, notes = [], []
    for name, (grid, axes) in CASES.items():
        img = imgs[f"penumbra_{name}"]
        shade, vis = predicted(grid, axes)
        pred = (shade * vis)[..., None] * np.ones(3)
        tol = pixel_tolerance(s, pred)
        rows, cols = np.divmod(np.arange(H * W), W)
        frac = img[..., 1] / shade
        values = worst_case(np.abs(img - pred).reshape(-1, 3).max(axis=1),
                            tol.reshape(-1, 3).max(axis=1),
                            {"grid": np.full(H * W, name), "row": rows, "col": cols,
                             "shadow_fraction": frac.ravel(), "predicted_fraction": vis.ravel()},
                            f"|v − shade·V_grid| ({name})")
        # penumbra edges on the centre row: last fully dark, first fully lit pixel
        tol_v = tol[j, :, 1] / shade[j]
        dark = np.nonzero(frac[j] <= tol_v)[0]
        full = np.nonzero(frac[j] >= 1.0 - tol_v)[0]
        lo = xs[dark[-1]] + px / 2 if dark.size else math.nan
        hi = xs[full[0]] - px / 2 if full.size else math.nan
        e = np.array([abs(lo - lo_pred), abs(hi - hi_pred), abs((hi - lo) - width_pred)]) / px
        edges = worst_case(np.where(np.isfinite(e), e, np.inf), 1.0,
                           {"grid": np.full(3, name),
                            "quantity": np.array(["umbra edge", "lit edge", "width"]),
                            "measured": np.array([lo, hi, hi - lo]),
                            "predicted": np.array([lo_pred, hi_pred, width_pred])},
                           f"penumbra position/width error in px ({name})")
        # analytic area visibility at sample points across the penumbra
        err_est = stated_error(grid, across=int(abs(axes[1][0]) > abs(axes[0][0])))
        sample = np.linspace(0, W - 1, 13).astype(int)
        lim = np.array([analytic.grid_limit(CENTRE, *axes, p[j, i], [0, 0, 1],
                                            occluder=OCCLUDER) for i in sample])
        v_lim = lim / (shade[j, sample] / KD)
        limit = worst_case(np.abs(frac[j, sample] - v_lim), err_est + tol_v[sample],
                           {"grid": np.full(sample.size, name), "x": xs[sample],
                            "shadow_fraction": frac[j, sample], "analytic": v_lim},
                           f"|fraction − analytic visibility| ({name})")
        out = combine(values, edges, limit)
        notes.append(f"{name}: penumbra [{lo:.4f}, {hi:.4f}] width {hi - lo:.4f} vs "
                     f"[{lo_pred:.4f}, {hi_pred:.4f}] width {width_pred:.4f} (1 px = {px:.4f}); "
                     f"stated grid error vs the analytic limit {err_est:.4f}")
        if not out.passed:
            cols_pred = VIEW.project(np.array([[lo_pred, 0, 0], [hi_pred, 0, 0]]), W, H)[:, 0]
            bad = (np.abs(img - pred) > tol).any(axis=2)
            out.message += "; " + save_failure(s, f"render_penumbra_{name}", img,
                                               [(column_mask(W, H, cols_pred), PREDICTED),
                                                (bad, (0.0, 1.0, 0.0))])
        parts.append(out)
    return combine(*parts, notes=[*notes, "tolerances: values half an output step + 64 "
                                          "float32 roundings, edges 1 px"])
