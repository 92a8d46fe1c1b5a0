"""A torus's outline seen from its axis, the axis written with a length other than 1.

An emitting torus (``ka = 1``, colour E, under an ambient light of 1 and nothing else: its
every point is ``ka·C·A`` = E, docs/chapter-formulas.md §3; the background is black) is
seen by a camera on its axis at distance D from its centre, looking at the centre. Every
camera ray starts on the axis, so it lies in one meridian plane (a plane containing the
axis), where the torus's section is two circles of radius r centred R from the axis on
either side of it. Let θ be the ray's angle from the direction toward the centre
(``cos θ = −d·â``, ``sin θ = |d − (d·â)â|`` for the unit axis â pointing from the centre
to the eye, d the ray's unit direction, :meth:`._imaging.View.rays`). In the meridian
plane, with ρ the signed distance from the axis on the ray's side and z the height above
the centre, the ray is ``(ρ, z) = (t sin θ, D − t cos θ)``, whose distance to the near
circle's centre (R, 0) is ``|D sin θ − R cos θ|``:

    lit iff ``|D sin θ − R cos θ| ≤ r``   (exact),

the ray then meeting the near circle twice at t > 0 (the eye is outside it,
``D² + R² > r²``, and ``R sin θ + D cos θ > 0`` for θ < 90°). The far circle (−R, 0) is
``D sin θ + R cos θ`` from the ray's whole line, more than r for every θ in the view (the
design guard checks every pixel), so it is never hit. The image is a lit annulus on
black. Only pixels whose whole footprint lies on one side of the predicted boundary
(every 8-neighbour's centre on the same side) are judged
(:func:`.render_camera_in_glass.judge_lit`), each within the pixel tolerance of E or 0.

The axis is written with length 3 (scene ``torus_outline_z``: axis (0, 0, 3), R = 1,
r = 0.4, D = 3, the annulus from 11.2° to 25.7° off the view axis) and 2 (scene
``torus_outline_x``: centre (1, 2, 3), axis (−2, 0, 0), R = 1.5, r = 0.5, D = 4: 13.8°
to 27.3°), both inside the image's 30° half-width. A torus's axis is a direction
(docs/scene-format.md, the objects table: the shape normalises it), and both normalise
exactly, to (0, 0, 1) and (−1, 0, 0): the prediction is the unit axis's. A renderer or
exporter that uses the axis's length changes the torus: taken as written, its tube is
|a| times thinner along the axis; POV-Ray's exporter writing ``a·|a|`` for ``a/|a|`` in
its matrix (function-level mutant 1647) stretches the ring into an ellipse |a|² long
along u × â and the tube |a|² thick along the axis. Either moves the outline by many
pixels.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import render_camera_in_glass as in_glass
from ._imaging import View, render_all
from .render_image_output import scene_result

W = H = 48
FOV = 60.0
#: The torus's radiance (its ka·C·A, ambient A = 1).
E = in_glass.E


#: name: (centre, axis as written, R, r, D, camera up)
SCENES = {
    "torus_outline_z": ((0.0, 0.0, 0.0), (0.0, 0.0, 3.0), 1.0, 0.4, 3.0, (0.0, 1.0, 0.0)),
    "torus_outline_x": ((1.0, 2.0, 3.0), (-2.0, 0.0, 0.0), 1.5, 0.5, 4.0, (0.0, 0.0, 1.0)),
}


def view(name: str) -> View:
    """The camera of scene ``name``: on the axis, ``D`` from the centre, looking at it."""
    centre, axis, _, _, distance, up = SCENES[name]
    a = np.asarray(axis, dtype=np.float64)
    eye = np.asarray(centre, dtype=np.float64) + distance * a / np.linalg.norm(a)
    return View(tuple(eye.tolist()), tuple(centre), up, FOV)


def scene(name: str) -> dict:
    """The emitting torus of :data:`SCENES` ``[name]`` seen from its axis, on black."""
    centre, axis, big, small, _, _ = SCENES[name]
    return scenes.scene(
        view(name).table(), scenes.image(W, H),
        {"emitter": scenes.material(list(E), ka=1.0)},
        [scenes.shape("torus", list(centre), list(axis), big, small, mat="emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])])


def angles(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(sin θ, cos θ) (H, W) of each pixel's ray, θ its angle from the direction toward the
    torus's centre."""
    centre, axis, _, _, _, _ = SCENES[name]
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    d = view(name).rays(W, H)
    along = d @ a
    return np.linalg.norm(d - along[..., None] * a, axis=-1), -along


def margin(name: str) -> np.ndarray:
    """``r − |D sin θ − R cos θ|`` (H, W): > 0 where the ray meets the near circle (lit)."""
    _, _, big, small, distance, _ = SCENES[name]
    sin, cos = angles(name)
    return small - np.abs(distance * sin - big * cos)


def far_margin(name: str) -> np.ndarray:
    """``D sin θ + R cos θ − r`` (H, W): > 0 where the ray's line misses the far circle."""
    _, _, big, small, distance, _ = SCENES[name]
    sin, cos = angles(name)
    return distance * sin + big * cos - small


def _design_guard() -> None:
    """The eye outside the tube, every ray off the far circle, the annulus inside the view
    (no lit pixel on the image's border)."""
    for name, (_, _, big, small, distance, _) in SCENES.items():
        if not (math.hypot(distance, big) > small and np.all(far_margin(name) > 0.0)):
            raise AssertionError(f"{name}: a ray may meet the far circle")  # pragma: no cover
        m = margin(name)
        border = np.concatenate((m[0], m[-1], m[:, 0], m[:, -1]))
        if np.any(border > 0.0) or not np.any(m > 0.0):  # pragma: no cover - a design guard
            raise AssertionError(f"{name}: the annulus is not inside the view")


@check("render_torus_outline", "render", {"render"},
       "an emitting torus seen from its axis, the axis written 3 and 2 long: a ray at θ "
       "from the centre's direction is lit iff |D sin θ − R cos θ| ≤ r (an annulus), so "
       "the axis is normalised (its length changes no outline)")
def render_torus_outline(s: Subject) -> Outcome:
    _design_guard()
    imgs = render_all(s, {name: scene(name) for name in SCENES})
    parts, notes, per_scene = [], [], []
    for name, (_, axis, _, _, _, _) in SCENES.items():
        label = f"axis {tuple(axis)}"
        part, note = in_glass.judge_lit(s, f"render_{name}", imgs[name], margin(name), E,
                                        label)
        parts.append(part)
        notes.append(note)
        per_scene.append(scene_result(name, part))
    out = combine(*parts, notes=notes)
    out.scenes = per_scene
    return out
