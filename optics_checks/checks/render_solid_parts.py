"""Parts of solids that no other render check shows: a capped cylinder's caps, and a plane as
the half-space medium holding the eye.

* ``render_cylinder_caps`` — the floor of :mod:`.render_falloff` (a matte surface z = 0 under
  an attenuated point light, seen straight from above) made of a capped cylinder's **top
  cap** (axis +z, the cap at z = 0) and, in a second scene, of another cylinder's **base
  cap** (axis −z, base at z = 0). The radius (5) covers the whole view, so every pixel sees
  the cap, whose normal is the axis (+z, unit); in a third scene the floor is a
  **half-cylinder's flat face** (axis x along z = 0, radius 5, flat normal +z: the solid
  half z ≤ 0), whose normal is the flat normal. Every pixel must equal the floor's closed
  form ``kd·P·C·A(d)·cos θ + ka·P·ambient`` (docs/chapter-formulas.md §3, §6), within the
  same per-pixel tolerance: a cap or flat-face normal that is not unit, or points the
  wrong way (the flat face shaded with the curved wall's normal), scales or blackens the
  diffuse term. An implementation without the half-cylinder (POV-Ray's exporter) is
  judged on the caps, the flat face noted as skipped.
* ``render_plane_medium`` — the eye inside a clear "water" that is a **plane's solid side**
  (``n̂·p < offset``, x < 3), looking along +x through a clear glass slab x ∈ [1, 2] in it
  and out of the plane toward an emitter: the scene of :mod:`.render_camera_in_glass`
  with its water box replaced by the half-space. The faces are parallel, so the same
  closed form holds: lit iff ``d_x > √(1 − 1/n_w²)`` (Snell, docs/chapter-formulas.md §11).
  A renderer that does not treat the plane as a solid starts the camera rays in air and
  lights the whole image. The plane's normal is written (2, 0, 0): one that takes the
  normal's length into the offset moves the face beyond the emitter and lights it too.
  Two more scenes make the water a **half-cylinder's solid half**
  (:data:`WATER_HALF_CYLINDER`: axis along z through (3, 0, ·), radius 1000, flat face
  x = 3 with flat normal +x, so the solid half x ≤ 3 holds the eye and the glass slab): every
  camera ray leaves the water through the flat face (it is within 3 + 3 of the axis there,
  and the curved wall is 1000 away), so the prediction is the same. A half-cylinder not
  taken for a solid (function-level mutant 1377, ``HalfCylinder.closed`` false) starts the
  camera rays in air, as above. An implementation without the half-cylinder (POV-Ray's
  exporter, Mitsuba's translation) is judged on the plane, the half-cylinder noted as skipped.
  One more (``cylinder_medium_n2``, since the sixteenth stop) makes the water a **capped
  cylinder** (:data:`WATER_CYLINDER`: axis +x from x = −0.5 to its top cap x = 3, radius
  1000) with the eye 0.5 above its base: every camera ray leaves through the top cap, the
  same prediction. An inside test blind to the solid's lowest unit of height (function-
  level mutant 1350, ``z > 1`` for ``z > 0``) starts the camera rays in air.

Skips as the checks they borrow from: where the adapter declares
``render_limits["fresnel_free_glass"]`` (the plane medium).
"""

from __future__ import annotations

from .. import scenes
from ..protocol import SkipCheck, Subject
from ..registry import check
from ..results import Outcome, combine
from . import render_camera_in_glass as in_glass
from . import render_falloff as falloff
from ._imaging import (
    PIXEL_TOLERANCE_NOTE,
    judge_pixels,
    render_all,
)

#: The floor's attenuation (render_falloff's quadratic scene: POV-Ray's ``fade`` expresses it).
ATTENUATION = falloff.ATTENUATIONS["quadratic"]
#: Cap radius: the view's footprint on z = 0 is 5.6 × 4.2 wide, so the cap fills it.
CAP_RADIUS = 5.0
#: (base, top) of each cylinder: the top cap at z = 0 (axis +z), the base cap at z = 0 (axis −z).
CYLINDERS = {"top": ([0.0, 0.0, -1.0], [0.0, 0.0, 0.0]),
             "base": ([0.0, 0.0, 0.0], [0.0, 0.0, -1.0])}
#: The half-cylinder whose flat face is the floor z = 0 (its solid half z ≤ 0 under it).
HALF_CYLINDER = {"base": [-CAP_RADIUS, 0.0, 0.0], "top": [CAP_RADIUS, 0.0, 0.0],
                 "radius": CAP_RADIUS, "flat_normal": [0.0, 0.0, 1.0]}
#: The water's bounding plane: solid side x < 3 (the face of render_camera_in_glass's box).
#: Its normal is written 2 long: a plane's normal is a direction (docs/scene-format.md), and
#: a renderer or SDL exporter that takes its length into the offset (n·p = 6, or
#: |n|²·(n̂·p) = 12, for n̂·p = 3) moves the face beyond the emitter x = 5: no total
#: reflection there, every pixel lit. Normalised, it is the unit normal exactly.
WATER_PLANE = ([3.0, 0.0, 0.0], [2.0, 0.0, 0.0])
#: The same water as a half-cylinder: its flat face is WATER_PLANE's plane x = 3 (flat normal
#: +x, the solid half x ≤ 3), its axis along z through (3, 0, ·), its curved wall 1000 away.
WATER_HALF_CYLINDER = {"base": [3.0, 0.0, -1000.0], "top": [3.0, 0.0, 1000.0],
                       "radius": 1000.0, "flat_normal": [1.0, 0.0, 0.0]}
