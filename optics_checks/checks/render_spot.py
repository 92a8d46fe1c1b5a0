"""Spotlight cone: the lit disc on the floor and the profile inside it.

A spotlight at height ``h`` points straight down at a matte floor seen from above. With
``cos α = h/d`` the angle from the axis (also the floor's ``N·L̂``), a pixel is

    v = kd·P·C·f(cos α)·cos α,

with ``f`` the declared profile: POV-Ray's ``cos^tightness × smoothstep(cos falloff,
cos radius, cos α)`` (docs/povray-semantics.md §4), or the chapter's ``(1 − t)·c_max + t·c_min``,
``t = (1 − cos α)/(1 − cos(θ/2))`` inside the cone of full angle θ (docs/chapter-formulas.md §8).

A hard-edged spot lights a disc of radius ``r = h·tan(θ/2)`` (θ/2 = POV-Ray's
``radius = falloff``). The edge is located along the pixel row and column nearest the
disc's centre (halfway between the last lit and first unlit pixel centres) and must be
within 1 px of the predicted chord ends (point sampling puts it within ½ px); the lit
area's equivalent radius must be within 1 px of ``r``; and no pixel farther than 1 px from
the circle may be misclassified.

A value's tolerance is :func:`~._imaging.pixel_tolerance` plus the profile's amplification
of an error in the renderer's cos α, ``kd·cos α·|f'(cos α)|·64u`` (``u`` of the declared
``dtype``): near a soft profile's falloff edge ``f'`` is hundreds of times ``f``.

``render_spot_cone`` uses profiles POV-Ray expresses exactly (its own profile, hard and
soft, one with every profile field left out, which must render with the documented
defaults radius 30°, falloff 45°, tightness 0, and the chapter's hard-edged cone
``c_max = c_min``); ``render_spot_chapter_profile``
uses the chapter's linear profile, which the POV-Ray exporter refuses (that check is then
skipped with the exporter's reason).
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import (
    MEASURED,
    PREDICTED,
    View,
    circle_mask,
    pixel_tolerance,
    render_all,
    save_failure,
)

W, H = 96, 72
KD = 0.8
SPOT = np.array([0.6, 0.2, 2.0])  # off-centre: a mirrored image puts the disc elsewhere
VIEW = View((0.3, 0.0, 5.0), (0.3, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0)

#: name -> (profile, shape parameters, half-angle of a hard edge in degrees or None)
SPOTS = {
    "povray_hard": ("povray", {"radius": 22.0, "falloff": 22.0, "tightness": 8.0}, 22.0),
    "povray_soft": ("povray", {"radius": 15.0, "falloff": 35.0, "tightness": 2.0}, None),
    "chapter_hard": ("chapter", {"angle": 56.0, "c_max": 0.8, "c_min": 0.8}, 28.0),
    # every profile field left out: the documented defaults (POVRAY_DEFAULTS) apply
    "povray_defaults": ("povray", {}, None),
}
#: docs/scene-format.md's defaults of the POV-Ray profile's fields (POV-Ray's own).
POVRAY_DEFAULTS = {"radius": 30.0, "falloff": 45.0, "tightness": 0.0}
CHAPTER_LINEAR = {"chapter_linear": ("chapter", {"angle": 50.0, "c_max": 1.0, "c_min": 0.3},
                                     25.0)}


def scene(profile: str, shape: dict[str, float]) -> dict:
    """A matte floor under one downward spotlight (no ambient)."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H), {"floor": scenes.material([1.0, 1.0, 1.0], kd=KD)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")],
        [scenes.spot_light(SPOT.tolist(), [0.0, 0.0, -1.0], [1.0, 1.0, 1.0], profile=profile,
                           **shape)])


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes these checks render (for :mod:`.render_energy_bound`)."""
    return {f"spot_{k}": scene(p, sh) for k, (p, sh, _) in {**SPOTS, **CHAPTER_LINEAR}.items()}


def profile(kind: str, shape: dict[str, float], cos_a: np.ndarray) -> np.ndarray:
    """The declared profile factor at ``cos α``."""
    if kind == "chapter":
        # docs/chapter-formulas.md §8: linear in cos α between c_max (axis) and c_min (edge),
        # 0 outside
        ch = math.cos(math.radians(shape["angle"]) / 2.0)
        t = (1.0 - cos_a) / (1.0 - ch)
        return np.where(cos_a >= ch, (1.0 - t) * shape["c_max"] + t * shape["c_min"], 0.0)
    # docs/povray-semantics.md §4: cos^tightness × smoothstep(cos falloff, cos radius, cos α);
    # hard if equal
    shape = {**POVRAY_DEFAULTS, **shape}
    a = np.power(np.maximum(cos_a, 0.0), shape["tightness"])
    cr, cf = (math.cos(math.radians(shape[k])) for k in ("radius", "falloff"))
    if cr > cf:
        x = np.clip((cos_a - cf) / (cr - cf), 0.0, 1.0)
        smooth = (3.0 - 2.0 * x) * x * x
    else:
        smooth = np.zeros_like(cos_a)
    return np.where(cos_a >= cr, a, a * np.where(cos_a < cf, 0.0, smooth))


def profile_slope(kind: str, shape: dict[str, float], cos_a: np.ndarray) -> np.ndarray:
    """``df/d(cos α)`` of :func:`profile`, in closed form, away from a hard edge (where
    ``f`` jumps; the edge test judges those pixels): 0 outside the cone.

    POV-Ray's ``f = cᵗ·s(x)`` gives ``t·cᵗ⁻¹·s(x) + cᵗ·6x(1 − x)/(cos radius − cos falloff)``
    between falloff and radius and ``t·cᵗ⁻¹`` inside radius; the chapter's linear profile
    ``(c_max − c_min)/(1 − cos(θ/2))`` inside the cone.
    """
    c = np.asarray(cos_a, dtype=np.float64)
    if kind == "chapter":
        ch = math.cos(math.radians(shape["angle"]) / 2.0)
        return np.where(c >= ch, (shape["c_max"] - shape["c_min"]) / (1.0 - ch), 0.0)
    shape = {**POVRAY_DEFAULTS, **shape}
    t = shape["tightness"]
    cp = np.maximum(c, 0.0)
    a = np.power(cp, t)
    da = t * np.power(cp, t - 1.0) if t != 0.0 else np.zeros_like(c)
    cr, cf = (math.cos(math.radians(shape[k])) for k in ("radius", "falloff"))
    if cr > cf:
        x = np.clip((c - cf) / (cr - cf), 0.0, 1.0)
        soft = da * (3.0 - 2.0 * x) * x * x + a * 6.0 * x * (1.0 - x) / (cr - cf)
    else:
        soft = np.zeros_like(c)
    return np.where(c >= cr, da, np.where(c < cf, 0.0, soft))


#: Roundings of the declared precision allowed in the renderer's cos α (as ``_imaging.REL_TOL``
#: allows 64 float32 roundings of a value; a dot product of unit vectors, so absolute).
COS_ULPS = 64.0


def value_tolerance(s: Subject, kind: str, shape: dict[str, float], cos_a: np.ndarray,
                    pred: np.ndarray) -> np.ndarray:
    """The bound on a pixel: :func:`pixel_tolerance` of the value plus the profile's
    amplification of an error ``δc = COS_ULPS·u`` (``u`` the unit roundoff of the declared
    ``dtype``) in the renderer's cos α: ``kd·cos α·|f'(cos α)|·δc``."""
    # the profile amplifies cos α errors: docs/render-checks.md, "Spot profile conditioning"
    slope = KD * cos_a * np.abs(profile_slope(kind, shape, cos_a)) * (COS_ULPS * s.u)
    return pixel_tolerance(s, pred) + slope[..., None]


def _geometry() -> tuple[np.ndarray, np.ndarray]:
    p = VIEW.floor_points(W, H)
    rho = np.hypot(p[..., 0] - SPOT[0], p[..., 1] - SPOT[1])
    return rho, SPOT[2] / np.hypot(rho, SPOT[2])  # cos α = h/d


def _edges(lit: np.ndarray, r: float) -> list[tuple[str, float, float]]:
    """(where, measured, predicted) edge positions in pixels along the row and column
    nearest the disc's centre."""
    (cf, rf), = VIEW.project(np.array([[SPOT[0], SPOT[1], 0.0]]), W, H)
    out = []
    j, i = int(round(rf)), int(round(cf))
    p = VIEW.floor_points(W, H)
    for axis, line, idx in (("row", lit[j, :], j), ("column", lit[:, i], i)):
        pts = p[idx, :] if axis == "row" else p[:, idx]
        off = (pts[0, 1] - SPOT[1]) if axis == "row" else (pts[0, 0] - SPOT[0])
        half = math.sqrt(max(r * r - off * off, 0.0))  # chord half-length on that line
        k = 0 if axis == "row" else 1
        x, y = SPOT[0], SPOT[1]
        ends = np.array([[x - half, y + off, 0.0], [x + half, y + off, 0.0]] if axis == "row"
                        else [[x + off, y - half, 0.0], [x + off, y + half, 0.0]])
        pred = np.sort(VIEW.project(ends, W, H)[:, k])
        on = np.nonzero(line)[0]
        if on.size == 0:
            out += [(f"{axis} {idx} low", math.nan, pred[0]), (f"{axis} {idx} high", math.nan,
                                                               pred[1])]
            continue
        out += [(f"{axis} {idx} low", on[0] - 0.5, pred[0]),
                (f"{axis} {idx} high", on[-1] + 0.5, pred[1])]
    return out


