"""Recursion depth, exactly: a mirror corridor shows one image per allowed reflection.

Two parallel plane mirrors x = ±a (``kr = 1``) face each other; a small glowing sphere
sits between them and the camera looks down the corridor. The method of images
(docs/verification-methods.md §7) puts the image seen after k reflections at the sphere's
centre reflected alternately in the two planes, starting with either mirror, so there are
two images for every k ≥ 1 at distinct, predicted positions. Under the depth convention
of docs/scene-format.md (camera rays are level 1, each reflection costs one level, a ray
past ``max_depth`` is black: POV-Ray's ``max_trace_level``, Mitsuba's ``max_depth``), an
image needing k reflections is visible iff ``k ≤ max_depth − 1``.

The check renders ``max_depth`` = 3 and 6 and requires, at every predicted image position
with k ≤ :data:`K_MAX`, a bright image exactly when ``k < max_depth`` (brightest pixel in
a 3×3 window above ½) and the image's intensity centroid within
:data:`CENTROID_TOL` px of the projected centre. One level more or one less changes
two images: it fails.
"""

from __future__ import annotations

import math

import numpy as np

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import PREDICTED, View, render_all, save_failure

W, H = 320, 40
HALF_WIDTH = 0.25
MARKER = (0.1, 6.0, 0.0)
RADIUS = 0.09
DEPTHS = (3, 6)
#: Largest reflection count examined (all its images are inside the field of view).
K_MAX = 8
#: Presence threshold on the brightest pixel near a predicted image (radiance 1 vs 0).
PRESENT = 0.5
#: Largest |centroid − projected centre| of a visible image (pixels): a disc of radius
#: about 2 px, point sampled, has its centroid within a few tenths of a pixel.
CENTROID_TOL = 0.35

VIEW = View((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 90.0)


def images(k_max: int = K_MAX) -> list[tuple[int, np.ndarray]]:
    """``(k, centre)`` of every virtual image made by exactly k reflections, k ≤ ``k_max``."""
    a = HALF_WIDTH
    out = [(0, np.array(MARKER))]
    for first in (+1.0, -1.0):  # the mirror the light leaves the marker toward
        x, side = MARKER[0], first
        for k in range(1, k_max + 1):
            x = 2.0 * side * a - x  # reflection in the plane x = side·a
            side = -side
            out.append((k, np.array([x, MARKER[1], MARKER[2]])))
    return out


def check_scenes(s: Subject) -> dict[str, dict]:
    return {f"corridor_depth{m}": render_scenes.corridor_scene(
        VIEW.table(), W, H, HALF_WIDTH, MARKER, RADIUS, m) for m in DEPTHS}


def _centroid(img: np.ndarray, col: float, row: float, half: int = 4) -> np.ndarray:
    c0, r0 = int(round(col)), int(round(row))
    win = img[max(r0 - half, 0):r0 + half + 1, max(c0 - half, 0):c0 + half + 1]
    rr, cc = np.mgrid[max(r0 - half, 0):r0 + half + 1, max(c0 - half, 0):c0 + half + 1]
    tot = win.sum()
    return np.array([(cc * win).sum() / tot, (rr * win).sum() / tot])


@check("render_recursion_depth", ("render", "geometry"), {"render"},
       "a mirror corridor shows exactly the images of ≤ max_depth − 1 reflections "
       "(max_depth 3 and 6), each at its predicted position; one level more or less fails")
def render_recursion_depth(s: Subject) -> Outcome:
    imgs = render_all(s, check_scenes(s))
    parts, notes = [], []
    for m in DEPTHS:
        img = imgs[f"corridor_depth{m}"].mean(axis=2)
        rows = []
        for k, centre in images():
            col, row = VIEW.project(centre[None], W, H)[0]
            c0, r0 = int(round(col)), int(round(row))
            peak = float(img[r0 - 1:r0 + 2, c0 - 1:c0 + 2].max())
            seen = peak > PRESENT
            cen = _centroid(img, col, row) if seen else np.array([np.nan, np.nan])
            rows.append((k, col, row, seen, float(np.hypot(*(cen - (col, row))))))
        expect = np.array([k < m for k, *_ in rows])
        seen = np.array([r[3] for r in rows])
        wrong = expect != seen
        n_seen, n_expect = int(seen.sum()), int(expect.sum())
        count = Outcome(not wrong.any(), float(wrong.sum()), 0.0, cases=len(rows),
                        counterexample=None if not wrong.any() else {
                            "max_depth": m, "images_seen": n_seen, "images_expected": n_expect,
                            "wrong_k": [int(r[0]) for r, w in zip(rows, wrong, strict=True)
                                        if w]},
                        message=f"max_depth {m}: {n_seen} images seen, {n_expect} expected "
                                f"(k ≤ {m - 1} reflections)")
        dist = np.array([r[4] for r in rows if r[3] and r[0] < m])
        pos = worst_case(dist, CENTROID_TOL, {"k": np.array([r[0] for r in rows if r[3]
                                                             and r[0] < m])},
                         f"|image centroid − predicted| px (max_depth {m})") if dist.size \
            else Outcome(False, message=f"max_depth {m}: no image where predicted")
        out = combine(count, pos)
        if not out.passed:
            mask = np.zeros((H, W), dtype=bool)
            for _, col, row, *_ in rows:
                mask[int(round(row)), int(round(col))] = True
            out.message += "; " + save_failure(s, f"render_recursion_depth_{m}",
                                               imgs[f"corridor_depth{m}"], [(mask, PREDICTED)])
        parts.append(out)
        notes.append(f"max_depth {m}: {n_seen} images (expected {n_expect}), worst centroid "
                     f"offset {np.max(dist) if dist.size else math.nan:.3f} px")
    return combine(*parts, notes=notes)
