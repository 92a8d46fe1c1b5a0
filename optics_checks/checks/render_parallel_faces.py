"""Every solid with two parallel flat faces works as :mod:`.render_camera_in_glass`'s glass
slab: each flat face is oriented outward, so a ray entering through one face and leaving
through the other refracts from the right medium at both.

The scene is :mod:`.render_camera_in_glass`'s (the eye inside a clear water slab of index
n_w, faces x = −2 and x = 3, an emitting plane x = 5 of radiance E) with its glass box
(x ∈ [1, 2]) replaced by another clear solid of index n_g whose flat faces are the planes
x = 1 and x = 2 and whose curved side lies outside every camera ray (the camera's lateral
reach is under 1.9 at x = 2):

* a capped cylinder, axis x through the eye's line, radius 100 (its two caps);
* a half-cylinder, axis x along z = −60, radius 100, flat face facing −z (its two caps:
  the solid half z ≥ −60 holds the view).

The faces are parallel, so n·sin θ0 is conserved (Snell, docs/chapter-formulas.md §11):
entering the glass and leaving it never reflect totally, and the image is the water's
disc, lit iff ``d_x > √(1 − 1/n_w²)`` (exact), whatever the solid. A cap whose normal
points into the solid makes the entering ray "leave" a solid it is not in (the ray
refracts as from glass into water, and the glass is never pushed on its medium stack): a
different disc, or the whole image lit or dark. Pass: every judged pixel within the pixel
tolerance of E or 0 (:func:`.render_camera_in_glass.judge_eye_in_medium`), for
(n_w, n_g) = (2, 2.5) and (1.6, 1.9). Skips where the adapter declares
``render_limits["fresnel_free_glass"]``.
"""

from __future__ import annotations

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import render_camera_in_glass as in_glass

#: The solids standing in for the glass box: (label, shape kind, fields).
SOLIDS = (
    ("cylinder", "cylinder", {"base": [1.0, 0.0, 0.0], "top": [2.0, 0.0, 0.0],
                              "radius": 100.0, "capped": True}),
    ("half_cylinder", "half_cylinder", {"base": [1.0, 0.0, -60.0], "top": [2.0, 0.0, -60.0],
                                        "radius": 100.0, "flat_normal": [0.0, 0.0, -1.0]}),
)


def scene(label: str, n_water: float, n_glass: float, filter_convention: str = "object"
          ) -> dict:
    """:func:`.render_camera_in_glass.scene` with the glass box replaced by the solid
    ``label`` of :data:`SOLIDS`."""
    sc = in_glass.scene(n_water, n_glass, filter_convention)
    (kind, fields), = [(k, f) for name, k, f in SOLIDS if name == label]
    glass = [i for i, o in enumerate(sc["objects"]) if o["material"] == "glass"]
    sc["objects"][glass[0]] = scenes.shape(kind, mat="glass", **fields)
    return sc


@check("render_parallel_faces", "render", {"render"},
       "the eye in water looking through a clear capped cylinder and a clear half-cylinder "
       "whose two caps are the faces x = 1, 2: lit iff d_x > √(1 − 1/n_w²) (the water's "
       "disc), whatever the solid: each flat face is oriented outward")
def render_parallel_faces(s: Subject) -> Outcome:
    parts = []
    for label, _, _ in SOLIDS:
        parts.append(in_glass.judge_eye_in_medium(
            s, f"faces_{label}", lambda nw, ng, conv, lb=label: scene(lb, nw, ng, conv),
            label=lambda nw, ng, lb=label: f"{lb}: n_w = {nw:g}, n_g = {ng:g}"))
    return combine(*parts)