def _spot_outcome(s: Subject, name: str, kind: str, shape: dict[str, float],
                  half_deg: float | None, img: np.ndarray, check_name: str) -> tuple[Outcome, str]:
    rho, cos_a = _geometry()
    pred = KD * (profile(kind, shape, cos_a) * cos_a)[..., None] * np.ones(3)
    tol = value_tolerance(s, kind, shape, cos_a, pred)
    err = np.abs(img - pred)
    rows, cols = np.divmod(np.arange(H * W), W)
    parts = [worst_case(err.reshape(-1, 3).max(axis=1), tol.reshape(-1, 3).max(axis=1),
                        {"scene": np.full(H * W, name), "row": rows, "col": cols,
                         "rendered": img.reshape(-1, 3), "predicted": pred.reshape(-1, 3)},
                        f"|v − kd·f(cos α)·cos α| ({name})")]
    note = ""
    marks = []
    if half_deg is not None:
        r = SPOT[2] * math.tan(math.radians(half_deg))  # r = h·tan(θ/2)
        px = VIEW.footprint(W, H)
        inside = rho < r
        lit = img.max(axis=2) > 0.5 * float(pred[inside].min())
        wrong = (lit != inside) & (np.abs(rho - r) > px)
        parts.append(Outcome(not wrong.any(), float(wrong.sum()), 0.5, cases=H * W,
                             message=f"{int(wrong.sum())} pixels farther than 1 px from the "
                             f"predicted edge misclassified ({name})"))
        r_area = math.sqrt(lit.sum() / math.pi) * px
        edges = _edges(lit, r)
        e = np.array([abs(m - p) if math.isfinite(m) else math.inf for _, m, p in edges]
                     + [abs(r_area - r) / px])
        parts.append(worst_case(e, 1.0, {"edge": np.array([w for w, _, _ in edges]
                                                           + ["lit-area equivalent radius"]),
                                         "measured_px": np.array([m for _, m, _ in edges]
                                                                 + [r_area / px]),
                                         "predicted_px": np.array([p for _, _, p in edges]
                                                                  + [r / px])},
                                f"edge offset in px ({name})"))
        note = (f"{name}: radius {r_area:.4f} (lit area) vs h·tan(θ/2) = {r:.4f}, 1 px = "
                f"{px:.4f}; edges {', '.join(f'{m:.1f}/{p:.2f}' for _, m, p in edges)} px")
        marks = [(circle_mask(VIEW, W, H, SPOT[:2], r), PREDICTED), (wrong, MEASURED)]
    out = combine(*parts)
    if not out.passed:
        out.message += "; " + save_failure(s, f"{check_name}_{name}", img, marks)
    return out, note


