"""The readings of the held-out 40 (161st-200th) survivors argued equivalent, accuracy-only
or validation in docs/render-checks.md ("Rule coverage"), tested as the fourth round's are
(test_mutation_render_equivalences_r4.py, whose helpers this reuses): the mutant written
into a copy of ``reference_tracer`` renders the scenes that reach its line bit for bit, or
the sources with annotations stripped are equal."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from benchmarks import mutation, mutation_render
from optics_checks import scenes
from optics_checks.checks import render_spot as sp

_spec = importlib.util.spec_from_file_location(
    "_equivalences_r4", Path(__file__).with_name("test_mutation_render_equivalences_r4.py"))
r4 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r4)
PACKAGE = mutation_render.PACKAGE
written = r4.written  # the module fixture: a tracer copy, the scenes, their digests

#: Mutant key -> the scenes (names of r4's scenes and :func:`_more`) that reach its line.
RENDERED = {
    # ray_cap: k = 1 if r > 2, r is 16 or 1 (41); 240 -> 241 bytes (45): batch sizes only
    "integrator.py:112:21-112:22:constant:1->2#0": ("tree", "tangent"),
    "integrator.py:113:29-113:32:constant:240->241#0": ("tree", "tangent"),
    # _power: `or` -> `and`: uniform exponents by the per-exponent loop; n is never empty
    # (direct runs only on a non-empty generation, _blinn only when spec.size) (178)
    "integrator.py:355:7-355:39:boolop:Or->And#0": ("exponents", "uniform"),
    # remove: the freed top row marked -2, not -1 (367): after a removal depth <= rows - 1, and
    # every read (index, on_stack, remove) is of a row below depth; a push overwrites it
    "media.py:63:32-63:33:constant:1->2#0": ("deep", "nine"),
    # grow: × 3 instead of × 2 (325)
    "media.py:35:20-35:21:constant:2->3#0": ("deep", "nine"),
    # _target: reshape(-1) -> reshape(-2), the same flattening (269)
    "shadows.py:134:81-134:82:constant:1->2#0": ("tangent", "grid", "remainder", "penumbra"),
    # povray_profile: clip(s, 0, 2): s > 1 only where cos α > cos radius, the other branch (709)
    "lights/spot.py:44:60-44:63:constant:1.0->2.0#0": ("spot_defaults", "spot_soft", "defaults"),
}

#: Annotation mutants: 204 and 284 (shadows.py), 634 (a dataclass field's, lights/base.py).
ANNOTATIONS = ("shadows.py:46:19-46:36:binop:BitOr->BitAnd#0",
               "shadows.py:164:49-164:60:binop:BitOr->BitAnd#0",
               "lights/base.py:56:12-56:30:binop:BitOr->BitAnd#0")


def _more() -> dict[str, dict]:
    uniform = r4._scenes()["exponents"]
    for m in uniform["materials"].values():
        m["n"] = 7.0
    return {"uniform": uniform,
            "spot_defaults": sp.scene(*sp.SPOTS["povray_defaults"][:2]),
            "spot_soft": sp.scene(*sp.SPOTS["povray_soft"][:2])}


@pytest.fixture(scope="module")
def scenes_r5(written, tmp_path_factory) -> tuple[Path, dict[str, Path], dict[str, str]]:
    return r4.with_scenes(written, tmp_path_factory.mktemp("equiv_r5"), _more())


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(RENDERED))
def test_mutant_renders_its_scenes_bit_identically(key, scenes_r5):
    root, paths, original = scenes_r5
    m = r4._by_key()[key]
    target = root / PACKAGE.name / m.file
    source = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        names = RENDERED[key]
        got = r4._digests(root, [paths[n] for n in names])
    finally:
        target.write_text(source, encoding="utf-8")
    assert got == [original[n] for n in names], (m.id, key)


@pytest.mark.parametrize("key", ANNOTATIONS)
def test_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    r4.test_annotation_mutant_changes_only_an_unevaluated_annotation(key)
    # a dataclass reads a string annotation only to spot ClassVar / InitVar
    mutated = mutation.mutated_source(r4._by_key()[key], PACKAGE)
    assert "ClassVar" not in mutated and "InitVar" not in mutated


_LOAD = """
import sys
from reference_tracer import load_scene
from reference_tracer.fields import SceneError
try:
    load_scene(sys.argv[1])
    print("loaded")
except SceneError as e:
    print("rejected", e)
"""


@pytest.mark.slow
def test_grid_at_the_point_limit_is_only_a_validation_change(tmp_path):
    """539: ``n1·n2 > MAX_LIGHT_POINTS`` -> ``>=``: only the legal maximum is rejected (a
    scene of 65,536 light points, far beyond anything the render group can render); one
    point fewer loads in both."""
    from reference_tracer.limits import MAX_LIGHT_POINTS

    m = r4._by_key()["lights/area.py:156:7-156:33:compare:Gt->GtE#0"]
    root = tmp_path / "tree"
    import shutil

    shutil.copytree(PACKAGE, root / PACKAGE.name, ignore=shutil.ignore_patterns("__pycache__"))
    (root / PACKAGE.name / m.file).write_text(mutation.mutated_source(m, PACKAGE),
                                              encoding="utf-8")
    out = {}
    for n2 in (MAX_LIGHT_POINTS // 256, MAX_LIGHT_POINTS // 256 - 1):
        sc = r4._scenes()["grid"]
        sc["lights"][0]["grid"] = [256, n2]
        path = scenes.write_scene(tmp_path / f"g{n2}.toml", sc)
        for name, where in (("mutant", root), ("original", None)):  # r4's fork
            out[name, n2] = r4._fresh(where, _LOAD, [str(path)], timeout=120).split()[0]
    full, less = MAX_LIGHT_POINTS // 256, MAX_LIGHT_POINTS // 256 - 1
    assert out["original", full] == "loaded" and out["mutant", full] == "rejected"
    assert out["original", less] == out["mutant", less] == "loaded"
