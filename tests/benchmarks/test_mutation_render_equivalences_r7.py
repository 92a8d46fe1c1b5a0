"""Readings of the third fresh held-out 80's (401st-480th) survivors, run once on the
seventh round's final suite, tested as the sixth round's are
(test_mutation_render_equivalences_r6.py, whose fixture and helpers this reuses): the
mutant written into a copy of ``reference_tracer`` renders every scene of the check
families bit for bit, or only an unevaluated annotation changes. Written after the run;
no check was added for any of them. docs/render-checks.md, "Rule coverage", seventh round,
names each case and the survivors that stay live."""

from __future__ import annotations

import hashlib
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from benchmarks import mutation

_spec = importlib.util.spec_from_file_location(
    "_equivalences_r6", Path(__file__).with_name("test_mutation_render_equivalences_r6.py"))
r6 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r6)
written, scenes_r6 = r6.written, r6.scenes_r6  # module fixtures: the tracer copy, the scenes
PACKAGE = r6.PACKAGE
SCENES_480 = r6.SCENES_400

#: Survivors that render every scene bit for bit (id: the reading). 140 (the TIR weight
#: returned as 1.0 when no ray of a generation transmits) renders these bit for bit too
#: but is live: ``reflect_w + tir_extra`` applies it, so a generation of a scene with
#: glass in which no hit can transmit (a tile without glass) reflects with kr + 1.
HELDOUT_480 = {
    # ray_cap: the batch budget only (24, 37, 48)
    "integrator.py:106:16-106:17:constant:0->1#0": SCENES_480,  # 24
    "integrator.py:110:66-110:67:constant:1->2#0": SCENES_480,  # 37
    "integrator.py:113:44-113:55:binop:Add->Sub#0": SCENES_480,  # 48
    # numpy error state: warnings only (58)
    "integrator.py:134:30-134:49:compare:Eq->NotEq#0": SCENES_480,  # 58
    # a statistics counter (103)
    "integrator.py:229:8-229:40:augassign:Add->Sub#0": SCENES_480,  # 103
    # exponent 1 through the general power: x**1 is x (189)
    "integrator.py:366:47-366:48:constant:0->1#0": SCENES_480,  # 189
    # constructor defaults every from_table call overrides (670, 726, 732)
    "lights/point.py:25:60-25:63:constant:1.0->2.0#0": SCENES_480,  # 670
    "lights/spot.py:58:34-58:37:constant:0.0->1.0#0": SCENES_480,  # 726
    "lights/spot.py:59:47-59:50:constant:0.0->1.0#0": SCENES_480,  # 732
    # media stack growth: capacity only (324)
    "media.py:35:20-35:25:binop:Mult->Div#0": SCENES_480,  # 324
    # shadow origins: offsets once or per ray, the same values (280, 282)
    "shadows.py:159:11-159:40:compare:Gt->GtE#0": SCENES_480,  # 280
    "shadows.py:159:22-159:23:constant:2->3#0": SCENES_480,  # 282
    # _needed_rays: every ray traced instead of the subset (289)
    "shadows.py:177:19-177:32:compare:Eq->NotEq#0": SCENES_480,  # 289
    # accuracy-only, bit for bit here: _light_side's margin terms at the roundoff scale
    # (303, 308) and its equality (313, measure zero)
    "shadows.py:210:13-210:64:binop:Add->Sub#0": SCENES_480,  # 303
    "shadows.py:210:47-210:63:binop:Add->Sub#0": SCENES_480,  # 308
    "shadows.py:211:20-211:35:compare:Gt->GtE#0": SCENES_480,  # 313
}
#: Accuracy-only: the records of 17 light points instead of 16 (633) sum a 20-point
#: sphere light's shadow rays in another grouping (the sphere20 scene changes by roundings).
ROUNDED_480 = {"lights/base.py:35:20-35:22:constant:16->17#0": SCENES_480}

