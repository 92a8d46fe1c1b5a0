"""The flat certificates' mutants (Disk/Rectangle.separated, ids 1988–2011; docs/architecture.md
"Flat shapes behind their plane"): those argued equivalent in benchmarks/mutation.py's
VERDICTS cull a subset of the hits the original culls, and render the flat scenes bit for
bit; those that cull wrongly fail render_area_light's flat-occluder scene.

A certificate that culls fewer hits costs shadow rays only: the culling is exact for the
roots as computed, so where the original culls, the shape's roots put no crossing in
(0, t_max) and testing them changes no transmittance. The renders here are the scenes that
reach the line: tests/reference_tracer/test_flat_separation.py's flat scene under its four
lights (sampled sphere, low sphere, POV-Ray grid window, tube) and both filter modes, and
render_area_light's pane and flat-occluder scenes; each mutant's ``separated`` is put in
place of the class's for the render (the mutated module's own function, mutation_sizes._module).
"""

from __future__ import annotations

import importlib.util
import tomllib
from pathlib import Path

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks import render_scenes, run_checks, scenes
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_area_light as ra
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import parse_scene
from reference_tracer.shapes import disk, rectangle

_spec = importlib.util.spec_from_file_location(
    "_flat_separation_for_r17",
    Path(__file__).resolve().parents[1] / "reference_tracer" / "test_flat_separation.py")
fs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fs)

#: Argued equivalent (VERDICTS): the certificate culls a subset.
FEWER = (1989, 1992, 1993, 1994, 1998, 2001, 2004, 2005, 2010, 2011)
#: Cull hits the original does not, wrongly somewhere: render_area_light kills them.
WRONG = (1988, 1990, 1991, 1995, 1996, 1997, 1999, 2000, 2002, 2003, 2006, 2007, 2008, 2009)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _cls(m):
    return disk.Disk if m.file == "shapes/disk.py" else rectangle.Rectangle


def _mutated(m):
    mod = S._module(m, f"flat_r17_{m.id}", "reference_tracer.shapes")
    return getattr(mod, _cls(m).__name__).separated


def test_the_sets_are_the_24_points_of_the_two_certificates(by_id):
    got = {i for i, m in by_id.items() if m.scope in ("Disk.separated", "Rectangle.separated")}
    assert got == set(FEWER) | set(WRONG) and not set(FEWER) & set(WRONG)
    for i in FEWER:
        assert M.VERDICTS[by_id[i].key()][0] == "equivalent"
    assert not any(by_id[i].key() in M.VERDICTS for i in WRONG)


def _inputs(rng, shape, n=4000):
    """Origins and hit points aimed at the certificate's cases: origins exactly in the
    plane (h = 0), on either side, and lights beyond, across and behind the plane."""
    c, nrm = (shape.centre, shape.n) if isinstance(shape, disk.Disk) else (shape.corner, shape.n)
    p = c + rng.normal(size=(3, n)) * 2.0
    o = p + rng.normal(size=(3, n)) * 1e-3
    k = n // 4
    o[:, :k] -= (nrm.T @ (o[:, :k] - c)) * nrm  # in the plane
    o[:, :k][:, np.abs((nrm.T @ (o[:, :k] - c))[0]) > 0] = c  # exactly, where rounding left it
    lights = [(c + 3.0 * s * nrm, r) for s in (1.0, -1.0, 0.2) for r in (0.0, 0.5, 4.0)]
    return o, p, lights


@pytest.mark.parametrize("mid", FEWER)
def test_a_fewer_culls_mutant_culls_a_subset(mid, by_id):
    m = by_id[mid]
    real, mut = _cls(m).separated, _mutated(m)
    rng = np.random.default_rng(mid)
    less = 0
    for _ in range(6):
        if _cls(m) is disk.Disk:
            shape = disk.Disk(rng.normal(size=3), rng.normal(size=3), 1.5)
        else:
            shape = rectangle.Rectangle(rng.normal(size=3), rng.normal(size=3), rng.normal(size=3))
        o, p, lights = _inputs(rng, shape)
        for centre, radius in lights:
            a, b = real(shape, o, p, centre, radius), mut(shape, o, p, centre, radius)
            assert not (b & ~a).any(), mid  # never a hit the original keeps
            less += int((a & ~b).sum())
    assert less > 0  # and the inputs do reach the difference


