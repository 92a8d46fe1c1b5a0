"""The readings of the second held-out 40's (201st-240th) survivors, tested as the fourth
and fifth rounds' are (test_mutation_render_equivalences_r4.py, whose helpers this reuses):
the mutant written into a copy of ``reference_tracer`` renders the scenes that reach its
line bit for bit (equivalent), or within a few roundings (accuracy-only), or the scene
format's validation is the only thing that changes. The scenes include the eight random
scenes of ``render_oracle`` (nested boxes and spheres, grid lights, spots, point lights
with their defaults, ``min_weight`` 0 and the default). docs/render-checks.md, "Rule
coverage", names each case."""

from __future__ import annotations

import copy
import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest

from benchmarks import mutation, mutation_render
from optics_checks import scenes
from optics_checks.checks import render_lone_leaving as ll
from optics_checks.checks import render_media_overlap as mo
from optics_checks.checks import render_oracle as ro

_spec = importlib.util.spec_from_file_location(
    "_equivalences_r4", Path(__file__).with_name("test_mutation_render_equivalences_r4.py"))
r4 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r4)
PACKAGE = mutation_render.PACKAGE
written = r4.written  # the module fixture: a tracer copy, the r4 scenes, their digests

ORACLE = tuple(ro.scenes_for())
BATCHES = ("tree", "tangent", *ORACLE)

#: Mutant key -> the scenes that reach its line; each renders bit for bit (equivalent).
RENDERED = {
    # ray_cap arithmetic (25, 29, 46): batch sizes only
    "integrator.py:107:15-107:51:boolop:And->Or#0": BATCHES,
    "integrator.py:108:17-108:24:binop:Mult->Div#0": BATCHES,
    "integrator.py:113:35-113:56:binop:Mult->Div#0": BATCHES,
    # transmit: kt >= 0 (136): rays of kt = 0 get weight w·0·P = 0 and add +0
    "integrator.py:286:44-286:52:compare:Gt->GtE#0": ("tree", *ORACLE),
    # _target: reshape(-1) -> reshape(-2), the same flattening (267, as 269)
    "shadows.py:134:42-134:43:constant:1->2#0": ("grid", "remainder", "penumbra", *ORACLE),
    # _light_side: margin × → ÷ (310): a far wider margin, every hit straddles, the
    # per-ray side rule (as 305)
    "shadows.py:210:67-210:77:binop:Mult->Div#0": ("tangent", "grid", *ORACLE),
    # top reads row 0 at depth 0 (332), remove looks at row `depth` (349): rows at and
    # beyond the depth always hold −1 (grow pads with −1, remove shifts up and writes −1,
    # a push writes the row at the depth), and −1 is air
    "media.py:41:20-41:29:compare:Gt->GtE#0": ("deep", "nine", *ORACLE),
    "media.py:56:36-56:55:compare:Lt->LtE#0": ("deep", "nine", *ORACLE),
    # shadow_rays_per_point 2 for one-point lights (652): one spawned lit origin per hit
    # instead of one per ray (the same point), other tiles and BVH threshold
    "lights/base.py:135:15-135:16:constant:1->2#0": ("defaults", *ORACLE),
    # constructor defaults every from_table call overrides (672 point attenuation,
    # 733 spot shadows)
    "lights/point.py:25:70-25:73:constant:0.0->1.0#0": ("defaults", *ORACLE),
    "lights/spot.py:59:61-59:65:constant:True->False#0": ("defaults", *ORACLE),
}

# --- the fresh held-out 80 (241st-320th), run once on the sixth round's final suite -----

ORIGINAL_SCENES = ("tree", "tangent", "deep", "nine", "grid", "remainder", "penumbra",
                   "sphere20", "defaults", *ORACLE)

