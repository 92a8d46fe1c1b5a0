"""The eye inside a glass torus's tube, and the eye in its hole: a torus is a solid, and its
hole is outside it.

Both scenes are :mod:`.render_camera_in_glass`'s (the same camera, image and lit-or-black
judgement): the eye inside a clear water slab of index n_w (faces x = −2 and x = 3),
looking along +x through a clear glass slab (x ∈ [1, 2]) at an emitting plane x = 5 of
radiance E. The faces are parallel, so n·sin θ0 is conserved (Snell,
docs/chapter-formulas.md §11) and a camera ray leaves the water at x = 3 iff
n_w sin θ0 < n_out, the index beyond that face (cos θ0 = d_x); a ray reflected totally there
is past ``max_depth = 4`` before it meets anything that shades (black). A torus is added:

* **tube** — a clear torus of index n_t (centre (0, −3000, 0), axis z, R = 3000, r = 2000)
  whose core circle passes through the eye along +x holds both slabs, nested (the torus
  listed first): their corners lie within 710 of the core, inside the tube, so a ray
  reflected totally between the water's faces meets nothing else however deep a
  renderer traces it. The medium beyond the water is
  the torus's: lit iff ``d_x > √(1 − (n_t/n_w)²)`` (exact), a disc of angular radius
  asin(n_t/n_w). A renderer that treats a torus as an open surface (no medium), or does
  not ask a torus whether it holds the eye, reads air there: the smaller disc
  asin(1/n_w).
* **hole** — a clear torus of index n_t centred *at the eye*, axis x (the view axis),
  R = 50, r = 0.5, inside the water slab: the eye is on the axis, in the hole, outside the
  solid, and no camera ray meets the torus (its tube lies 49.5–50.5 off the axis within
  |x| ≤ 0.5, where every camera ray is within 0.7 of it). The image is the water's disc,
  lit iff ``d_x > √(1 − 1/n_w²)``. A renderer whose torus "contains" the points of its axis
  (the nearest core point taken as the centre there, where every core point is nearest)
  starts the camera rays in the torus's glass as well.

Pass: every judged pixel (:func:`.render_camera_in_glass.judged_mask`) within the pixel
tolerance of E or 0 in each scene of :data:`TUBE` and :data:`HOLE` (every disc between
23.6° and 38.7° off axis, inside the image's 42° half-width). Skips where the adapter
declares ``render_limits["fresnel_free_glass"]``.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import render_camera_in_glass as in_glass

#: (n_w, n_t) of the tube scenes: discs asin(n_t/n_w) = 36.9°, 38.7° (air: 23.6°, 30°).
TUBE = ((2.5, 1.5), (2.0, 1.25))
#: (n_w, n_t) of the hole scenes: discs asin(1/n_w) = 30°, 38.7°, whatever n_t.
HOLE = ((2.0, 1.2), (1.6, 2.4))
#: (centre, axis, R, r) of each scene's torus.
TUBE_TORUS = ((0.0, -3000.0, 0.0), (0.0, 0.0, 1.0), 3000.0, 2000.0)
HOLE_TORUS = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 50.0, 0.5)


def scene(n_water: float, n_torus: float, torus, outer: bool,
          filter_convention: str = "object") -> dict:
    """:func:`.render_camera_in_glass.scene` (glass index ``in_glass.INDICES[0][1]``) with a
    clear ``torus`` (centre, axis, R, r) of index ``n_torus``: holding the slabs and listed
    first where ``outer``, else inside the water slab and listed last. Every solid is
    nested in the ones listed before it, so the eye's medium is the innermost whatever
    a renderer's order of its media."""
    sc = in_glass.scene(n_water, in_glass.INDICES[0][1], filter_convention)
    centre, axis, big, small = torus
    sc["materials"]["torus"] = scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n_torus)
    ring = scenes.shape("torus", list(centre), list(axis), big, small, mat="torus")
    if outer:
        sc["objects"] = [ring, *sc["objects"]]
    else:
        sc["objects"].append(ring)
    return sc


def _tube_scene(n_water: float, n_torus: float, conv: str = "object") -> dict:
    return scene(n_water, n_torus, TUBE_TORUS, True, conv)


def _hole_scene(n_water: float, n_torus: float, conv: str = "object") -> dict:
    return scene(n_water, n_torus, HOLE_TORUS, False, conv)


def _design_guard() -> None:
    """The water slab (every point a camera ray reaches, however many times it reflects
    totally inside it) inside the tube torus; every camera ray off the hole torus."""
    d = in_glass.VIEW.rays(in_glass.W, in_glass.H).reshape(-1, 3)
    slope = float(np.max(np.abs(d[:, 1:]) / d[:, :1]))
    c, _, big, small = TUBE_TORUS
    (cx, _, _), (sx, sy, sz) = in_glass.WATER
    for x in (cx - sx / 2, cx + sx / 2):
        for y in (-sy / 2, sy / 2):
            rho = math.hypot(x - c[0], y - c[1])
            if math.hypot(rho - big, sz / 2) >= small:  # pragma: no cover - a design guard
                raise AssertionError("the water slab is not inside the tube torus")
    _, _, big, small = HOLE_TORUS
    if slope * small * math.sqrt(2.0) >= big - small:  # pragma: no cover - a design guard
        raise AssertionError("a camera ray meets the hole torus")


@check("render_torus_inside", "render", {"render"},
       "the eye inside a clear torus's tube (lit iff n_w·sin θ0 < n_t: the torus is the "
       "medium beyond the water) and at a clear torus's centre on its axis (lit iff "
       "n_w·sin θ0 < 1: the hole is outside the solid)")
def render_torus_inside(s: Subject) -> Outcome:
    _design_guard()
    tube = in_glass.judge_eye_in_medium(
        s, "torus_tube", _tube_scene, TUBE, lambda nw, nt: in_glass.margin(nw / nt),
        lambda nw, nt: f"tube: n_w = {nw:g}, n_t = {nt:g}")
    hole = in_glass.judge_eye_in_medium(
        s, "torus_hole", _hole_scene, HOLE, lambda nw, _: in_glass.margin(nw),
        lambda nw, nt: f"hole: n_w = {nw:g}, n_t = {nt:g}")
    return combine(tube, hole)