#: The same water as a capped cylinder along x: its top cap is the face x = 3, its base cap
#: x = −0.5 behind the eye (camera rays go +x), its wall 1000 away. The eye is 0.5 above the
#: base along the axis: an inside test that counts only the solid's upper part (z > 1 for
#: z > 0, function-level mutant 1350) puts it in air.
WATER_CYLINDER = ([-0.5, 0.0, 0.0], [3.0, 0.0, 0.0], 1000.0)


def cap_scene(cap: str) -> dict:
    """render_falloff's quadratic scene with the floor plane replaced by cylinder ``cap``."""
    sc = falloff.scene(ATTENUATION)
    base, top = CYLINDERS[cap]
    return {**sc, "objects": [scenes.shape("cylinder", base, top, CAP_RADIUS, mat="floor")]}


def flat_face_scene() -> dict:
    """render_falloff's quadratic scene with the floor plane replaced by the flat face of
    :data:`HALF_CYLINDER`."""
    sc = falloff.scene(ATTENUATION)
    return {**sc, "objects": [scenes.shape("half_cylinder", mat="floor", **HALF_CYLINDER)]}


def plane_medium_scene(n_water: float, n_glass: float, filter_convention: str = "object"
                       ) -> dict:
    """render_camera_in_glass's scene with the water box replaced by the half-space x < 3."""
    sc = in_glass.scene(n_water, n_glass, filter_convention)
    water = scenes.plane(*WATER_PLANE, "water")
    return {**sc, "objects": [water, *sc["objects"][1:]]}


def half_cylinder_medium_scene(n_water: float, n_glass: float,
                               filter_convention: str = "object") -> dict:
    """render_camera_in_glass's scene with the water box replaced by the solid half of
    :data:`WATER_HALF_CYLINDER`."""
    sc = in_glass.scene(n_water, n_glass, filter_convention)
    water = scenes.shape("half_cylinder", mat="water", **WATER_HALF_CYLINDER)
    return {**sc, "objects": [water, *sc["objects"][1:]]}


def cylinder_medium_scene(n_water: float, n_glass: float,
                          filter_convention: str = "object") -> dict:
    """render_camera_in_glass's scene with the water box replaced by the capped cylinder
    :data:`WATER_CYLINDER`."""
    sc = in_glass.scene(n_water, n_glass, filter_convention)
    water = scenes.shape("cylinder", *map(list, WATER_CYLINDER[:2]), WATER_CYLINDER[2],
                         mat="water")
    return {**sc, "objects": [water, *sc["objects"][1:]]}


@check("render_cylinder_caps", "render", {"render"},
       "the matte floor of render_inverse_square_cosine made of a capped cylinder's top cap "
       "(axis +z), of another's base cap (axis −z) and of a half-cylinder's flat face: "
       "every pixel equals kd·P·C·A(d)·cos θ + ambient, so each cap's normal is the unit "
       "axis and the flat face's the unit flat normal")
def render_cylinder_caps(s: Subject) -> Outcome:
    imgs = render_all(s, {f"cylinder_{c}_cap": cap_scene(c) for c in CYLINDERS})
    pred = falloff.predicted(ATTENUATION)
    parts = [judge_pixels(s, f"render_cylinder_{cap}_cap", imgs[f"cylinder_{cap}_cap"], pred,
                          f"|v − kd·P·C·A(d)·cos θ − ambient| ({cap} cap)")
             for cap in CYLINDERS]
    notes = []
    try:
        flat = render_all(s, {"half_cylinder_flat_face": flat_face_scene()})
    except SkipCheck as exc:  # e.g. POV-Ray: no half-cylinder export
        notes.append(f"half-cylinder flat face skipped: {exc}")
    else:
        parts.append(judge_pixels(s, "render_half_cylinder_flat_face",
                                  flat["half_cylinder_flat_face"], pred,
                                  "|v − kd·P·C·A(d)·cos θ − ambient| (half-cylinder flat face)"))
    out = combine(*parts, notes=notes)
    out.message += PIXEL_TOLERANCE_NOTE
    return out


@check("render_plane_medium", "render", {"render"},
       "the eye inside a clear half-space (a plane's solid side), a clear capped cylinder "
       "near its base, and a clear half-cylinder's solid half, looking through a glass slab "
       "in it: lit iff "
       "d_x > √(1 − 1/n_w²), else totally reflected (black): a plane, a cylinder and a "
       "half-cylinder are solids whose medium holds the camera")
def render_plane_medium(s: Subject) -> Outcome:
    plane = in_glass.judge_eye_in_medium(s, "plane_medium", plane_medium_scene)
    cyl = in_glass.judge_eye_in_medium(s, "cylinder_medium", cylinder_medium_scene,
                                       in_glass.OFFSET_PAIRS)
    plane = combine(plane, cyl)
    try:
        half = in_glass.judge_eye_in_medium(s, "half_cylinder_medium",
                                            half_cylinder_medium_scene)
    except SkipCheck as exc:  # e.g. POV-Ray and Mitsuba: no half-cylinder
        return combine(plane, notes=[f"half-cylinder medium skipped: {exc}"])
    return combine(plane, half)
