"""A torus's hole in its own shadow: the inner wall, seen from the centre, is lit by an area
light outside the torus only through the tube, so it shows its ambient term alone.

An opaque matte torus (centre ``CENTRE``, 3 off the origin across the axis; axis z, R = 1,
r = 0.9; ``ka``, ``kd`` > 0, no specular) with the eye at its centre, in the hole, on the
axis, looking along +x with :mod:`.render_camera_in_glass`'s lens. Below, coordinates are
the torus's own (its centre 0). A camera ray of horizontal component
``c = |d_xy|`` meets the tube iff ``c² ≥ 1 − r²/R²`` = 0.19; every camera ray has
c > 0.6, so the whole image is the inner wall, at points within 0.5 of the axis and
0.5 of the mid-plane. The light is a rectangular area light (POV-Ray's ``area_light``,
4 × 4 grid) at x = −5, |y|, |z| ≤ 0.3. A segment from such a wall point to a point of
the light crosses the cylinder ρ = R at a height between the two ends' (|z| ≤ 0.5), which
is inside the tube (distance to the core circle < r): every shadow ray is blocked, and
every pixel is exactly ``ka·C·A`` (ambient A, colour C; docs/chapter-formulas.md §2),
whatever the wall's normal. A renderer that lets a shadow ray from a surface leave its
own non-convex solid unchecked (the tangent-plane shortcut applied on the inner half of
a torus), or whose shadow certificate clears a chord through the tube, lights the wall
with its diffuse term: up to ``kd·C·I·N·L̂`` more. The centre off the origin makes the
outer-half rule's distance to the axis be taken from the centre (``p − c``: with
``p + c`` every wall point lies 6 from the axis, "outer half", and is lit). Pass: every
pixel within the pixel tolerance of ``ka·C·A``. The shadow rays start on the torus's own
points and the light is extended, so the renderer's shadow culling (its own-point
shortcuts) is exercised.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from . import render_camera_in_glass as in_glass
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_image_output import scene_result
from .render_weights import per_channel

R, RT = 1.0, 0.9
COLOR = (0.8, 0.6, 0.4)
KA, KD = 0.25, 0.7
AMBIENT = (1.0, 1.0, 1.0)
LIGHT_X, LIGHT_HALF = -5.0, 0.3
#: The torus's centre (and the eye's): off the origin, across the axis.
CENTRE = (0.0, 3.0, 0.0)


def scene(filter_convention: str = "object") -> dict:
    """The eye at the matte torus's centre, the area light outside it at x = −5 (both
    relative to ``CENTRE``)."""
    c = np.asarray(CENTRE)
    view = View(CENTRE, tuple(c + np.subtract(in_glass.VIEW.look_at,
                                                       in_glass.VIEW.position)),
                         in_glass.VIEW.up, in_glass.VIEW.fov)
    return scenes.scene(
        view.table(), scenes.image(in_glass.W, in_glass.H, max_depth=2),
        {"matte": scenes.material(list(COLOR), ka=KA, kd=KD)},
        [scenes.shape("torus", list(CENTRE), [0.0, 0.0, 1.0], R, RT, mat="matte")],
        [scenes.ambient_light(list(AMBIENT)),
         scenes.window_grid_light((c + [LIGHT_X, 0.0, 0.0]).tolist(),
                                  [0.0, 2 * LIGHT_HALF, 0.0],
                                  [0.0, 0.0, 2 * LIGHT_HALF], [4, 4], [1.0, 1.0, 1.0])],
        filter_convention)


def wall_points() -> np.ndarray:
    """The camera rays' first points on the inner wall (H·W, 3), solved in closed form
    (the ray from the centre: t² − 2tR·c + R² − r² = 0, nearer root)."""
    d = in_glass.VIEW.rays(in_glass.W, in_glass.H).reshape(-1, 3)
    c = np.hypot(d[:, 0], d[:, 1])
    disc = R * R * c * c - (R * R - RT * RT)
    if np.any(disc <= 0.0):  # pragma: no cover - a design guard
        raise AssertionError("a camera ray leaves through the hole")
    t = R * c - np.sqrt(disc)
    return d * t[:, None]


def _design_guard() -> None:
    """Every segment from a wall point to the light's corners and centre crosses ρ = R
    inside the tube (|z| there below r)."""
    p = wall_points()
    for ly in (-LIGHT_HALF, 0.0, LIGHT_HALF):
        for lz in (-LIGHT_HALF, 0.0, LIGHT_HALF):
            q = np.array([LIGHT_X, ly, lz])
            # the far crossing of ρ = R on the light's side: solve |p_xy + s(q − p)_xy| = R
            a = (q[:2] - p[:, :2])
            aa = np.sum(a * a, axis=1)
            bb = 2.0 * np.sum(p[:, :2] * a, axis=1)
            cc = np.sum(p[:, :2] ** 2, axis=1) - R * R
            s = (-bb + np.sqrt(bb * bb - 4 * aa * cc)) / (2 * aa)
            z = p[:, 2] + s * (q[2] - p[:, 2])
            if not (np.all((s > 0) & (s < 1)) and np.max(np.abs(z)) < RT):
                raise AssertionError("a wall point sees the light")  # pragma: no cover
    if math.hypot(LIGHT_HALF, LIGHT_HALF) >= abs(LIGHT_X) - R - RT:  # pragma: no cover
        raise AssertionError("the light touches the torus")


@check("render_torus_shadow", "render", {"render"},
       "the eye at a matte torus's centre, an area light outside it: every shadow ray from "
       "the inner wall crosses the tube, so every pixel is the ambient term ka·C·A "
       "(a torus's own points are shadowed through its own tube)")
def render_torus_shadow(s: Subject) -> Outcome:
    _design_guard()
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"torus_shadow": scene(conv)})["torus_shadow"]
    pred = np.broadcast_to(KA * np.asarray(COLOR) * np.asarray(AMBIENT), img.shape)
    err = np.abs(img - pred)
    out = per_channel(s, "render_torus_shadow", img, err, pixel_tolerance(s, pred),
                      "|pixel − ka·C·A|", {"value": img, "predicted": pred})
    lit = int(np.sum(np.any(err > pixel_tolerance(s, pred), axis=-1)))
    out.message += f"; {lit} of {img.shape[0] * img.shape[1]} pixels lit beyond ambient"
    out.scenes = [scene_result("torus_shadow", out)]
    return out
