"""Reflection direction: the image of an edge in a plane mirror, to a fraction of a pixel.

A mirror (a rectangle in z = 0, ``kr = 1``) is seen at incidence θ (40° and 65°); the
reflected central ray meets, :data:`THROW` further on, a white emitting half-plane
perpendicular to it whose edge is slanted from the image columns. Each pixel-centre
ray's reflection ``d − 2(d·n)n`` (law of reflection, docs/chapter-formulas.md §11) lands
on the emitter plane in closed form; the measured edge per row (:mod:`._subpixel`) is
compared with the prediction. The mean offset is converted to an angle with the
predicted edge's sensitivity to a rotation of the reflected rays about the image's
vertical axis (computed by rotating the mirror normal by a small angle δ: the reflected
ray turns by 2δ), and reported as the measured reflection-direction error ± σ.

Pass: the mean offset within 4 standard errors + 0.002 px + the shift of reflected rays
started off the mirror by the declared precision (:data:`._closed_form.SPAWN_ULPS`) at both
angles (an error of
0.5° in the reflected direction moves the edge by about 10 px).
"""

from __future__ import annotations

import math

import numpy as np

from .. import render_scenes, scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import _closed_form as cf
from ._imaging import View, render_all
from ._subpixel import judged, offset_estimate, rows_edge

W, H = 64, 240
DISTANCE, THROW, FOOTPRINT = 12.0, 6.0, 0.01
INCIDENCES = (40.0, 65.0)
SLANT = 9.7
MIRROR_HALF = 4.0
#: Mirror-normal rotation (radians) for the sensitivity of the edge to the direction.
DELTA = 1e-5


def view(theta: float) -> View:
    th = math.radians(theta)
    pos = DISTANCE * np.array([-math.sin(th), 0.0, math.cos(th)])
    fov = 2.0 * math.degrees(math.atan(W * FOOTPRINT / (2.0 * DISTANCE)))
    return View(tuple(pos), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), fov)


def edge(theta: float) -> cf.HalfPlane:
    """The emitter edge, :data:`THROW` along the reflected central ray, facing back."""
    th = math.radians(theta)
    out = np.array([math.sin(th), 0.0, math.cos(th)])
    across0 = np.array([math.cos(th), 0.0, -math.sin(th)])  # ⊥ out and y
    a = math.radians(SLANT)
    along = math.cos(a) * np.array([0.0, 1.0, 0.0]) + math.sin(a) * across0
    return cf.HalfPlane(tuple(THROW * out), tuple(along), tuple(-out))


def margin_map(theta: float, tilt: float = 0.0, u: float = 0.0) -> np.ndarray:
    """Signed distance (H, W) from the edge of each pixel-centre ray reflected by the
    mirror whose normal is turned by ``tilt`` radians about the y axis (reflected rays
    started off the mirror as :func:`._closed_form.spawned` for ``u > 0``)."""
    v = view(theta)
    d = v.rays(W, H)
    o = np.broadcast_to(np.asarray(v.position), d.shape)
    nrm = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    t = cf.plane_distance(o, d, (0.0, 0.0, 0.0), nrm)
    p = o + t[..., None] * d
    ok = (np.abs(p[..., :2]) < 0.8 * MIRROR_HALF).all(-1)
    r = cf.reflect(d, nrm)
    hp = edge(theta)
    return np.where(ok, hp.margin(hp.landing(cf.spawned(p, nrm, u), r)), np.nan)


def check_scenes(s: Subject) -> dict[str, dict]:
    out = {}
    m = MIRROR_HALF
    for th in INCIDENCES:
        mirror = scenes.rectangle([-m, -m, 0.0], [2 * m, 0.0, 0.0], [0.0, 2 * m, 0.0],
                                  "mirror")
        out[f"mirror_{th:g}"] = render_scenes.edge_scene(
            view(th).table(), W, H, edge(th).rectangle(20.0, 20.0), max_depth=2,
            extra_materials={"mirror": render_scenes.mirror()}, extra_objects=[mirror])
    return out


@check("render_reflection_direction", ("render", "geometry"), {"render"},
       "the image of an edge in a tilted plane mirror (incidence 40°, 65°) lies where the "
       "law of reflection predicts, to a fraction of a pixel (resolves 0.5° easily)")
def render_reflection_direction(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for th in INCIDENCES:
        full = imgs[f"mirror_{th:g}"]
        img = full[..., 1]
        margin = margin_map(th)
        pred, meas = rows_edge(img, margin)
        off = offset_estimate(meas, pred)
        if not math.isfinite(off.mean):
            parts.append(judged(s, f"render_reflection_direction_{th:g}", full, pred,
                                math.nan, 0.0, {}, "", f"θ = {th:g}°: no edge found where "
                                "predicted"))
            continue
        pred_t, _ = rows_edge(img, margin_map(th, DELTA))
        px_per_deg = float(np.nanmean(pred_t - pred)) / math.degrees(2.0 * DELTA)
        err_deg, sig_deg = off.mean / px_per_deg, off.sigma / abs(px_per_deg)
        pred_s, _ = rows_edge(img, margin_map(th, 0.0, s.u))
        spawn_px = abs(float(np.nanmean(pred_s - pred)))
        parts.append(judged(s, f"render_reflection_direction_{th:g}", full, pred, off.mean,
                            off.bound + spawn_px,
                            {"incidence_deg": th, "offset_px": off.mean,
                             "direction_error_deg": err_deg, "sigma_deg": sig_deg},
                            f"|measured − predicted edge| in the mirror (θ = {th:g}°)", ""))
        notes.append(f"θ = {th:g}°: offset {off.mean:+.4f} ± {off.sigma:.4f} px = reflected "
                     f"direction error {err_deg:+.5f} ± {sig_deg:.5f}° "
                     f"({abs(px_per_deg):.1f} px/°)")
    return combine(*parts, notes=notes)
