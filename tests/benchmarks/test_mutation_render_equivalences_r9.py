"""Readings of the fifth fresh held-out set's and the whole-set census's argued equivalents
(docs/render-checks.md, "Rule coverage", ninth and eleventh rounds), tested cheaply: the
mutant written into a copy of ``reference_tracer`` renders the eleventh round's six scenes
(the culling pane, its 2 × 1 twin, the inside of an opaque ball, the overlap inside a third
solid, the sampling twins: the scenes that exercise the culling, the media stack and the
sampled lights' readers) bit for bit, or only an unevaluated annotation changes. The whole
render group's 137 images were compared once, by the measurement the docs describe; these
tests keep the six new scenes' part of that evidence (the earlier rounds' files hold the
rest of the scene families). A reading that a later edit breaks fails here."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import equivalence_copies
import pytest

from benchmarks import mutation
from optics_checks import scenes
from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_light_defaults as rld
from optics_checks.checks import render_media_overlap as rmo

_spec = importlib.util.spec_from_file_location(
    "_equivalences_r4_for_r9", Path(__file__).with_name("test_mutation_render_equivalences_r4.py"))
r4 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r4)
PACKAGE = r4.PACKAGE


def _scenes() -> dict[str, dict]:
    out = {k: v for k, v in ra.light_scenes(None).items()
           if k in ("area_pane", "area_pane_two", "area_inside")}
    out.update({"overlap_in_c": rmo.scene("overlap_in_c"),
                "sampling_implicit": rld.twin_scene(False),
                "sampling_explicit": rld.twin_scene(True)})
    return out


@pytest.fixture(scope="module")
def copy_r9(tmp_path_factory) -> tuple[Path, list[Path], list[str]]:
    """A byte-compiled copy of the tracer, the six scenes written out, their digests."""
    tmp = tmp_path_factory.mktemp("equiv_r9")
    root = equivalence_copies.pristine_copy(PACKAGE, lambda: tmp)  # r4's, if it is made
    paths = [scenes.write_scene(tmp / f"{n}.toml", sc) for n, sc in sorted(_scenes().items())]
    return root, paths, r4._unmutated_digests(root, paths)


#: Survivors that render the six scenes bit for bit (id: the reading, in the docs).
EQUIVALENT = {
    # the fifth fresh set (ninth round): ray_cap's budget (34, 35, 47, 54), a split at the
    # cap (65), the camera's first column (60), a scalar shadow weight of 1 (274), stack
    # rows past the depth (330, 403), defaults overridden (649, 671), zeroed later (698, 720)
    "integrator.py:108:32-108:43:binop:Add->Sub#0": 34,
    "integrator.py:108:32-108:35:constant:120->121#0": 35,
    "integrator.py:113:35-113:40:binop:Mult->Div#0": 47,
    "integrator.py:114:19-114:21:constant:30->31#0": 54,
    "integrator.py:169:15-169:37:compare:Gt->GtE#0": 65,
    "integrator.py:152:49-152:50:constant:1->2#0": 60,
    "shadows.py:141:35-141:43:compare:Eq->NotEq#0": 274,
    "media.py:36:70-36:71:constant:1->2#0": 330,
    "media.py:151:58-151:59:constant:1->2#0": 403,
    "lights/base.py:102:26-102:30:constant:True->False#0": 649,
    "lights/point.py:25:65-25:68:constant:0.0->1.0#0": 671,
    "lights/spot.py:37:29-37:32:constant:0.0->1.0#0": 698,
    "lights/spot.py:48:41-48:50:compare:Lt->LtE#0": 720,
    # the census (eleventh round): the culling's tests and sides (211, 215, 223, 225, 228,
    # 249, 265, 306, 307), the stack's unread rows (327, 329, 366), a shadowless light's ray
    # count (499), the fast path's weight test (645)
    "shadows.py:52:59-52:74:compare:Gt->GtE#0": 211,
    "shadows.py:54:40-54:41:constant:1->2#0": 215,
    "shadows.py:64:38-64:78:call:all->any#0": 223,
    "shadows.py:76:11-76:51:boolop:Or->And#0": 225,
    "shadows.py:81:11-81:29:compare:Lt->LtE#0": 228,
    "shadows.py:116:17-116:45:compare:Lt->LtE#0": 249,
    "shadows.py:133:83-133:84:constant:1->2#0": 265,
    "shadows.py:210:32-210:42:binop:Mult->Div#0": 306,
    "shadows.py:210:32-210:36:constant:64.0->65.0#0": 307,
    "media.py:36:43-36:50:binop:Sub->Add#0": 327,
    "media.py:36:69-36:71:unary:USub->drop#0": 329,
    "media.py:63:31-63:33:unary:USub->drop#0": 366,
    "lights/area.py:59:56-59:57:constant:0->1#0": 499,
    "lights/base.py:82:49-82:67:compare:Eq->NotEq#0": 645,
}

#: Annotation mutants of both sets (202, 218, 253, 290, 291, 476, 477, 651).
ANNOTATIONS = ("shadows.py:38:27-38:44:binop:BitOr->BitAnd#0",
               "shadows.py:60:21-60:38:binop:BitOr->BitAnd#0",
               "shadows.py:98:77-98:94:binop:BitOr->BitAnd#0",
               "shadows.py:172:66-172:83:binop:BitOr->BitAnd#0",
               "shadows.py:180:56-180:73:binop:BitOr->BitAnd#0",
               "image.py:86:21-86:31:binop:BitOr->BitAnd#0",
               "image.py:91:22-91:32:binop:BitOr->BitAnd#0",
               "lights/base.py:128:24-128:55:binop:BitOr->BitAnd#0")


@pytest.mark.slow  # one render process of the six scenes per mutant (~0.8 CPU-s)
@pytest.mark.parametrize("key", sorted(EQUIVALENT))
def test_mutant_renders_the_six_scenes_bit_identically(key, copy_r9):
    root, paths, original = copy_r9
    m = r4._by_key()[key]
    assert m.id == EQUIVALENT[key]  # the published number (docs/render-checks.md)
    target = root / PACKAGE.name / m.file
    source = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        got = r4._digests(root, paths)
    finally:
        target.write_text(source, encoding="utf-8")
    assert got == original, (m.id, key)


@pytest.mark.parametrize("key", ANNOTATIONS)
def test_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    r4.test_annotation_mutant_changes_only_an_unevaluated_annotation(key)