#: Survivors of the held-out 80 that render every scene of the check suite's families bit
#: for bit (read after the run; docs/render-checks.md, "Rule coverage", sixth round).
HELDOUT_RENDERED = {
    # ray_cap: batch sizes only (30, 42, 38)
    "integrator.py:108:17-108:18:constant:1->2#0": ORIGINAL_SCENES,
    "integrator.py:112:12-112:13:constant:1->2#0": ORIGINAL_SCENES,
    "integrator.py:111:33-111:69:unary:Not->drop#0": ORIGINAL_SCENES,
    # split: the first half one ray longer (15)
    "integrator.py:86:15-86:46:compare:Lt->LtE#0": ORIGINAL_SCENES,
    # the background pass also runs when every ray hits: it adds nothing (70)
    "integrator.py:187:11-187:29:compare:Lt->LtE#0": ORIGINAL_SCENES,
    # counters of RenderStats only (271 shadow rays, 163 refracted rays)
    "shadows.py:139:12-139:45:augassign:Add->Sub#0": ORIGINAL_SCENES,
    "integrator.py:319:8-319:39:augassign:Add->Sub#0": ORIGINAL_SCENES,
    # culling: side 2 for 1 (every use is a sign test) (217); culling only beyond radius 1
    # (213): culling skips only rays that meet nothing
    "shadows.py:54:44-54:45:constant:1->2#0": ORIGINAL_SCENES,
    "shadows.py:52:71-52:74:constant:0.0->1.0#0": ORIGINAL_SCENES,
    # the one-ray-per-sample fast path's test (639)
    "lights/base.py:81:48-81:59:compare:Eq->NotEq#0": ORIGINAL_SCENES,
    # on_stack reads row `depth` (344, as 349); grow's floor of 1 row for 0 (382)
    "media.py:47:31-47:45:compare:Lt->LtE#0": ORIGINAL_SCENES,
    "media.py:118:60-118:61:constant:0->1#0": ORIGINAL_SCENES,
    # constructor defaults every from_table call overrides (729 c_min, 724 angle)
    "lights/spot.py:58:76-58:79:constant:0.0->1.0#0": ORIGINAL_SCENES,
    "lights/spot.py:57:79-57:83:constant:60.0->61.0#0": ORIGINAL_SCENES,
    # AreaLight.grid keeps the weights too (488): only the POV-Ray exporter reads it
    "lights/area.py:43:52-43:53:constant:4->5#0": ORIGINAL_SCENES,
}

#: Annotation mutants of the held-out 80 (13, 203, 106, 478, 199).
HELDOUT_ANNOTATIONS = ("integrator.py:65:38-65:55:binop:BitOr->BitAnd#0",
                       "shadows.py:39:21-39:38:binop:BitOr->BitAnd#0",
                       "integrator.py:218:41-218:58:binop:BitOr->BitAnd#0",
                       "image.py:96:26-96:36:binop:BitOr->BitAnd#0",
                       "shadows.py:37:20-37:50:binop:BitOr->BitAnd#0")


