"""Pixel sampling: camera rays go through pixel centres (docs/povray-semantics.md §1).

A white emitting half-plane faces the camera, its edge slanted by :data:`SLANT` from the
image's columns; a second scene turns it by 90° (edge near a row). The predicted edge of
each row (column) is where the ray through the pixel *centre* meets the edge line: a
ray–plane intersection in closed form (:mod:`._closed_form`). The measured edge is the
dark area in a window about it (:func:`._subpixel.edge_per_row`), which a point sampler
at pixel centres and an area (box-filter) supersampler both put at the same place, so the
check holds any correct renderer, and rejects

* rays through pixel corners (a half-pixel shift: 0.5 px),
* a supersampling grid that is not centred in the pixel (k×k samples at ``m/k``: a shift
  of 1/(2k) px, 0.125 px for k = 4),
* a flipped or transposed image.

Bound: the mean offset over rows within 4 standard errors + 0.002 px (docs/render-checks.md).
"""

from __future__ import annotations

import math

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import _closed_form as cf
from ._imaging import View, render_all
from ._subpixel import judged, offset_estimate, rows_edge

#: Long side (rows analysed) and short side of each image, pixels.
LONG, SHORT = 240, 64
#: Pixel footprint on the emitter plane and camera distance.
FOOTPRINT, DISTANCE = 0.01, 10.0
#: Edge slant from the image's column direction (an irrational fraction of a pixel per
#: row, so the rows sweep every sub-pixel phase).
SLANT = 7.3


def view(width: int, roll_deg: float) -> View:
    """Camera on the z axis looking down at the origin, rolled by ``roll_deg``."""
    fov = 2.0 * math.degrees(math.atan(width * FOOTPRINT / (2.0 * DISTANCE)))
    r = math.radians(roll_deg)
    return View((0.0, 0.0, DISTANCE), (0.0, 0.0, 0.0), (-math.sin(r), math.cos(r), 0.0), fov)


def edge(turned: bool) -> cf.HalfPlane:
    """The emitter edge through the origin, slanted; ``turned``: rotated by 90°."""
    a = math.radians(SLANT + (90.0 if turned else 0.0))
    return cf.HalfPlane((0.0013, -0.0021, 0.0), (math.sin(a), math.cos(a), 0.0),
                        (0.0, 0.0, 1.0))


CASES = {"columns": (SHORT, LONG, False), "rows": (LONG, SHORT, True)}


def check_scenes(s: Subject) -> dict[str, dict]:
    """The two scenes (edge crossing the rows; edge crossing the columns)."""
    out = {}
    for name, (w, h, turned) in CASES.items():
        hp = edge(turned)
        out[f"pixel_sampling_{name}"] = render_scenes.edge_scene(
            view(w, 0.0).table(), w, h, hp.rectangle(40.0, 40.0))
    return out


def margin_map(name: str) -> np.ndarray:
    """Closed-form signed distance (H, W) from the edge of each pixel-centre ray's landing."""
    w, h, turned = CASES[name]
    v = view(w, 0.0)
    d = v.rays(w, h)
    o = np.broadcast_to(np.asarray(v.position), d.shape)
    hp = edge(turned)
    return hp.margin(hp.landing(o, d))


@check("render_pixel_sampling", ("render", "geometry"), {"render"},
       "a slanted emitter edge lies where rays through pixel centres predict, to a fraction "
       "of a pixel in x and in y (a half-pixel or off-centre supersampling shift fails)")
def render_pixel_sampling(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for name, (_, _, turned) in CASES.items():
        full = imgs[f"pixel_sampling_{name}"]
        img = full[..., 1]
        margin = margin_map(name)
        if turned:  # the edge crosses the columns: measure along columns
            img, margin = img.T, margin.T
        pred, meas = rows_edge(img, margin)
        off = offset_estimate(meas, pred)
        axis = "y (rows)" if turned else "x (columns)"
        parts.append(judged(s, f"render_pixel_sampling_{name}", full, pred, off.mean,
                            off.bound, {"axis": axis, "offset_px": off.mean,
                                        "sigma_px": off.sigma},
                            f"|measured − predicted edge| along {axis}",
                            f"{axis}: no edge found where predicted", transposed=turned))
        notes.append(f"{axis}: offset {off.mean:+.4f} ± {off.sigma:.4f} px over {off.rows} "
                     f"lines (bound {off.bound:.4f})")
    return combine(*parts, notes=notes)