#: Annotation mutants (93, 165, 277): PEP 563, never evaluated.
ANNOTATIONS_480 = ("integrator.py:179:36-179:53:binop:BitOr->BitAnd#0",
                   "integrator.py:279:65-279:83:binop:BitOr->BitAnd#0",
                   "shadows.py:145:29-145:46:binop:BitOr->BitAnd#0")


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(HELDOUT_480))
def test_mutant_renders_its_scenes_bit_identically(key, scenes_r6):
    root, paths, original = scenes_r6
    m, target, source = r6._mutated(root, key)
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        names = HELDOUT_480[key]
        got = r6.r4._digests(root, [paths[n] for n in names])
    finally:
        target.write_text(source, encoding="utf-8")
    assert got == [original[n] for n in names], (m.id, key)


@pytest.mark.parametrize("key", ANNOTATIONS_480)
def test_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    r6.r4.test_annotation_mutant_changes_only_an_unevaluated_annotation(key)


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(ROUNDED_480))
def test_mutant_changes_its_scenes_by_roundings_only(key, scenes_r6, tmp_path):
    root, paths, original = scenes_r6
    names = ROUNDED_480[key]
    before = r6._images(root, [paths[n] for n in names], tmp_path / "before")
    m, target, source = r6._mutated(root, key)
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        after = r6._images(root, [paths[n] for n in names], tmp_path / "after")
    finally:
        target.write_text(source, encoding="utf-8")
    # r4's digests of the same render (np.save keeps dtype, shape and bytes), not a second one
    got = [hashlib.sha256(b.tobytes()).hexdigest() for b in after]
    assert got != [original[n] for n in names]  # not bit for bit: not an equivalent
    for name, a, b in zip(names, before, after, strict=True):
        assert np.max(np.abs(a - b)) <= r6.ROUNDED_REL * max(float(np.max(np.abs(a))), 1.0), \
            (m.id, name)


def test_png_rows_copied_write_the_same_bytes(tmp_path):
    """461: ``astype(…, copy=True)`` in ``_packed_rows``: a copy of the same big-endian
    values, so every PNG (16-bit, 8-bit, sRGB preview) is byte for byte the same."""
    import sys
    import types

    from reference_tracer import image

    key = "image.py:59:64-59:69:constant:False->True#0"
    m = r6.r4._by_key()[key]
    mod = types.ModuleType("reference_tracer._image_mutant_461")
    mod.__package__ = "reference_tracer"
    sys.modules[mod.__name__] = mod
    src = mutation.mutated_source(m, PACKAGE)
    assert "copy=True" in src
    exec(compile(src, "<mutant 461>", "exec"), mod.__dict__)
    img = np.random.default_rng(461).uniform(-0.1, 1.1, (130, 29, 3))  # three row blocks
    for writer in ("write_png16", "write_png8", "write_png8_srgb"):
        a, b = tmp_path / f"{writer}-a.png", tmp_path / f"{writer}-b.png"
        getattr(image, writer)(a, img)
        getattr(mod, writer)(b, img)
        assert a.read_bytes() == b.read_bytes(), writer


@pytest.mark.slow
def test_attenuation_at_its_minimum_is_rejected_only_by_the_mutant(tmp_path):
    """606 (validation): ``v < MIN_ATTENUATION`` → ``<=`` rejects a coefficient of exactly
    1e-12, a legal value; every other scene loads and renders as before."""
    import copy
    import shutil

    from optics_checks import scenes
    from optics_checks.checks import render_oracle as ro

    key = "lights/attenuation.py:17:23-17:42:compare:Lt->LtE#0"
    sc = copy.deepcopy(ro.scenes_for()["oracle_1"])
    sc["lights"] = [{"type": "point", "position": [0, 0, 3], "attenuation": [1.0, 0.0, 1e-12]}]
    path = scenes.write_scene(tmp_path / "v.toml", sc)
    root = tmp_path / "tree"
    shutil.copytree(PACKAGE, root / PACKAGE.name, ignore=shutil.ignore_patterns("__pycache__"))
    m = r6.r4._by_key()[key]
    (root / PACKAGE.name / m.file).write_text(mutation.mutated_source(m, PACKAGE),
                                              encoding="utf-8")
    assert r6._load(None, path) == "loaded"
    assert r6._load(root, path).startswith("rejected lights[0].attenuation")