#: The second fresh held-out 80 (321st-400th): survivors that render every scene bit for
#: bit; benchmarks/mutation_render.py's VERDICTS classes each by its line (equivalent,
#: accuracy-only for a measure-zero case or a margin, or validation).
SCENES_400 = (*ORIGINAL_SCENES, "touching", "lone_lit", "lone_tir", "tube_default_grid")
HELDOUT_400 = {
    "integrator.py:40:13-40:16:constant:0.5->1.5#0": SCENES_400,
    "integrator.py:88:15-88:40:compare:LtE->Lt#0": SCENES_400,
    "integrator.py:88:39-88:40:constant:2->3#0": SCENES_400,
    "integrator.py:108:17-108:44:binop:Add->Sub#0": SCENES_400,
    "integrator.py:114:19-114:36:binop:Add->Sub#0": SCENES_400,
    "integrator.py:115:32-115:33:constant:4->5#0": SCENES_400,
    "integrator.py:187:11-187:44:boolop:And->Or#0": SCENES_400,
    "integrator.py:366:47-366:63:compare:Lt->LtE#0": SCENES_400,
    "shadows.py:86:23-86:28:binop:Mult->Div#0": SCENES_400,
    "shadows.py:94:54-94:72:binop:Mult->Div#0": SCENES_400,
    "shadows.py:141:40-141:43:constant:1.0->2.0#0": SCENES_400,
    "shadows.py:159:22-159:23:constant:2->1#0": SCENES_400,
    "shadows.py:190:7-190:31:compare:Lt->LtE#0": SCENES_400,
    "shadows.py:209:53-209:67:dropcall:abs(x)->x#0": SCENES_400,
    "media.py:27:15-27:16:constant:8->9#0": SCENES_400,
    "media.py:136:25-136:26:constant:2->1#0": SCENES_400,
    "image.py:30:18-30:19:constant:1->2#0": SCENES_400,
    "lights/area.py:34:89-34:92:constant:0.0->1.0#0": SCENES_400,
    "lights/area.py:35:25-35:29:constant:True->False#0": SCENES_400,
    "lights/area.py:47:72-47:82:binop:Add->Sub#0": SCENES_400,
    "lights/area.py:141:12-141:13:constant:0->1#0": SCENES_400,
    "lights/area.py:175:59-175:63:constant:True->False#0": SCENES_400,
    "lights/area.py:213:47-213:94:binop:Mult->Div#0": SCENES_400,
    "lights/attenuation.py:13:61-13:65:constant:True->False#0": SCENES_400,
    "lights/base.py:135:44-135:45:constant:0->1#0": SCENES_400,
    "lights/point.py:17:34-17:37:constant:1.0->2.0#0": SCENES_400,
    "lights/spot.py:58:46-58:50:constant:30.0->31.0#0": SCENES_400,
    "lights/spot.py:59:37-59:40:constant:1.0->2.0#0": SCENES_400,
    "lights/spot.py:59:42-59:45:constant:0.0->1.0#0": SCENES_400,
    "lights/spot.py:75:62-75:65:constant:1.0->2.0#0": SCENES_400,
    "lights/spot.py:79:67-79:71:constant:90.0->91.0#0": SCENES_400,
}
HELDOUT_ANNOTATIONS += (
    "shadows.py:146:32-146:49:binop:BitOr->BitAnd#0",
    "shadows.py:69:62-69:79:binop:BitOr->BitAnd#0",
    "lights/base.py:85:54-85:71:binop:BitOr->BitAnd#0",
)


#: Mutant key -> scenes it changes only by roundings (accuracy-only), with the bound.
ROUNDED = {
    # ray_cap + → − (50): a cap of 1024 rays, other batches, other summation orders
    "integrator.py:114:14-114:54:binop:Add->Sub#0": ("tree", *ORACLE),
    # the touching probe 5 offsets past the face instead of 4 (397)
    "media.py:143:44-143:47:constant:4.0->5.0#0": ("touching", "lone_lit", "lone_tir"),
    # a tube's default grid [16, 2] (573): axis2 is 0, so both rows are the same 16
    # points, each row weighted ½ (POV-Ray's weights for n = 2): the same V, summed in
    # another order
    "lights/area.py:194:66-194:67:constant:1->2#0": ("tube_default_grid",),
}
#: Largest |mutant − original| relative to the image's largest value (a few roundings).
ROUNDED_REL = 64 * 2.0**-52


def _more() -> dict[str, dict]:
    """The oracle's scenes; the touching scenes; a half-shadowed tube with no ``grid``."""
    out = dict(ro.scenes_for())
    out["touching"] = mo.scene("touching")
    out["lone_lit"], out["lone_tir"] = ll.scene(0.6), ll.scene(0.8)
    tube = copy.deepcopy(out["oracle_2"])
    for light in tube["lights"]:
        light.pop("grid", None)
    assert any(li["type"] == "tube" for li in tube["lights"])
    out["tube_default_grid"] = tube
    return out


