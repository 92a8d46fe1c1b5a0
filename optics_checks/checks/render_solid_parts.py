"""Parts of solids that no other render check shows: a capped cylinder's caps, and a plane as
the half-space medium holding the eye.

* ``render_cylinder_caps`` — the floor of :mod:`.render_falloff` (a matte surface z = 0 under
  an attenuated point light, seen straight from above) made of a capped cylinder's **top
  cap** (axis +z, the cap at z = 0) and, in a second scene, of another cylinder's **base
  cap** (axis −z, base at z = 0). The radius (5) covers the whole view, so every pixel sees
  the cap, whose normal is the axis (+z, unit). Every pixel must equal the floor's closed
  form ``kd·P·C·A(d)·cos θ + ka·P·ambient`` (docs/chapter-formulas.md §3, §6), within the
  same per-pixel tolerance: a cap normal that is not unit, or points the wrong way, scales
  or blackens the diffuse term.
* ``render_plane_medium`` — the eye inside a clear "water" that is a **plane's solid side**
  (``n̂·p < offset``, x < 3), looking along +x through a clear glass slab x ∈ [1, 2] in it
  and out of the plane toward an emitter: the scene of :mod:`.render_camera_in_glass`
  with its water box replaced by the half-space. The faces are parallel, so the same
  closed form holds: lit iff ``d_x > √(1 − 1/n_w²)`` (Snell, docs/chapter-formulas.md §11).
  A renderer that does not treat the plane as a solid starts the camera rays in air and
  lights the whole image.

Skips as the checks they borrow from: where the adapter declares
``render_limits["fresnel_free_glass"]`` (the plane medium).
"""

from __future__ import annotations

from .. import scenes
from ..protocol import Subject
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
#: The water's bounding plane: solid side x < 3 (the face of render_camera_in_glass's box).
WATER_PLANE = ([3.0, 0.0, 0.0], [1.0, 0.0, 0.0])


def cap_scene(cap: str) -> dict:
    """render_falloff's quadratic scene with the floor plane replaced by cylinder ``cap``."""
    sc = falloff.scene(ATTENUATION)
    base, top = CYLINDERS[cap]
    return {**sc, "objects": [scenes.shape("cylinder", base, top, CAP_RADIUS, mat="floor")]}


def plane_medium_scene(n_water: float, n_glass: float, filter_convention: str = "object"
                       ) -> dict:
    """render_camera_in_glass's scene with the water box replaced by the half-space x < 3."""
    sc = in_glass.scene(n_water, n_glass, filter_convention)
    water = scenes.plane(*WATER_PLANE, "water")
    return {**sc, "objects": [water, *sc["objects"][1:]]}


@check("render_cylinder_caps", "render", {"render"},
       "the matte floor of render_inverse_square_cosine made of a capped cylinder's top cap "
       "(axis +z) and of another's base cap (axis −z): every pixel equals "
       "kd·P·C·A(d)·cos θ + ambient, so each cap's normal is the unit axis")
def render_cylinder_caps(s: Subject) -> Outcome:
    imgs = render_all(s, {f"cylinder_{c}_cap": cap_scene(c) for c in CYLINDERS})
    pred = falloff.predicted(ATTENUATION)
    parts = [judge_pixels(s, f"render_cylinder_{cap}_cap", imgs[f"cylinder_{cap}_cap"], pred,
                          f"|v − kd·P·C·A(d)·cos θ − ambient| ({cap} cap)")
             for cap in CYLINDERS]
    out = combine(*parts)
    out.message += PIXEL_TOLERANCE_NOTE
    return out


@check("render_plane_medium", "render", {"render"},
       "the eye inside a clear half-space (a plane's solid side), looking through a glass "
       "slab in it: lit iff d_x > √(1 − 1/n_w²), else totally reflected (black): a plane "
       "is a solid whose medium holds the camera")
def render_plane_medium(s: Subject) -> Outcome:
    return in_glass.judge_eye_in_medium(s, "plane_medium", plane_medium_scene)
