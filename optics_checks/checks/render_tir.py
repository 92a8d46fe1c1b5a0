"""Total internal reflection in a prism: where an inner face turns into a mirror.

The prism is a glass cone (base radius R on z = 0, apex at height R·tan β, β = 60°): its
cross-section through the axis is an equilateral triangle, a 60° prism. The camera looks
up through the flat base from below; along the image row through the axis (odd image
height: that row's rays lie exactly in the xz plane, where the cone's normals do too) the
geometry is two-dimensional:

* a ray at angle φ from the axis enters the base and refracts to ψ = asin(sin φ / n)
  (Snell, docs/chapter-formulas.md §11; index of air 1);
* it meets the right slanted face with internal incidence θ_i = β − ψ;
* it is totally reflected iff θ_i > θ_c = asin(1/n).

Transmitted rays leave the right face upward (angles β − 90° … β from the axis) and see a
red emitter whose plane faces the direction 52.5° (it catches every direction within 90° of
it); totally reflected rays cross to the left face near normal incidence, leave it leftward
(angles −45° … −150°) and see the blue background. So the row switches from red to blue at
the column where θ_i crosses θ_c. The predicted column (θ_i interpolated between pixel
centres) must match the measured switch to 1 px, every other analysed pixel must have its
predicted colour to the output's quantisation (glass kt = 1, kr = 0: no Fresnel, T = 1 per
crossing; kr + kt = 1 exports exactly, docs/povray-semantics.md §6, §8), for n = 1.66 and n = 1.3.

``max_depth`` is the smallest that renders both paths (4: base, face, face, background), so
a renderer with one bounce too few renders the totally reflected pixels black.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import (
    PREDICTED,
    View,
    column_mask,
    convention,
    pixel_tolerance,
    render_all,
    save_failure,
)

W, H = 120, 41
R, BETA = 1.0, 60.0
APEX = R * math.tan(math.radians(BETA))
INDICES = (1.66, 1.3)
RED, BLUE = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
#: Direction (from the axis, degrees) the red emitter's plane faces.
EMITTER_FACING = 52.5
FOV = 24.0
#: The camera aims this many degrees short of φ*, so the switch sits left of the centre.
AIM_OFFSET = 4.0
MAX_DEPTH = 4


def view(n: float) -> View:
    """Camera below the base, looking up near φ* (the onset of TIR) at a base point x = 0.45."""
    phi = math.radians(critical_view_angle(n) - AIM_OFFSET)
    d = np.array([math.sin(phi), 0.0, math.cos(phi)])
    pos = np.array([0.45, 0.0, 0.0]) - 2.5 * d
    return View(tuple(pos), tuple(pos + d), (0.0, 1.0, 0.0), FOV)


def critical_view_angle(n: float) -> float:
    """φ* (degrees): the camera-ray angle whose refracted ray meets the face at θ_c."""
    psi = BETA - math.degrees(math.asin(1.0 / n))  # θ_i = β − ψ = θ_c
    return math.degrees(math.asin(n * math.sin(math.radians(psi))))


def scene(n: float, filter_convention: str) -> dict:
    """The glass cone, the red emitter plane, blue background, ambient light 1.

    The clear glass (S = 1) filters alike in both conventions; the scene is written in the
    implementation's, so that it exports exactly."""
    f = math.radians(EMITTER_FACING)
    facing = [math.sin(f), 0.0, math.cos(f)]
    return scenes.scene(
        view(n).table(), scenes.image(W, H, background=BLUE.tolist(), max_depth=MAX_DEPTH),
        {"glass": scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n),
         "emitter": scenes.material(RED.tolist(), ka=1.0)},
        [scenes.cone([0.0, 0.0, 0.0], [0.0, 0.0, APEX], R, "glass"),
         scenes.plane([8.0 * c for c in facing], [-c for c in facing], "emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes this check renders (for :mod:`.render_energy_bound`)."""
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    return {f"tir_n{n:g}": scene(n, conv) for n in INDICES}


def predict_row(n: float) -> tuple[np.ndarray, np.ndarray]:
    """Internal incidence θ_i − θ_c (degrees) per column of the centre row, NaN where the
    ray does not enter the base and meet the right face first (away from rim and apex)."""
    v = view(n)
    dirs = v.rays(W, H)[H // 2]
    pos = np.asarray(v.position)
    t = -pos[2] / dirs[:, 2]
    xb = pos[0] + t * dirs[:, 0]
    phi = np.arctan2(dirs[:, 0], dirs[:, 2])
    psi = np.arcsin(np.sin(phi) / n)  # Snell at the base (docs/chapter-formulas.md §11)
    sp, cp = np.sin(psi), np.cos(psi)
    # path length to the right face x·H + z·R = R·H and to the left face −x·H + z·R = R·H
    s_right = (R * APEX - xb * APEX) / (APEX * sp + R * cp)
    den = -APEX * sp + R * cp
    with np.errstate(divide="ignore", invalid="ignore"):
        s_left = np.where(den > 0, (R * APEX + xb * APEX) / den, np.inf)
    z_hit = s_right * cp
    ok = ((t > 0) & (np.abs(xb) < 0.97 * R) & (s_right > 0) & (s_right < s_left)
          & (z_hit < 0.95 * APEX))
    theta_i = BETA - np.degrees(psi)  # incidence on the right face
    theta_c = math.degrees(math.asin(1.0 / n))  # critical angle: n sin θc = 1 (Snell)
    return np.where(ok, theta_i - theta_c, np.nan), phi


def _transition(signal: np.ndarray) -> list[float]:
    """Fractional columns where a finite signal changes sign (linear interpolation)."""
    out = []
    idx = np.nonzero(np.isfinite(signal))[0]
    for a, b in zip(idx[:-1], idx[1:], strict=True):
        if b == a + 1 and np.sign(signal[a]) != np.sign(signal[b]):
            out.append(a + signal[a] / (signal[a] - signal[b]))
    return out


@check("render_tir_prism", "render", {"render"},
       "viewing through a 60° glass prism (n = 1.66, 1.3): the inner face turns into a mirror "
       "at the column where the internal incidence crosses asin(1/n), within 1 px")
def render_tir_prism(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for n in INDICES:
        img = imgs[f"tir_n{n:g}"]
        row = img[H // 2]
        margin, _ = predict_row(n)
        use = np.isfinite(margin)
        pred_cols = _transition(margin)
        tir_pred = margin > 0
        measured = np.where(row[:, 2] > 0.5, 1.0, -1.0)  # blue: totally reflected
        meas_cols = _transition(np.where(use, measured, np.nan))
        expect = np.where(tir_pred[:, None], BLUE, RED)
        err = np.abs(row - expect).max(axis=1)
        cols = np.arange(W)
        near = np.zeros(W, dtype=bool)
        for c in pred_cols:
            near |= np.abs(cols - c) <= 1.0
        keep = use & ~near
        values = worst_case(err[keep], pixel_tolerance(s, expect[keep]).max(axis=1),
                            {"n": np.full(keep.sum(), n), "col": cols[keep],
                             "rendered": row[keep], "expected": expect[keep],
                             "tir_predicted": tir_pred[keep]},
                            f"|pixel − predicted colour| (n = {n:g})")
        if len(pred_cols) == 1 and len(meas_cols) == 1:
            pos = worst_case(np.array([abs(meas_cols[0] - pred_cols[0])]), 1.0,
                             {"n": np.array([n]), "measured_col": np.array(meas_cols),
                              "predicted_col": np.array(pred_cols)},
                             f"|measured − predicted TIR column| (n = {n:g})")
        else:
            pos = Outcome(False, message=f"n = {n:g}: expected one red/blue switch, predicted "
                          f"{len(pred_cols)}, measured {len(meas_cols)} "
                          f"({[round(c, 2) for c in meas_cols]})")
        out = combine(values, pos)
        notes.append(f"n = {n:g}: θc = {math.degrees(math.asin(1 / n)):.3f}°, switch at column "
                     f"{', '.join(f'{c:.2f}' for c in meas_cols) or '-'} vs predicted "
                     f"{', '.join(f'{c:.2f}' for c in pred_cols) or '-'}")
        if not out.passed:
            out.message += "; " + save_failure(s, f"render_tir_prism_n{n:g}", img,
                                               [(column_mask(W, H, pred_cols), PREDICTED)])
        parts.append(out)
    return combine(*parts, notes=[*notes, "tolerances: colours half an output step + 64 "
                                          "float32 roundings, switch column 1 px"])