_RENDER_NPY = """
import sys
import numpy as np
from reference_tracer import load_scene, render
out = sys.argv[1]
for i, p in enumerate(sys.argv[2:]):
    np.save(f"{out}/{i}.npy", render(load_scene(p))[0])
"""


def _images(root: Path, paths: list[Path], out: Path) -> list[np.ndarray]:
    """Each scene's image, rendered by the tracer copy under ``root`` (r4's fork)."""
    out.mkdir(parents=True, exist_ok=True)
    r4._fresh(root, _RENDER_NPY, [str(out), *map(str, paths)])
    return [np.load(out / f"{i}.npy") for i in range(len(paths))]


@pytest.fixture(scope="module")
def scenes_r6(written, tmp_path_factory) -> tuple[Path, dict[str, Path], dict[str, str]]:
    return r4.with_scenes(written, tmp_path_factory.mktemp("equiv_r6"), _more())


def _mutated(root: Path, key: str):
    m = r4._by_key()[key]
    target = root / PACKAGE.name / m.file
    return m, target, target.read_text(encoding="utf-8")


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted({**RENDERED, **HELDOUT_RENDERED, **HELDOUT_400}))
def test_mutant_renders_its_scenes_bit_identically(key, scenes_r6):
    assert_bit_identical(scenes_r6, key, {**RENDERED, **HELDOUT_RENDERED, **HELDOUT_400}[key])


def assert_bit_identical(fixture, key: str, names) -> None:
    """Mutant ``key`` written into the fixture's tracer copy renders ``names`` bit for bit
    (the later rounds' files call this too)."""
    root, paths, original = fixture
    m, target, source = _mutated(root, key)
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        got = r4._digests(root, [paths[n] for n in names])
    finally:
        target.write_text(source, encoding="utf-8")
    assert got == [original[n] for n in names], (m.id, key)


@pytest.mark.slow
def test_a_fork_renders_and_loads_as_a_fresh_process_does(scenes_r6, tmp_path):
    # the harness of _images and _load: with a field-of-view mutant in the copy, the fork's
    # arrays are a fresh ``python -c _RENDER_NPY``'s bit for bit (and differ from the
    # unmutated copy's); with a validation mutant, both answer as a fresh process does
    import reference_tracer.integrator  # noqa: F401 - the fork must drop this process's copy

    root, paths, _ = scenes_r6
    names = [str(paths[n]) for n in ("exponents", "oracle_1")]
    before = _images(root, names, tmp_path / "before")
    m, target, source = _mutated(root, "camera.py:24:21-24:24:constant:2.0->3.0#0")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        forked = _images(root, names, tmp_path / "forked")
        (tmp_path / "fresh").mkdir()
        r4._interpreter(root, _RENDER_NPY, [str(tmp_path / "fresh"), *names])
    finally:
        target.write_text(source, encoding="utf-8")
    fresh = [np.load(tmp_path / "fresh" / f"{i}.npy") for i in range(len(names))]
    for a, b, c in zip(forked, fresh, before, strict=True):
        assert (a.dtype, a.shape, a.tobytes()) == (b.dtype, b.shape, b.tobytes())
        assert a.shape == c.shape and not np.array_equal(a, c)
    key = "lights/spot.py:79:58-79:61:constant:0.0->1.0#0"  # 746: falloff 0.8 rejected
    sc = copy.deepcopy(ro.scenes_for()["oracle_1"])
    sc["lights"] = [VALIDATION[key][0]]
    path = scenes.write_scene(tmp_path / "v.toml", sc)
    m, target, source = _mutated(root, key)
    answers = [(_load(root, path), r4._interpreter(root, _LOAD, [str(path)]).strip())]
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        answers.append((_load(root, path), r4._interpreter(root, _LOAD, [str(path)]).strip()))
    finally:
        target.write_text(source, encoding="utf-8")
    assert answers == [("loaded", "loaded"),
                       ("rejected lights[0].falloff",) * 2], answers


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(ROUNDED))
def test_mutant_changes_its_scenes_by_roundings_only(key, scenes_r6, tmp_path):
    root, paths, _ = scenes_r6
    names = ROUNDED[key]
    before = _images(root, [paths[n] for n in names], tmp_path / "before")
    m, target, source = _mutated(root, key)
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        after = _images(root, [paths[n] for n in names], tmp_path / "after")
    finally:
        target.write_text(source, encoding="utf-8")
    for name, a, b in zip(names, before, after, strict=True):
        assert np.max(np.abs(a - b)) <= ROUNDED_REL * max(float(np.max(np.abs(a))), 1.0), \
            (m.id, name)


