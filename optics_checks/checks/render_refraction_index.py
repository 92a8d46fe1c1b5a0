"""Index of refraction measured from an image: the displacement of an edge behind a slab.

A clear glass slab (a box, ``kt = 1``, thickness :data:`THICKNESS`, faces z = 0 and
z = T) lies between an oblique camera (incidence θ = :data:`INCIDENCE` on the slab) and a
white emitting half-plane at z = −:data:`GAP`. Rays leave the slab parallel to their
incoming direction, displaced laterally by ``T (tan θ − tan θt) cos θ`` with
``sin θt = sin θ / n`` (Snell, docs/chapter-formulas.md §11), so the edge's image moves
with n: about 1.3 px per 10⁻³ of n here. For each pixel-centre ray the landing point on
the emitter plane is computed in closed form (two vector refractions,
:mod:`._closed_form`); the measured edge per row (:mod:`._subpixel`) is compared with
the prediction and the index is recovered as the n whose prediction matches:
``n̂ = n − m(n)/m′(n)`` with ``m`` the mean offset over rows, ``σ_n = σ_m / |m′|``.

Pass: ``|n̂ − n| ≤ (4 σ_m + 0.002 px + s)/|m′|`` for n = 1.5 and n = 1.33, where ``s`` is
the edge shift of secondary rays started off the surface by the renderer's declared
precision (:data:`._closed_form.SPAWN_ULPS`; ~1e-10 px in float64, 0.03 px in float32). The position
estimator uses local levels, so Fresnel losses and the slab's faint ghost images (2T tan θt
away, outside the window) do not move it: renderers with and without Fresnel agree.
"""

from __future__ import annotations

import math

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import _closed_form as cf
from ._imaging import View, convention, render_all
from ._subpixel import judged, offset_estimate, rows_edge

W, H = 64, 240
THICKNESS, GAP = 4.0, 0.5
#: Slab extent in x and y (the analysed rays stay far from its sides).
SLAB_SIZE = 40.0
INCIDENCE = 55.0
DISTANCE, FOOTPRINT = 20.0, 0.01
#: Slant of the edge from the y axis (an irrational pixel fraction per row).
SLANT = 12.3
INDICES = (1.5, 1.33)
#: Step of the numerical derivative of the predicted edge with respect to n.
DN = 1e-5


def view() -> View:
    """The camera: distance :data:`DISTANCE` from the top face's centre, at θ from its normal."""
    th = math.radians(INCIDENCE)
    target = np.array([0.0, 0.0, THICKNESS])
    pos = target + DISTANCE * np.array([-math.sin(th), 0.0, math.cos(th)])
    fov = 2.0 * math.degrees(math.atan(W * FOOTPRINT / (2.0 * DISTANCE)))
    return View(tuple(pos), tuple(target), (0.0, 1.0, 0.0), fov)


