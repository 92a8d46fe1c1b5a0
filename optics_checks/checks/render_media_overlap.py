"""Overlapping, nested and touching transparent solids: the media stack's rules.

Three scenes of closed clear solids (``kt = 1``, ``kr = 0``, no local
shading, no Fresnel) and an emitting plane of radiance E; the rule is
docs/chapter-formulas.md §11's overlap rule (the relative index at a
face is n1/n2, n1 the index of the solid left, n2 the innermost solid still containing
the ray). Every face is parallel to x = 0, so only sin θ (θ from the x axis) changes, by
the factor n1/n2 at each face, and a face reflects totally iff the new sin θ exceeds 1.

In the overlap scene the eye, in air, looks along +x through slab B (index n_B, x ∈ [1, 3]) and
slab A (n_A, x ∈ [2, 4]), which overlap in x ∈ [2, 3], to an emitter at x = 6. The four
faces give sin θ0 · (1/n_B) · (n_B/n_A) · (n_B/n_A) · n_A at x = 1, 2, 3, 4 (at x = 3
the ray leaves B while still inside A: n1 = n_B, n2 = n_A): sin θ0/n_B, sin θ0/n_A,
sin θ0·n_B/n_A², sin θ0·n_B/n_A, so (n_A > 1) the last face is the first to reflect
totally: lit iff ``sin θ0 < n_A/n_B`` (exact).
A stack that removes the innermost solid instead of the one left (or keeps the one left)
sees n2 = n_B at x = 3 and lights everything. The overlap-in-C scene holds the same two
slabs inside a third, C (n_C, x ∈ [0.5, 5]), the emitter at x = 6: at x = 3 the ray
leaves B, the middle of three solids, and at x = 5 it leaves C into air, so it is lit iff
``sin θ0·n_B/n_A < 1`` (n_A, n_C > 1), the same n_A/n_B. A stack that moves the rows
above the solid left down from the wrong side (held-out mutant 362: row k takes row
k − 1) keeps a second C in place of A; the touching rule pushes A back, and after A the
ray leaves C still "in C": no refraction at x = 5, lit iff ``sin θ0·n_B/n_A <
min(n_A, n_C)`` (every pixel).

The nested scene has three slabs, C (n_C, x ∈ [1, 6]) ⊃ B (n_B, [2, 5]) ⊃ A (n_A, [3, 4]),
and the emitter at x = 8: n·sin θ is conserved, every ray is lit (a uniform image E). A
stack that empties the wrong row when it is full (three rows, three solids) loses C after
x = 5 and reflects totally at x = 6 from sin θ0 > 1/n_C.

The touching scene puts the eye inside A (n_A, x ∈ [−2, 2]), looking into B (n_B < n_A,
x ∈ [2, 9]) that touches it at x = 2, with the emitter x = 4 inside B. Leaving A the ray
steps straight into B: lit iff ``n_A sin θ0 < n_B``; a zero-width air gap (the touching
rule skipped) reflects totally from n_A sin θ0 > 1 instead.

The deep scene holds eleven clear slabs: eight nested ones, S1 ⊃ … ⊃ S7 (x ∈ [k, 31 −
k]) with S8 (x ∈ [8, 9]) inside S7; T1 (x ∈ [9, 10]) and T2 (x ∈ [9, 11]) in S7, both
touching S8's far face, of one index n_T; U (x ∈ [10.25, 10.75], n_U) inside T2; the
emitter is at x = 32 (16×16 pixels; the other scenes 48×48). A ray is inside eight
solids before x = 9, and leaving S8 it steps into T1 and T2 at once: nine; past T1, in
U: nine again. n·sin θ is conserved (every face's n1 is the index the ray was in), so
every ray is lit (a uniform image E). A stack of a fixed eight rows drops T2 (and steps
back into it leaving T1), then U: it does not refract entering U, leaves U from n_U into
n_T and reflects totally from sin θ0 > n_T²/n_U = 0.6; one that cannot grow past its
rows while stepping into two touching solids fails to render.

Rays that reflect totally end past ``max_depth`` on faces without local shading: 0.
Only pixels whose 8 neighbours' centres lie on their side of the boundary are judged (a
centre-sampling and an area-averaging renderer alike); pass: every judged pixel within
:func:`._imaging.pixel_tolerance` of E or 0. Skips where the adapter declares
``render_limits["fresnel_free_glass"]`` (as :mod:`.render_camera_in_glass`) or
``render_limits["overlapping_solids"]`` (POV-Ray, whose interior list follows other rules
where solids overlap or touch: it lights the whole overlap image, and the touching one as
through an air gap; it passes the nested scene).
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, render_all, require_render_model
from .render_camera_in_glass import judge_lit
from .render_image_output import scene_result

W = H = 48
#: Image side per scene: the deep scene (uniformly lit, 21 levels) needs fewer pixels.
SIDE = {"deep": 16}
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 84.0)
E = (0.5, 0.8, 0.6)
#: (n_A, n_B) of the overlap scene: lit iff sin θ0 < 0.6; in air at x = 3: < 0.4545
OVERLAP = (1.32, 2.2)
#: n_C of the overlap-in-C scene (the overlap's two slabs inside C): lit iff
#: sin θ0 < n_A/n_B = 0.6; leaving C without refraction: < n_A·min(n_A, n_C)/n_B = 0.792
OVERLAP_C = 1.5
#: (n_A, n_B, n_C) of the nested scene: always lit; in air after x = 5: sin θ0 < 1/n_C
NESTED = (2.4, 1.5, 1.8)
#: (n_A, n_B) of the touching scene: lit iff sin θ0 < 0.7; with an air gap: < 0.5
TOUCHING = (2.0, 1.4)
#: Indices of the deep scene's eight nested slabs S1 … S8, the two touching T1, T2 and U in
#: T2: always lit; a stack of 8 rows drops U and reflects totally from sin θ0 > n_T²/n_U = 0.6
DEEP_S = (1.3, 1.6, 1.4, 1.9, 1.5, 1.7, 2.0, 2.1)
DEEP_T, DEEP_U = 1.2, 2.4
#: Per scene: the slabs (material, index, centre x, width x; 1000 wide in y and z), the
#: emitter plane's x, ``max_depth`` (the camera ray plus one level per face crossed).
SCENES = {
    "overlap": ((("a", OVERLAP[0], 3.0, 2.0), ("b", OVERLAP[1], 2.0, 2.0)), 6.0, 5),
    "overlap_in_c": ((("a", OVERLAP[0], 3.0, 2.0), ("b", OVERLAP[1], 2.0, 2.0),
                      ("c", OVERLAP_C, 2.75, 4.5)), 6.0, 7),
    "nested": ((("a", NESTED[0], 3.5, 1.0), ("b", NESTED[1], 3.5, 3.0),
                ("c", NESTED[2], 3.5, 5.0)), 8.0, 7),
    "touching": ((("a", TOUCHING[0], 0.0, 4.0), ("b", TOUCHING[1], 5.5, 7.0)), 4.0, 5),
    # S1 ⊃ … ⊃ S7 (x ∈ [k, 31 − k]) and S8 ([8, 9]) in S7; T1 ([9, 10]) and T2 ([9, 11])
    # touch S8 at x = 9; U ([10.25, 10.75]) in T2; 20 faces
    "deep": (tuple((f"s{k}", n, 15.5 if k < 8 else 8.5, 31.0 - 2 * k if k < 8 else 1.0)
                   for k, n in enumerate(DEEP_S, start=1))
             + (("t1", DEEP_T, 9.5, 1.0), ("t2", DEEP_T, 10.0, 2.0),
                ("u", DEEP_U, 10.5, 0.5)), 32.0, 21),
}


def scene(name: str, filter_convention: str = "object") -> dict:
    """The slabs and the emitter of scene ``name`` ("overlap", "nested", "touching")."""
    slabs, emitter_x, depth = SCENES[name]
    mats = {m: scenes.material([1.0, 1.0, 1.0], kt=1.0, ior=n) for m, n, _, _ in slabs}
    objs = [scenes.box([x, 0.0, 0.0], [w, 1000.0, 1000.0], m) for m, _, x, w in slabs]
    return scenes.scene(
        VIEW.table(), scenes.image(SIDE.get(name, W), SIDE.get(name, H), max_depth=depth),
        {**mats, "emitter": scenes.material(list(E), ka=1.0)},
        [*objs, scenes.plane([emitter_x, 0.0, 0.0], [-1.0, 0.0, 0.0], "emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])], filter_convention)


def critical_sin(name: str) -> float:
    """sin θ0 below which a camera ray reaches the emitter (docs/chapter-formulas.md §11):
    n_A/n_B through the overlap (alone or inside C); 1 through nested slabs (n·sin θ
    conserved); n_B/n_A from inside A into the touching B."""
    return {"overlap": OVERLAP[0] / OVERLAP[1],
            "overlap_in_c": OVERLAP[0] / OVERLAP[1], "nested": 1.0,
            "touching": TOUCHING[1] / TOUCHING[0], "deep": 1.0}[name]


def margin(name: str) -> np.ndarray:
    """``critical sin − sin θ0`` (H, W) at the pixel centres (> 0: lit)."""
    d = VIEW.rays(SIDE.get(name, W), SIDE.get(name, H))
    if np.any(np.abs(d[..., 1:]) >= d[..., :1]):  # pragma: no cover - a design guard
        raise AssertionError("a camera ray meets a side face first")
    return critical_sin(name) - np.sqrt(np.maximum(0.0, 1.0 - d[..., 0] ** 2))


@check("render_media_overlap", "render", {"render"},
       "overlapping clear slabs: leaving a solid takes n1 from the solid left "
       "and n2 from the innermost solid still around the ray (lit iff sin θ0 < n_A/n_B); "
       "three nested slabs: leaving two keeps the ray in the third (always lit); leaving a "
       "slab straight into a touching one adds no air gap (lit iff n_A sin θ0 < n_B); "
       "inside eight slabs, leaving one into two touching ones: nine media (always lit)")
def render_media_overlap(s: Subject) -> Outcome:
    require_render_model(s, "fresnel_free_glass", "overlapping_solids")
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    names = tuple(SCENES)
    imgs = render_all(s, {f"media_{n}": scene(n, conv) for n in names})
    parts, notes, per_scene = [], [], []
    for n in names:
        part, note = judge_lit(s, f"render_media_overlap_{n}", imgs[f"media_{n}"], margin(n), E, n)
        parts.append(part)
        per_scene.append(scene_result(f"media_{n}", part))
        notes.append(f"{note} (critical sin {critical_sin(n):.4g})")
    out = combine(*parts, notes=notes)
    out.scenes = per_scene
    return out