def _run(s: Subject, spots: dict, check_name: str) -> Outcome:
    imgs = render_all(s, {f"spot_{k}": scene(p, sh) for k, (p, sh, _) in spots.items()})
    parts, notes = [], []
    for k, (kind, shape, half) in spots.items():
        out, note = _spot_outcome(s, k, kind, shape, half, imgs[f"spot_{k}"], check_name)
        parts.append(out)
        notes += [note] if note else []
    return combine(*parts, notes=[*notes, "tolerances: values half an output step + 64 "
                                          "float32 roundings + the profile's slope × 64 "
                                          "roundings of cos α (declared precision), edges "
                                          "1 px (point sampling at pixel centres)"])


@check("render_spot_cone", "render", {"render"},
       "spotlight straight down: the lit disc has radius h·tan(θ/2) (edges within 1 px) and "
       "the profile inside equals POV-Ray's (hard and soft) and the chapter's hard cone")
def render_spot_cone(s: Subject) -> Outcome:
    return _run(s, SPOTS, "render_spot_cone")


@check("render_spot_chapter_profile", "render", {"render"},
       "chapter spotlight with the linear profile c_max → c_min: disc radius h·tan(θ/2) and "
       "the linear profile inside (POV-Ray cannot express it: skipped there)")
def render_spot_chapter_profile(s: Subject) -> Outcome:
    return _run(s, CHAPTER_LINEAR, "render_spot_chapter_profile")