_LOAD = """
import sys
from reference_tracer import load_scene
from reference_tracer.fields import SceneError
try:
    load_scene(sys.argv[1])
    print("loaded")
except SceneError as e:
    print("rejected", str(e).split()[0])
"""


def _load(root: Path | None, path: Path) -> str:
    """Whether the tracer copy under ``root`` (None: the project's) loads ``path`` (r4's fork)."""
    return r4._fresh(root, _LOAD, [str(path)], timeout=120).strip()


#: Validation mutants: key -> (a light table edit, original's answer, mutant's answer).
VALIDATION = {
    # 578: window axis1 may be zero: still rejected, by the parallel-axes rule
    "lights/area.py:211:39-211:43:constant:True->False#0":
        ({"type": "window", "center": [0, 0, 3], "axis1": [0, 0, 0], "axis2": [0, 1, 0],
          "strategy": "grid", "grid": [2, 2]},
         "rejected lights[0].axis1", "rejected lights[0].axis2"),
    # 746: a POV-Ray spot's falloff below 1° rejected (a legal value)
    "lights/spot.py:79:58-79:61:constant:0.0->1.0#0":
        ({"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1], "profile": "povray",
          "radius": 0.5, "falloff": 0.8}, "loaded", "rejected lights[0].falloff"),
    # 608: one out-of-range attenuation coefficient accepted (all three must be)
    "lights/attenuation.py:18:7-18:13:call:any->all#0":
        ({"type": "point", "position": [0, 0, 3], "attenuation": [1.0, 0.0, 1e-300]},
         "rejected lights[0].attenuation", "loaded"),
    # 744: a POV-Ray spot's radius in (90°, 91°] passes its own bound, but falloff must be
    # >= radius > 90°, beyond falloff's own maximum of 90°: the same scenes load; the
    # message names falloff instead of radius
    "lights/spot.py:78:65-78:69:constant:90.0->91.0#0":
        ({"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1], "profile": "povray",
          "radius": 90.5, "falloff": 90.5},
         "rejected lights[0].radius", "rejected lights[0].falloff"),
}


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(VALIDATION))
def test_validation_mutant_changes_only_which_scenes_load(key, tmp_path):
    assert_loads(key, *VALIDATION[key], tmp_path)


def assert_loads(key: str, light: dict, want_original: str, want_mutant: str,
                 tmp_path: Path) -> None:
    """A scene with the one light ``light`` loads (or is rejected) as ``want_original`` says
    in the tracer and as ``want_mutant`` says with mutant ``key``."""
    sc = copy.deepcopy(ro.scenes_for()["oracle_1"])
    sc["lights"] = [light]
    path = scenes.write_scene(tmp_path / "v.toml", sc)
    root = tmp_path / "tree"
    shutil.copytree(PACKAGE, root / PACKAGE.name, ignore=shutil.ignore_patterns("__pycache__"))
    m = r4._by_key()[key]
    (root / PACKAGE.name / m.file).write_text(mutation.mutated_source(m, PACKAGE),
                                              encoding="utf-8")
    assert _load(None, path).startswith(want_original), key
    assert _load(root, path).startswith(want_mutant), key


@pytest.mark.parametrize("key", HELDOUT_ANNOTATIONS)
def test_heldout_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    r4.test_annotation_mutant_changes_only_an_unevaluated_annotation(key)
