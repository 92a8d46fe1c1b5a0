"""Blinn highlights: where the peak is (H ∥ N) and what colour it has (``plasticity``).

A sphere with a specular term only (``ka = kd = 0``, ``ks``, shininess n) under one white
point light. The chapter's specular term is ``ks·[p + (1 − p)P]·(N·H)^n`` with
``H = normalize(E + L̂)`` (docs/chapter-formulas.md §3), so:

* **position** (``render_highlight_position``): ``log I = const + n·log(N·H)``, and the
  stationary point of a quadratic fitted to a 5×5 window is unchanged by adding a
  constant or scaling, so it is *independent of the exponent*. The prediction is the same
  fit applied to ``log(N·H)`` computed in closed form at the pixel centres (ray–sphere
  intersection, exact normals and half vectors); the measurement is the fit to the log of
  the rendered image. Both exponents (20 and 200) must put the peak within 4σ + 10⁻³ px of
  the prediction, σ propagated from the output step (floor 5·10⁻³ px: box filtering
  moves the log-peak by up to 2.3·10⁻³ px). Phong's ``(R·V)^n`` peaks at the same
  point (R·V = 1 exactly where N ∥ H), so either model passes; a light or eye direction
  taken from the wrong point moves the peak.
* **colour** (``render_highlight_colour``): channel ratios ``I_c / I_g`` equal
  ``(p + (1 − p)P_c)/(p + (1 − p)P_g)`` at every highlight pixel, independent of N·H,
  for p = 1 (white highlight on a coloured surface) and p = 0.4 (tinted), each pixel
  within its propagated rounding (half an output step + 64 float32 roundings per value).

Both depend on the chapter's shading model (a physically based renderer has no Blinn
lobe), so they skip where the adapter declares ``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import SkipCheck, check
from ..results import Outcome, combine, worst_case
from . import _closed_form as cf
from ._imaging import (
    MEASURED,
    PREDICTED,
    View,
    pixel_tolerance,
    quantum,
    render_all,
    require_render_model,
    save_failure,
)
from ._subpixel import K_SIGMA, quadratic_peak

W, H = 96, 96
CENTER, RADIUS = (0.0, 0.0, 0.0), 1.0
LIGHT = (4.0, -3.0, 6.0)
VIEW = View((1.0, -8.0, 2.5), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 16.0)
KS = 0.9
EXPONENTS = (20.0, 200.0)
COLOR = (1.0, 0.55, 0.25)
PLASTICITIES = (1.0, 0.4)
#: A third, metallic case: plasticity 0 and a colour with a zero channel, so S_s = ks·P has
#: one (held-out mutant 111: a highlight computed only where every channel of S_s is > 0).
ZERO_CHANNEL = (1.0, 0.55, 0.0)
#: (plasticity, colour) of each colour scene.
COLOUR_CASES = (*((p, COLOR) for p in PLASTICITIES), (0.0, ZERO_CHANNEL))
#: Fit-position floor (pixels): a box (area) filter averages the lobe before the log is
#: taken, which moves the fitted peak by up to 2.3e-3 px here (measured with a centred
#: 4×4 supersampler); the floor admits that and float64 rounding of the fit.
PEAK_FLOOR = 5e-3


def require_chapter_shading(s: Subject) -> None:
    """Skip when the implementation declares it has no chapter (Blinn) shading."""
    require_render_model(s, "chapter_shading")


def n_dot_h() -> np.ndarray:
    """Closed-form ``N·H`` (H, W) at each pixel centre's hit on the sphere (NaN: miss)."""
    d = VIEW.rays(W, H)
    o = np.broadcast_to(np.asarray(VIEW.position), d.shape)
    return cf.sphere_n_dot_h(o, d, CENTER, RADIUS, LIGHT)


def _scene(exponent: float, color, plasticity: float) -> dict:
    return render_scenes.highlight_scene(VIEW.table(), W, H, CENTER, RADIUS, LIGHT, ks=KS,
                                         shininess=exponent, color=color,
                                         plasticity=plasticity)


def position_scenes(s: Subject) -> dict[str, dict]:
    return {f"highlight_n{e:g}": _scene(e, (1.0, 1.0, 1.0), 1.0) for e in EXPONENTS}


def colour_scenes(s: Subject) -> dict[str, dict]:
    return {f"highlight_p{p:g}": _scene(EXPONENTS[0], c, p) for p, c in COLOUR_CASES}


def predicted_peak() -> tuple[np.ndarray, tuple[int, int]]:
    """The fitted peak of ``log(N·H)`` and the pixel (row, col) of its maximum."""
    nh = n_dot_h()
    r, c = np.unravel_index(np.nanargmax(nh), nh.shape)
    with np.errstate(invalid="ignore"):
        log_nh = np.log(nh)
    pos, _ = quadratic_peak(log_nh, (int(r), int(c)))
    return pos, (int(r), int(c))


