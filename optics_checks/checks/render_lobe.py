"""The shape of the highlight: the Blinn exponent fitted from the lobe's profile.

A specular-only sphere (``ka = kd = 0``, white highlight) under one white point light,
seen close up around its highlight, so that the lobe spans tens of pixels and no
silhouette is in view. The chapter's term is ``I = ks·(N·H)^n`` with
``H = normalize(E + L̂)`` (docs/chapter-formulas.md §3). ``N·H`` is computed in closed form
at every pixel centre (ray–sphere intersection, exact normal and half vector), and the
model ``A·(N·H)^m`` is fitted to the rendered pixels by weighted least squares
(``scipy.optimize.least_squares``, σ of each pixel its rounding tolerance): the fitted
exponent m̂ must equal n and the amplitude Â must equal ks. Phong's ``(R·V)^n`` has
another profile (it falls about four times as fast in N·H and not as a power of it), a
wrong or ignored exponent another slope, so each is told apart from Blinn's lobe by m̂.

**Estimator rule.** A renderer averaging each pixel's area (box filter) and one sampling
pixel centres give different pixel values of a curved lobe. The same fit is applied to
the closed-form lobe averaged over each pixel (8×8 centred sub-samples extrapolated to a
continuous box, with the measurement's weights); its departure from (n, ks), 1 % more,
is added to the bound, so either estimator passes and nothing else is
allowed. Bound: ``|m̂ − n| ≤ 4σ_m + 1.01·|m_box − n| + 10⁻⁹·n`` and the same for Â.

Skips where the adapter declares ``render_limits["chapter_shading"]`` (Mitsuba).
"""

from __future__ import annotations

import functools

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from . import _closed_form as cf
from ._imaging import View, pixel_tolerance, render_all, save_failure
from ._subpixel import K_SIGMA
from .render_highlight import require_chapter_shading

W, H = 64, 64
CENTER, RADIUS = (0.0, 0.0, 0.0), 1.0
LIGHT = (4.0, -3.0, 6.0)
EYE = (1.0, -8.0, 2.5)
#: Where N ∥ H on the sphere (the highlight), to 1e-12: the view is centred on it.
PEAK = (0.3479666653066142, -0.7311511827357724, 0.5868024776868925)
VIEW = View(EYE, PEAK, (0.0, 0.0, 1.0), 6.0)
KS = 0.9
#: 12.5 is not an integer: an exponent evaluated by repeated squaring must not truncate it.
EXPONENTS = (10.0, 40.0, 12.5)
#: Pixels fitted: value above this share of the brightest, and not next to a miss.
LEVEL = 0.02
#: Sub-samples per axis of the closed-form box-filtered lobe. A k × k midpoint grid has
#: 1 − 1/k² of a continuous box's variance, and the fit's departure scales with it
#: (measured: 0.02338, 0.02923, 0.03069, 0.03105 for k = 2, 4, 8, 16 at n = 40, each
#: giving 0.0312 once divided by 1 − 1/k²), so the departure at k is extrapolated to the
#: continuous box and 1 % added (BOX_MARGIN).
SUPER = 8
BOX_MARGIN = 1.01 / (1.0 - 1.0 / SUPER**2)


def n_dot_h(view: View, width: int, height: int, sub: int = 1) -> np.ndarray:
    """Closed-form ``N·H`` (H·sub, W·sub) at the centres of a ``sub``-times finer grid."""
    d = view.rays(width * sub, height * sub)  # the same image plane, a finer grid
    o = np.broadcast_to(np.asarray(view.position), d.shape)
    return cf.sphere_n_dot_h(o, d, CENTER, RADIUS, LIGHT)


def scenes_for(s: Subject) -> dict[str, dict]:
    """The scenes this check renders."""
    return {f"lobe_n{e:g}": render_scenes.highlight_scene(
        VIEW.table(), W, H, CENTER, RADIUS, LIGHT, ks=KS, shininess=e,
        color=(1.0, 1.0, 1.0), plasticity=1.0) for e in EXPONENTS}