def through_slab(o: np.ndarray, d: np.ndarray, n: float, u: float = 0.0
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Rays leaving the slab's bottom face: points and directions (NaN where invalid);
    ``u > 0`` starts each refracted ray off the surface as :func:`._closed_form.spawned`."""
    down = np.array([0.0, 0.0, -1.0])
    t = cf.plane_distance(o, d, (0.0, 0.0, THICKNESS), (0.0, 0.0, 1.0))
    p = o + t[..., None] * d
    d1, _ = cf.refract(d, np.array([0.0, 0.0, 1.0]), 1.0 / n)  # air -> glass
    t = cf.plane_distance(cf.spawned(p, down, u), d1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    q = cf.spawned(p, down, u) + t[..., None] * d1
    d2, _ = cf.refract(d1, np.array([0.0, 0.0, 1.0]), n)  # glass -> air (normal faces d1)
    q_out = cf.spawned(q, down, u)
    inside = (np.abs(p[..., :2]) < 0.4 * SLAB_SIZE).all(-1) & (
        np.abs(q[..., :2]) < 0.4 * SLAB_SIZE).all(-1)
    return np.where(inside[..., None], q_out, np.nan), d2


def edge(n: float) -> cf.HalfPlane:
    """The emitter edge, through the point the central ray reaches for index ``n``."""
    v = view()
    o = np.asarray(v.position)[None]
    d = cf.unit(np.subtract(v.look_at, v.position))[None]
    q, d2 = through_slab(o, d, n)
    t = (-GAP - q[0, 2]) / d2[0, 2]
    land = q[0] + t * d2[0]
    a = math.radians(SLANT)
    return cf.HalfPlane(tuple(land), (math.sin(a), math.cos(a), 0.0), (0.0, 0.0, 1.0))


def margin_map(n_scene: float, n: float, u: float = 0.0) -> np.ndarray:
    """Signed distance (H, W) from the scene's edge (index ``n_scene``) of the landing
    point of each pixel-centre ray through a slab of index ``n`` (spawn offsets of ``u``)."""
    v = view()
    d = v.rays(W, H)
    o = np.broadcast_to(np.asarray(v.position), d.shape)
    q, d2 = through_slab(o, d, n, u)
    hp = edge(n_scene)
    return hp.margin(hp.landing(q, d2))


def check_scenes(s: Subject) -> dict[str, dict]:
    """One scene per index, written in the implementation's filter convention."""
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    out = {}
    for n in INDICES:
        box = {"shape": "box", "center": [0.0, 0.0, THICKNESS / 2],
               "size": [SLAB_SIZE, SLAB_SIZE, THICKNESS], "material": "glass"}
        out[f"slab_n{n:g}"] = render_scenes.edge_scene(
            view().table(), W, H, edge(n).rectangle(30.0, 30.0), max_depth=4,
            extra_materials={"glass": render_scenes.glass(n)}, extra_objects=[box],
            filter_convention=conv)
    return out


def recover_index(img: np.ndarray, n: float, u: float = 0.0) -> dict[str, float]:
    """Recovered index ``n̂ ± σ`` from one channel of the slab image of index ``n``, and
    the bound on ``|n̂ − n|`` for a renderer of unit roundoff ``u``."""
    pred, meas = rows_edge(img, margin_map(n, n))
    off = offset_estimate(meas, pred)
    pred_up, _ = rows_edge(img, margin_map(n, n + DN))
    slope = float(np.nanmean(pred_up - pred)) / DN  # px per unit n (m' = −slope)
    pred_spawn, _ = rows_edge(img, margin_map(n, n, u))
    spawn_px = abs(float(np.nanmean(pred_spawn - pred)))
    n_hat = n + off.mean / slope
    return {"n": n, "n_hat": n_hat, "sigma": off.sigma / abs(slope),
            "bound": (off.bound + spawn_px) / abs(slope),
            "px_per_n": slope, "offset_px": off.mean, "spawn_allowance_px": spawn_px,
            "rows": off.rows, "predicted": pred}


@check("render_refraction_index", ("render", "geometry"), {"render"},
       "the index of refraction recovered from the displacement of an edge seen through a "
       "glass slab (n = 1.5, 1.33) equals the scene's, resolving relative errors of 1e-3")
def render_refraction_index(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for n in INDICES:
        full = imgs[f"slab_n{n:g}"]
        r = recover_index(full[..., 1], n, s.u)
        pred = r.pop("predicted")
        parts.append(judged(s, f"render_refraction_index_n{n:g}", full, pred,
                            r["n_hat"] - n, r["bound"], r,
                            f"|recovered − scene index| (n = {n:g})",
                            f"n = {n:g}: no edge found where predicted"))
        if not math.isfinite(r["n_hat"]):
            continue
        notes.append(f"n = {n:g}: recovered {r['n_hat']:.5f} ± {r['sigma']:.5f} "
                     f"({r['px_per_n'] * 1e-3:.2f} px per 1e-3; bound {r['bound']:.5f}, "
                     f"i.e. relative {r['bound'] / n:.1e})")
    return combine(*parts, notes=notes)