@check("render_highlight_position", ("render", "geometry"), {"render"},
       "the Blinn highlight on a sphere peaks where N ∥ H, to a fraction of a pixel, "
       "for shininess 20 and 200 (the peak of log I does not depend on the exponent)")
def render_highlight_position(s: Subject) -> Outcome:
    require_chapter_shading(s)
    imgs = render_all(s, position_scenes(s))
    pred, _ = predicted_peak()
    parts, notes = [], []
    for e in EXPONENTS:
        img = imgs[f"highlight_n{e:g}"][..., 1]
        r, c = np.unravel_index(np.argmax(img), img.shape)
        r, c = int(r), int(c)
        if not (2 <= r < H - 2 and 2 <= c < W - 2) or img[r, c] <= 0.0:
            parts.append(Outcome(False, message=f"n = {e:g}: no highlight inside the image"))
            continue
        win = img[r - 2:r + 3, c - 2:c + 3]
        if np.min(win) <= 4.0 * quantum(s):
            parts.append(Outcome(False, message=f"n = {e:g}: highlight too small to fit"))
            continue
        sig = pixel_tolerance(s, img) / np.maximum(img, 1e-300)  # error of log I
        pos, sd = quadratic_peak(np.log(np.maximum(img, 1e-300)), (r, c), sig)
        dist = float(np.hypot(*(pos - pred)))
        bound = K_SIGMA * float(np.hypot(*sd)) + PEAK_FLOOR
        part = worst_case(np.array([dist]), bound,
                          {"shininess": np.array([e]), "measured_col_row": pos[None],
                           "predicted_col_row": pred[None]},
                          f"|measured − predicted highlight peak| px (n = {e:g})")
        if not part.passed:
            marks = []
            for xy, rgb in ((pred, PREDICTED), (pos, MEASURED)):
                m = np.zeros((H, W), dtype=bool)
                m[int(round(xy[1])), int(round(xy[0]))] = True
                marks.append((m, rgb))
            part.message += "; " + save_failure(s, f"render_highlight_position_n{e:g}",
                                                imgs[f"highlight_n{e:g}"], marks)
        parts.append(part)
        notes.append(f"n = {e:g}: peak ({pos[0]:.4f}, {pos[1]:.4f}) vs predicted "
                     f"({pred[0]:.4f}, {pred[1]:.4f}), {dist:.1e} px (bound {bound:.1e})")
    return combine(*parts, notes=notes)


@check("render_highlight_colour", ("render", "energy"), {"render"},
       "a specular-only highlight has the colour ks·[p + (1 − p)P] of its plasticity p "
       "(p = 1 white, p = 0.4 tinted, p = 0 of a colour with a zero channel) at every "
       "highlight pixel")
def render_highlight_colour(s: Subject) -> Outcome:
    require_chapter_shading(s)
    parts, notes = [], []
    for p, colour in COLOUR_CASES:
        name = f"highlight_p{p:g}"
        try:
            img = render_all(s, {name: colour_scenes(s)[name]})[name]
        except SkipCheck as exc:  # e.g. POV-Ray: a tinted highlight has no exact export
            notes.append(f"p = {p:g} skipped: {exc}")
            continue
        # highlight colour ks·[p + (1 − p)P], docs/chapter-formulas.md §3
        spec = np.array([p + (1.0 - p) * c for c in colour])
        ratio_pred = spec / spec[1]
        g = img[..., 1]
        use = g > 0.05 * g.max() if g.max() > 0 else np.zeros_like(g, dtype=bool)
        if use.sum() < 9:
            parts.append(Outcome(False, message=f"p = {p:g}: no highlight to measure"))
            continue
        px, gg = img[use], g[use]
        tol = pixel_tolerance(s, px)
        ratio = px / gg[:, None]
        err = np.abs(ratio - ratio_pred).max(axis=1)
        bound = ((tol + ratio_pred * tol[:, 1:2]) / gg[:, None]).max(axis=1)
        part = worst_case(err, bound, {"plasticity": np.full(len(err), p), "rgb": px,
                                       "ratio": ratio,
                                       "predicted_ratio": np.tile(ratio_pred, (len(err), 1))},
                          f"|I_c/I_g − predicted| (p = {p:g})")
        if not part.passed:
            part.message += "; " + save_failure(s, f"render_highlight_colour_p{p:g}", img)
        parts.append(part)
        notes.append(f"p = {p:g}: ratios {np.round(np.median(ratio, axis=0), 5).tolist()} vs "
                     f"{np.round(ratio_pred, 5).tolist()} over {len(err)} px")
    if not parts:
        raise SkipCheck("; ".join(notes))
    return combine(*parts, notes=notes)
