"""The light exactly behind a surface, on the eye ray: the Blinn half vector is undefined.

A two-sided matte-and-glossy square (z = 0, 0.5 wide, ``ks > 0``) is seen straight from
above by :data:`VIEW`; a point light sits on the view axis just behind it, at (0, 0, −1).
The centre pixel of the odd-sized image looks along −z exactly, so at its hit point
``E = (0, 0, 1)`` and ``L̂ = (0, 0, −1)``: ``E + L̂ = 0`` and the half vector
``H = normalize(E + L̂)`` of the highlight (docs/chapter-formulas.md §3) has no direction.
The light is on the far side (``N·L̂ = −1``), so neither the diffuse term nor the highlight
lights the point, whatever H is taken to be, and the pixel is ``ka·C·ambient`` exactly.
Every other pixel sees a matte plane z = −2 (``ks = 0``) lit from above by the same light
(no attenuation: ``A = 1``; the square is above the light and shadows nothing):
``ka·C·ambient + kd·C·L·cos θ``, ``cos θ = 1/|ℓ − p|`` (docs/chapter-formulas.md §3, §6).
Those pixels put lit hits in the same batch as the centre's, so a renderer that computes
the highlight for every hit and masks it afterwards (``0·NaN`` is NaN) shows the defect.
Tolerance: :func:`._imaging.pixel_tolerance`; a non-finite pixel is an infinite error.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from ._imaging import PIXEL_TOLERANCE_NOTE, View, judge_pixels, render_all

W = H = 7  # odd: the centre pixel's ray is the view axis exactly
VIEW = View((0.0, 0.0, 6.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 50.0)
KA, KD, KS = 0.1, 0.6, 0.5
COLOR = np.array([0.9, 0.8, 0.7])
AMBIENT = np.array([0.3, 0.3, 0.3])
LIGHT = np.array([0.0, 0.0, -1.0])
SQUARE = 0.5  # its half-width 0.25 is inside the centre pixel's footprint (0.8 at z = 0)
FLOOR_Z = -2.0


def scene() -> dict:
    """The glossy square on the axis, the light behind it, the matte plane below."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H),
        {"glossy": scenes.material(COLOR.tolist(), ka=KA, kd=KD, ks=KS, n=20.0),
         "matte": scenes.material(COLOR.tolist(), ka=KA, kd=KD)},
        [scenes.rectangle([-SQUARE / 2, -SQUARE / 2, 0.0], [SQUARE, 0.0, 0.0],
                          [0.0, SQUARE, 0.0], "glossy"),
         scenes.plane([0.0, 0.0, FLOOR_Z], [0.0, 0.0, 1.0], "matte")],
        [scenes.point_light(LIGHT.tolist(), [1.0, 1.0, 1.0]),
         scenes.ambient_light(AMBIENT.tolist())])


def predicted() -> np.ndarray:
    """(H, W, 3): ``ka·C·ambient`` at the centre (the square, lit from behind), elsewhere
    ``ka·C·ambient + kd·C·cos θ`` on the plane z = −2 (docs/chapter-formulas.md §3)."""
    p = VIEW.floor_points(W, H, FLOOR_Z)
    v = LIGHT - p
    cos = v[..., 2] / np.linalg.norm(v, axis=2)
    out = KA * COLOR * AMBIENT + KD * COLOR * cos[..., None]
    out[H // 2, W // 2] = KA * COLOR * AMBIENT
    return out


@check("render_half_vector", "render", {"render"},
       "a light exactly behind a glossy surface on the eye ray (E + L̂ = 0: no half "
       "vector): the pixel is ka·C·ambient exactly, and lit pixels beside it in the batch "
       "are ka·C·ambient + kd·C·cos θ; no pixel is NaN")
def render_half_vector(s: Subject) -> Outcome:
    img = render_all(s, {"half_vector": scene()})["half_vector"]
    out = judge_pixels(s, "render_half_vector", img, predicted(),
                       "|v − prediction| (centre: the light behind, E + L̂ = 0)")
    out.message += PIXEL_TOLERANCE_NOTE
    return out
