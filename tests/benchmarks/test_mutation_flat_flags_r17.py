"""The shapes' shadow-culling class flags set False, argued equivalent in benchmarks/
mutation.py's VERDICTS: Disk, Rectangle, Plane ``convex``/``flat`` (ids 1356, 1357, 1547,
1548, 1518, 1519) and Box, Sphere, HalfCylinder ``convex`` (962, 1602, 1378).

The flags only decide which shadow rays skip a shape's roots: World._skip_own_points (a
convex shape's own points leaving outward, a flat one's either way), World._crossed_once
(closed convex solids that are not flat) and shapes.base.clear_separated (flats). False
skips fewer, and the skipped rays' roots find no crossing: an own point's shadow rays start
at the origin spawned to their side and go to that side, so every root is < 0. The scenes
here reach the line (own points kept in a mask by the mutant, counted) and render bit for
bit: the separated certificates' flat scenes (test_mutation_flat_separation_r17.py) and
flats seen and lit from behind (a down-facing tilted plane, disc and rectangle) under a
sampled sphere and a POV-Ray grid window, and glass and opaque solids (the convex ones:
their own points leaving outward, and the rays World._crossed_once marks as leaving once,
now traced) under lights outside and inside a glass ball, in both filter modes.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from benchmarks import mutation as M
from optics_checks import render_scenes, scenes
from optics_checks.checks import render_area_light as ra
from reference_tracer import world as W
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import parse_scene
from reference_tracer.shapes import box, disk, half_cylinder, plane, rectangle, sphere

_spec = importlib.util.spec_from_file_location(
    "_flat_separation_r17_for_flags",
    Path(__file__).resolve().parent / "test_mutation_flat_separation_r17.py")
r17 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r17)

#: id -> (class, flag) set False by the mutant.
FLAGS = {1356: (disk.Disk, "convex"), 1357: (disk.Disk, "flat"),
         1547: (rectangle.Rectangle, "convex"), 1548: (rectangle.Rectangle, "flat"),
         1518: (plane.Plane, "convex"), 1519: (plane.Plane, "flat"),
         962: (box.Box, "convex"), 1602: (sphere.Sphere, "convex"),
         1378: (half_cylinder.HalfCylinder, "convex")}
#: The closed convex solids: World._crossed_once reaches them too.
SOLIDS = (962, 1602, 1378)


def test_the_ids_are_the_flags_and_argued():
    by_id = {m.id: m for m in M.enumerate_mutants()}
    for mid, (cls, flag) in FLAGS.items():
        m = by_id[mid]
        assert (m.scope, m.before, m.after) == (cls.__name__, "True", "False"), mid
        line = Path(cls.__module__.replace(".", "/") + ".py").read_text().splitlines()[m.line - 1]
        assert line.strip() == f"{flag} = True", (mid, line)
        assert M.VERDICTS[m.key()][0] == "equivalent"


def _backlit() -> list:
    """Flats seen and lit from behind (and a tilted up-facing plane, whose own points'
    may_shadow numerators round to either sign), under a sampled sphere and a grid."""
    out = []
    rect = scenes.rectangle([-1.5, -1.5, 0.5], [3.0, 0.0, 0.0], [0.0, 3.0, 0.0], "floor")
    disc = scenes.shape("disk", [1.5, 0.5, 0.3], [0.0, 0.3, -1.0], 1.0, mat="floor")
    ball = scenes.shape("sphere", [0.0, 0.0, 1.0], 0.3, mat="floor")
    lights = (dict(ra.PANE_LIGHT, center=[0.5, 0.3, 5.0], radius=0.2),
              {"type": "window", "center": [0.5, 0.3, 5.0], "axis1": [1, 0, 0],
               "axis2": [0, 1, 0], "strategy": "grid", "grid": [3, 3],
               "color": [0.5, 0.5, 0.5]})
    for normal in ([0.02, 0.03, -1.0], [0.03, -0.02, 1.0]):
        pl = scenes.plane([0.0, 0.0, 0.1], normal, "floor")
        for light in lights:
            out.append(with_overrides(parse_scene(render_scenes.lit_plane_scene(
                ra.VIEW.table(), 16, 12, ra.FLOOR, [light],
                extra_objects=[pl, rect, disc, ball])), 16, 12))
    return out


def _solids() -> list:
    """Glass and opaque spheres, boxes and half-cylinders on the floor under a sampled
    sphere above, a small one inside the glass ball, and a grid window; both filter modes."""
    glass = {"color": [0.9, 0.8, 0.7], "ka": 0, "kd": 0.1, "ks": 0.2, "n": 20, "kt": 0.8,
             "ior": 1.5}
    objs = [scenes.shape("sphere", [0.0, 0.0, 0.6], 0.5, mat="glass"),
            scenes.shape("sphere", [1.4, 0.4, 0.4], 0.35, mat="floor"),
            scenes.box([-1.3, 0.3, 0.4], [0.6, 0.5, 0.8], "glass"),
            scenes.box([0.8, -1.2, 0.3], [0.5, 0.5, 0.6], "floor"),
            scenes.shape("half_cylinder", [-0.5, -1.0, 0.0], [-0.5, -1.0, 0.9], 0.4,
                         [0.3, 1.0, 0.0], mat="glass"),
            scenes.shape("half_cylinder", [1.0, 1.2, 0.0], [1.0, 1.2, 0.7], 0.3,
                         [1.0, 0.0, 0.0], mat="floor")]
    lights = (dict(ra.PANE_LIGHT, center=[0.5, 0.3, 4.0], radius=0.3),
              dict(ra.PANE_LIGHT, center=[0.0, 0.0, 0.6], radius=0.1),
              {"type": "window", "center": [0.5, 0.3, 4.0], "axis1": [1, 0, 0],
               "axis2": [0, 1, 0], "strategy": "grid", "grid": [3, 3],
               "color": [0.5, 0.5, 0.5]})
    out = []
    for light in lights:
        for mode in ("object", "surface"):
            data = render_scenes.lit_plane_scene(ra.VIEW.table(), 16, 12, ra.FLOOR, [light],
                                                 extra_objects=objs)
            data.setdefault("materials", {})["glass"] = glass
            data["shading"] = {"filter": mode}
            out.append(with_overrides(parse_scene(data), 16, 12))
    return out


@pytest.fixture(scope="module")
def flag_renders():
    scs = r17._flat_scenes() + _backlit() + _solids()
    return scs, [render(sc, workers=1)[0].tobytes() for sc in scs]


@pytest.mark.slow  # 21 small renders per mutant, ~1 CPU-s
@pytest.mark.parametrize("mid", sorted(FLAGS))
def test_a_flag_mutant_renders_the_flat_scenes_bit_for_bit(mid, flag_renders, monkeypatch):
    cls, flag = FLAGS[mid]
    real, real_crossed = W.World._skip_own_points, W.World._crossed_once
    kept, traced = [0], [0]

    def counted(self, masks, p, own, side):
        ref = [None if mk is None else mk.copy() for mk in masks]
        monkeypatch.setattr(cls, flag, True)
        real(self, ref, p, own, side)
        monkeypatch.setattr(cls, flag, False)
        real(self, masks, p, own, side)
        for a, b in zip(ref, masks, strict=True):
            if a is not None:
                assert not (a & ~b).any()  # a subset of the original's cull
                kept[0] += int((b & ~a).sum())

    def crossed(self, masks, p, centre, radius, own, side, in_bound):
        ref = [None if mk is None else mk.copy() for mk in masks]
        monkeypatch.setattr(cls, flag, True)
        c0 = real_crossed(self, ref, p, centre, radius, own, side, in_bound)
        monkeypatch.setattr(cls, flag, False)
        c1 = real_crossed(self, masks, p, centre, radius, own, side, in_bound)
        for a, b in zip(c0, c1, strict=True):
            if b is not None:
                assert a is not None and not (b & ~a).any()  # a subset of the original's
            if a is not None:
                traced[0] += int(a.sum()) - (0 if b is None else int(b.sum()))
        return c1

    monkeypatch.setattr(W.World, "_skip_own_points", counted)
    monkeypatch.setattr(W.World, "_crossed_once", crossed)
    monkeypatch.setattr(cls, flag, False)
    scs, want = flag_renders
    for sc, w in zip(scs, want, strict=True):
        assert render(sc, workers=1)[0].tobytes() == w, mid
    assert kept[0] > 0  # the scenes reach the line: own points' rays the original skips
    assert (traced[0] > 0) == (mid in SOLIDS)  # and rays it marks as leaving a solid once
