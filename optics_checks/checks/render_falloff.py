"""Inverse-square and cosine law: a point light over a diffuse floor, seen straight from above.

Every pixel of the top-down view sees the floor at a known point ``p`` (the camera model of
:class:`._imaging.View`), at distance ``d = |ℓ − p|`` from the light and with
``cos θ = N·L̂ = h/d``. Its value must be (docs/chapter-formulas.md §3, §6)

    v = kd·P·C·A(d)·cos θ + ka·P·ambient,   A(d) = 1/(C_const + C_lin·d + C_quad·d²),

to the output's quantisation; and inverting it pixel by pixel,
``y = kd·P·C·cos θ / (v − ka·P·ambient) = C_const + C_lin·d + C_quad·d²``, a linear
least-squares fit recovers the scene's three constants. The fit's tolerance is the worst
case of the per-pixel tolerance propagated through the fit (first order):
``|Δc_k| ≤ Σ_i |P_ki|·y_i·tol_i/(v_i − ambient)`` with ``P`` the pseudo-inverse.

Two scenes, both exactly expressible in POV-Ray (a ``fade`` needs C_const > 0 and only one
of C_lin, C_quad, docs/povray-semantics.md §8): quadratic ``[0.5, 0, 1]`` and linear
``[0.5, 1, 0]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import PIXEL_TOLERANCE_NOTE, View, pixel_tolerance, render_all, save_failure

W, H = 96, 72
KD, KA = 0.8, 0.1
COLOR = np.array([0.9, 0.8, 0.7])
AMBIENT = np.array([0.3, 0.3, 0.3])
LIGHT = np.array([0.0, 0.35, 1.0])  # on the x = 0 plane: the image is left-right symmetric
ATTENUATIONS = {"quadratic": (0.5, 0.0, 1.0), "linear": (0.5, 1.0, 0.0)}
VIEW = View((0.0, 0.0, 6.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 50.0)


def scene(att: tuple[float, float, float]) -> dict:
    """A matte floor under one attenuated white point light, with an ambient term."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H),
        {"floor": scenes.material(COLOR.tolist(), ka=KA, kd=KD)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")],
        [scenes.point_light(LIGHT.tolist(), [1.0, 1.0, 1.0], list(att)),
         scenes.ambient_light(AMBIENT.tolist())])


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes these checks render (for :mod:`.render_energy_bound`)."""
    return {f"falloff_{k}": scene(a) for k, a in ATTENUATIONS.items()}


def _geometry() -> tuple[np.ndarray, np.ndarray]:
    """Distance to the light and cos θ (H, W) at each pixel's floor point."""
    p = VIEW.floor_points(W, H)
    v = LIGHT - p
    d = np.linalg.norm(v, axis=2)
    return d, v[..., 2] / d


def predicted(att: tuple[float, float, float]) -> np.ndarray:
    """v (H, W, 3) = kd·P·C·A(d)·cos θ + ka·P·ambient (docs/chapter-formulas.md §3, §6)."""
    d, cos = _geometry()
    a = 1.0 / (att[0] + att[1] * d + att[2] * d * d)  # docs/chapter-formulas.md §6
    return (KD * COLOR[None, None, :] * (a * cos)[..., None]
            + (KA * COLOR * AMBIENT)[None, None, :])


@check("render_inverse_square_cosine", "render", {"render"},
       "point light over a diffuse floor: every pixel equals kd·P·C·A(d)·cos θ + ambient, "
       "A = 1/(C_const + C_lin d + C_quad d²), quadratic and linear attenuation")
def render_inverse_square_cosine(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts = []
    for k, att in ATTENUATIONS.items():
        img, pred = imgs[f"falloff_{k}"], predicted(att)
        err = np.abs(img - pred)
        rows, cols = np.divmod(np.arange(H * W), W)
        out = worst_case(err.reshape(-1, 3).max(axis=1),
                         pixel_tolerance(s, pred).reshape(-1, 3).max(axis=1),
                         {"attenuation": np.tile(att, (H * W, 1)), "row": rows, "col": cols,
                          "rendered": img.reshape(-1, 3), "predicted": pred.reshape(-1, 3)},
                         f"|v − kd·P·C·A(d)·cos θ − ambient| ({k})")
        if not out.passed:
            bad = (err > pixel_tolerance(s, pred)).any(axis=2)
            from ._imaging import PREDICTED

            out.message += "; " + save_failure(s, f"render_inverse_square_{k}", img,
                                               [(bad, PREDICTED)])
        parts.append(out)
    out = combine(*parts)
    out.message += PIXEL_TOLERANCE_NOTE
    return out


def fit_attenuation(img: np.ndarray, s: Subject) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares ``(C_const, C_lin, C_quad)`` from an image, and their worst-case error.

    Uses every pixel and channel whose diffuse part exceeds 100 tolerances.
    """
    d, cos = _geometry()
    amb = KA * COLOR * AMBIENT
    diffuse = img - amb[None, None, :]
    tol = pixel_tolerance(s, img)
    use = diffuse > 100.0 * tol
    num = KD * COLOR[None, None, :] * cos[..., None] * np.ones_like(img)
    y = num[use] / diffuse[use]  # = C_const + C_lin d + C_quad d² (docs/chapter-formulas.md §6)
    dd = np.broadcast_to(d[..., None], img.shape)[use]
    a = np.stack([np.ones_like(dd), dd, dd * dd], axis=1)
    pinv = np.linalg.pinv(a)
    coef = pinv @ y
    dy = y * tol[use] / diffuse[use]  # |Δy| ≤ y·Δv/(v − ambient) to first order
    return coef, 1.01 * (np.abs(pinv) @ dy) + 1e-12


@check("render_attenuation_fit", "render", {"render"},
       "fitting 1/(C_const + C_lin d + C_quad d²) to the rendered floor recovers the scene's "
       "constants (quadratic and linear scenes), within the propagated output quantisation")
def render_attenuation_fit(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for k, att in ATTENUATIONS.items():
        coef, bound = fit_attenuation(imgs[f"falloff_{k}"], s)
        err = np.abs(coef - np.asarray(att))
        parts.append(worst_case(err, bound, {"constant": np.array(["C_const", "C_lin", "C_quad"]),
                                             "scene": np.array([str(list(att))] * 3),
                                             "fitted": coef, "declared": np.asarray(att)},
                                f"|fitted − declared| ({k})"))
        notes.append(f"{k}: fitted [{', '.join(f'{c:.6g}' for c in coef)}] vs {list(att)} "
                     f"± [{', '.join(f'{b:.2g}' for b in bound)}]")
    out = combine(*parts, notes=notes)
    if not out.passed:
        for k in ATTENUATIONS:
            out.message += "; " + save_failure(s, f"render_attenuation_fit_{k}",
                                               imgs[f"falloff_{k}"])
    return out
