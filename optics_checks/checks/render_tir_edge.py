"""The onset of total internal reflection, located to a fraction of a pixel.

A clear glass box (``kt = 1``, ``kr = 0``: no Fresnel, so the switch is sharp) is seen
from above through its top face z = 0, near its side face x = 0. A camera ray of
direction d enters the top face and, since the face is horizontal, keeps its tangential
components divided by n (Snell, docs/chapter-formulas.md §11): inside, its x component is
``d_x / n``. At the side face (normal x) the internal incidence satisfies
``cos θi = d_x / n``, so the ray is totally reflected iff ``sin θi > 1/n``, i.e.

    ``d_x < √(n² − 1)``   (exact, no other geometry involved).

Refracted rays leave the side face downward and meet a red emitter under the side face
(z = −5, x > 0); totally reflected rays cross to the bottom face, leave it and see the
blue background. The predicted boundary in each row is where ``d_x − √(n² − 1)`` changes
sign between pixel centres; the measured one is the red area in a window about it
(:mod:`._subpixel`). The camera is rolled so that the boundary is slanted.

Pass: mean offset within 4 standard errors + 0.002 px, for n = 1.3 and n = 1.25 (the
boundary moves by about 6 px per 10⁻³ of n). The check needs Fresnel-free glass; it skips
where the adapter declares ``render_limits["fresnel_free_glass"]`` (a dielectric with
Fresnel fades the transmitted share continuously to 0 at the critical angle).
"""

from __future__ import annotations

import math

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import _closed_form as cf
from ._imaging import View, convention, render_all, require_render_model
from ._subpixel import judged, offset_estimate, rows_edge

W, H = 64, 200
INDICES = (1.3, 1.25)
#: Glass box: x in [−4, 0], y in [−4, 4], z in [−4, 0].
BOX_CENTER, BOX_SIZE = (-2.0, 0.0, -2.0), (4.0, 8.0, 4.0)
#: Where the central ray enters the top face, camera distance, field of view, roll.
ENTRY = (-0.6, 0.0, 0.0)
DISTANCE, FOV, ROLL = 10.0, 2.0, 8.0


def view(n: float) -> View:
    """Central ray at the critical direction for ``n``, rolled by :data:`ROLL` degrees."""
    dx = math.sqrt(n * n - 1.0)
    d = np.array([dx, 0.0, -math.sqrt(1.0 - dx * dx)])
    pos = np.asarray(ENTRY) - DISTANCE * d
    up = cf.rotate(np.array([0.0, 1.0, 0.0]), d, math.radians(ROLL))
    return View(tuple(pos), ENTRY, tuple(up), FOV)


def margin_map(n: float) -> np.ndarray:
    """``d_x − √(n² − 1)`` (H, W) at each pixel centre (> 0: refracted, red), NaN where the
    ray would not enter the top face and then meet the side face."""
    v = view(n)
    d = v.rays(W, H)
    o = np.broadcast_to(np.asarray(v.position), d.shape)
    t = cf.plane_distance(o, d, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    p = o + t[..., None] * d
    inner, _ = cf.refract(d, np.array([0.0, 0.0, 1.0]), 1.0 / n)
    s = -p[..., 0] / inner[..., 0]  # to the side face x = 0
    z_side = p[..., 2] + s * inner[..., 2]
    ok = (p[..., 0] < -0.05) & (p[..., 0] > -3.9) & (np.abs(p[..., 1]) < 3.5) & (z_side > -3.5)
    return np.where(ok, d[..., 0] - math.sqrt(n * n - 1.0), np.nan)


def check_scenes(s: Subject) -> dict[str, dict]:
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    emitter = {"corner": [0.0, -30.0, -5.0], "edge1": [30.0, 0.0, 0.0],
               "edge2": [0.0, 60.0, 0.0]}  # edge1 × edge2 = +z: lit from above
    return {f"tir_box_n{n:g}": render_scenes.tir_box_scene(
        view(n).table(), W, H, BOX_CENTER, BOX_SIZE, n, emitter, conv) for n in INDICES}


@check("render_tir_edge", ("render", "geometry"), {"render"},
       "looking into a glass box (n = 1.3, 1.25), the side face turns into a mirror exactly "
       "where d_x = √(n² − 1), located to a fraction of a pixel")
def render_tir_edge(s: Subject) -> Outcome:
    require_render_model(s, "fresnel_free_glass")
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for n in INDICES:
        full = imgs[f"tir_box_n{n:g}"]
        pred, meas = rows_edge(full[..., 0], margin_map(n))
        off = offset_estimate(meas, pred)
        parts.append(judged(s, f"render_tir_edge_n{n:g}", full, pred, off.mean, off.bound,
                            {"n": n, "offset_px": off.mean, "sigma_px": off.sigma},
                            f"|measured − predicted TIR boundary| px (n = {n:g})",
                            f"n = {n:g}: no TIR boundary where predicted"))
        if not math.isfinite(off.mean):
            continue
        notes.append(f"n = {n:g}: θc = {math.degrees(math.asin(1 / n)):.3f}°, boundary offset "
                     f"{off.mean:+.4f} ± {off.sigma:.4f} px over {off.rows} rows "
                     f"(bound {off.bound:.4f})")
    return combine(*parts, notes=notes)