def _flat_scenes() -> list:
    out = []
    for light in sorted(fs.LIGHTS):
        for mode in ("object", "surface"):
            data = tomllib.loads(fs.FLAT_SCENE)
            data["lights"].append(fs.LIGHTS[light])
            data["shading"] = {"filter": mode}
            out.append(with_overrides(parse_scene(data), 24, 16))
    out.append(parse_scene(ra.flat_scene()))
    out.append(parse_scene(ra.light_scenes(None)["area_pane"]))
    # hits less than a unit above a down-facing rectangle and a down-facing disc, lit from
    # above (numerators in (0, 1): what 2011 and 1994 no longer cull)
    rect = scenes.rectangle([-1.5, -1.5, 0.5], [0.0, 3.0, 0.0], [3.0, 0.0, 0.0], "floor")
    disc = scenes.shape("disk", [2.0, 0.0, 0.5], [0.0, 0.0, -1.0], 1.0, mat="floor")
    balls = [scenes.shape("sphere", [x, 0.0, 1.0], 0.3, mat="floor") for x in (0.0, 2.0)]
    light = dict(ra.PANE_LIGHT, center=[0.5, 0.3, 5.0], radius=0.2)
    out.append(with_overrides(parse_scene(render_scenes.lit_plane_scene(
        ra.VIEW.table(), 16, 12, ra.FLOOR, [light], extra_objects=[rect, disc, *balls])),
        16, 12))
    return out


@pytest.fixture(scope="module")
def flat_renders():
    scenes = _flat_scenes()
    return scenes, [render(sc, workers=1)[0].tobytes() for sc in scenes]


@pytest.mark.slow  # ten renders per mutant, ~1 CPU-s
@pytest.mark.parametrize("mid", FEWER)
def test_a_fewer_culls_mutant_renders_the_flat_scenes_bit_for_bit(mid, by_id, flat_renders,
                                                                   monkeypatch):
    m = by_id[mid]
    cls, real, mut = _cls(m), _cls(m).separated, _mutated(m)
    calls, fewer = [0], [0]

    def counted(shape, o, p, centre, radius):
        a, b = real(shape, o, p, centre, radius), mut(shape, o, p, centre, radius)
        calls[0] += a.size
        fewer[0] += int((a & ~b).sum())
        return b

    monkeypatch.setattr(cls, "separated", counted)
    scenes, want = flat_renders
    for sc, w in zip(scenes, want, strict=True):
        assert render(sc, workers=1)[0].tobytes() == w, (mid, m.key())
    assert calls[0] > 0  # the scenes reach the line
    # the scenes reach the difference, except an origin exactly in the plane (h = 0, a
    # zero-width set no spawned origin lands on: 1993, 1998, 2005, 2010)
    assert (fewer[0] > 0) == (mid not in (1993, 1998, 2005, 2010)), fewer[0]


@pytest.mark.slow  # one render_area_light run per mutant, ~2 CPU-s
@pytest.mark.parametrize("mid", (1988, 1990, 1991, 1995, 1996, 1997, 1999, 2000, 2003, 2008,
                                 2009))
def test_a_wrong_culls_mutant_loses_a_flat_shadow(mid, by_id, monkeypatch):
    """The eleven that survived the tenth stop's run: the flat-occluder scene fails."""
    m = by_id[mid]
    monkeypatch.setattr(_cls(m), "separated", _mutated(m))
    (r,) = run_checks(ReferenceAdapter(), ["render_area_light"])
    assert r.status == "failed" and "four flat occluders" in r.message, r.message