def fit_lobe(x: np.ndarray, y: np.ndarray, sigma: np.ndarray, n0: float
             ) -> tuple[np.ndarray, np.ndarray, float]:
    """Weighted least-squares fit of ``y = A·x^m``: ``(A, m)``, their σ from the
    Jacobian (the σ given, not rescaled by the scatter), and the RMS normalised residual."""
    lx = np.log(x)

    def resid(p):
        return (p[0] * np.exp(p[1] * lx) - y) / sigma

    def jac(p):
        e = np.exp(p[1] * lx)
        return np.stack([e, p[0] * lx * e], axis=1) / sigma[:, None]

    start = np.array([float(np.max(y)), n0])
    from scipy.optimize import least_squares
    sol = least_squares(resid, start, jac=jac, method="lm", xtol=1e-15, ftol=1e-15,
                        gtol=1e-15, max_nfev=2000)
    cov = np.linalg.pinv(sol.jac.T @ sol.jac)
    return sol.x, np.sqrt(np.diag(cov)), float(np.sqrt(np.mean(sol.fun**2)))


def fit_pixels(nh: np.ndarray, img: np.ndarray) -> np.ndarray:
    """Pixels to fit: on the sphere with all 8 neighbours too, value ≥ LEVEL·max."""
    hit = np.isfinite(nh)
    inner = hit.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            inner &= np.roll(np.roll(hit, dr, 0), dc, 1)
    inner[[0, -1], :] = inner[:, [0, -1]] = False
    top = float(np.max(np.where(inner, img, 0.0)))
    return inner & (img >= LEVEL * top) & (nh > 0.0)


@functools.lru_cache(maxsize=1)
def _fine_n_dot_h() -> np.ndarray:
    """``N·H`` at the SUPER × SUPER sub-sample centres of every pixel (computed once)."""
    fine = n_dot_h(VIEW, W, H, SUPER)
    fine.setflags(write=False)
    return fine


def box_allowance(n: float, use: np.ndarray, nh: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """``|(A, m)_box − (ks, n)|``: the fit, with the measurement's weights ``sigma``,
    applied to the closed-form lobe box-filtered over each pixel (the difference between
    the two correct estimators; the lobe is not a power of N·H once averaged, so the
    weights matter)."""
    fine = _fine_n_dot_h()
    lobe = np.where(np.isfinite(fine), KS * np.maximum(np.nan_to_num(fine), 0.0) ** n, 0.0)
    box = lobe.reshape(H, SUPER, W, SUPER).mean(axis=(1, 3))
    p, _, _ = fit_lobe(nh[use], box[use], sigma, n)
    return BOX_MARGIN * np.abs(p - np.array([KS, n]))


@check("render_highlight_lobe", ("render", "shading"), {"render"},
       "the highlight's profile is ks·(N·H)^n: exponent and amplitude fitted from the "
       "lobe equal the scene's (Phong's (R·V)^n, a wrong or ignored exponent fail)")
def render_highlight_lobe(s: Subject) -> Outcome:
    require_chapter_shading(s)
    imgs = render_all(s, scenes_for(s))
    nh = n_dot_h(VIEW, W, H)
    parts, notes = [], []
    for n in EXPONENTS:
        img = imgs[f"lobe_n{n:g}"][..., 1]
        use = fit_pixels(nh, img)
        if use.sum() < 50:
            parts.append(Outcome(False, message=f"n = {n:g}: only {int(use.sum())} highlight "
                                 "pixels to fit (no lobe where the closed form puts it)"))
            continue
        # highlight ks·(N·H)^n, docs/chapter-formulas.md §3
        y, x = img[use], nh[use]
        sig = pixel_tolerance(s, y)
        p, sd, rms = fit_lobe(x, y, sig, n)
        allow = box_allowance(n, use, nh, sig)
        truth = np.array([KS, n])
        err = np.abs(p - truth)
        bound = K_SIGMA * sd + allow + 1e-9 * truth
        part = worst_case(err, bound, {"parameter": np.array(["amplitude", "exponent"]),
                                       "fitted": p, "expected": truth},
                          f"|fitted − scene| lobe parameters (n = {n:g})")
        if not part.passed:
            part.message += "; " + save_failure(s, f"render_highlight_lobe_n{n:g}",
                                                imgs[f"lobe_n{n:g}"])
        parts.append(part)
        notes.append(f"n = {n:g}: fitted exponent {p[1]:.6g} ± {sd[1]:.2g} (box-filter "
                     f"allowance {allow[1]:.2g}), amplitude {p[0]:.6g} ± {sd[0]:.2g} vs "
                     f"{KS:g}; {int(use.sum())} px, RMS residual {rms:.2g} σ")
    return combine(*parts, notes=notes)
