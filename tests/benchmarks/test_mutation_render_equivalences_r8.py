"""Readings of the fourth fresh held-out 80's (481st-560th) survivors, run once on the
eighth round's suite (commit 3d9e797) before anyone looked at them, tested as the sixth
and seventh rounds' are (test_mutation_render_equivalences_r6.py, whose fixture and
helpers this reuses): the mutant written into a copy of ``reference_tracer`` renders
every scene of the check families bit for bit, only an unevaluated annotation changes,
only roundings change, or only which scenes load. Written after the run; no check was
added for any of them. docs/render-checks.md, "Rule coverage", eighth round, names each
case and the survivors that stay live."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_penumbra as rpen

_spec = importlib.util.spec_from_file_location(
    "_equivalences_r6", Path(__file__).with_name("test_mutation_render_equivalences_r6.py"))
r6 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(r6)
written = r6.written  # the module fixture: the tracer copy, the r4 scenes, their digests
PACKAGE = r6.PACKAGE


def _more() -> dict[str, dict]:
    """The sixth round's extra scenes (now with render_oracle's class scenes), the
    Fibonacci and default-grid lights of render_area_light and render_penumbra's default
    8 × 8 window."""
    out = r6._more()
    out.update({k: v for k, v in ra.light_scenes(None).items()
                if k in ("area_grid", "area_fib_window", "area_fib_sphere")})
    out["penumbra_8x8"] = rpen.scene(rpen.GRIDS[0])
    return out


@pytest.fixture(scope="module")
def scenes_r8(written, tmp_path_factory) -> tuple[Path, dict[str, Path], dict[str, str]]:
    return r6.r4.with_scenes(written, tmp_path_factory.mktemp("equiv_r8"), _more())


SCENES_560 = (*r6.SCENES_400, "area_grid", "area_fib_window", "area_fib_sphere",
              "penumbra_8x8")

#: Survivors that render every scene bit for bit (id: the reading).
HELDOUT_560 = {
    # ray_cap: the batch budget only (26, 32, 39, 43, 51)
    "integrator.py:107:15-107:32:compare:Gt->GtE#0": SCENES_560,  # 26
    "integrator.py:108:27-108:44:binop:Mult->Div#0": SCENES_560,  # 32
    "integrator.py:111:75-111:76:constant:1->2#0": SCENES_560,  # 39
    "integrator.py:113:25-113:56:binop:Add->Sub#0": SCENES_560,  # 43
    "integrator.py:114:14-114:37:binop:Mult->Div#0": SCENES_560,  # 51
    # every hit counted as having a highlight: the dense path, S_s·x = +0 (112)
    "integrator.py:248:37-248:46:compare:Gt->GtE#0": SCENES_560,  # 112
    # points of factor 0 counted lit: their terms are f·… = +0 (118)
    "integrator.py:257:23-257:46:compare:Gt->GtE#0": SCENES_560,  # 118
    # reshape(3, -2): any negative size is the one inferred (169)
    "integrator.py:331:54-331:55:constant:1->2#0": SCENES_560,  # 169
    # constructor default the loader overrides (485); culling spheres larger (495, 757)
    "lights/area.py:34:84-34:87:constant:0.0->1.0#0": SCENES_560,  # 485
    "lights/area.py:47:72-47:75:constant:1.0->2.0#0": SCENES_560,  # 495
    "lights/spot.py:124:30-124:33:constant:0.0->1.0#0": SCENES_560,  # 757
    # one_ray_each's fast path never or always tried: the same rays (641, 647)
    "lights/base.py:81:64-81:89:compare:Eq->NotEq#0": SCENES_560,  # 641
    "lights/base.py:82:64-82:67:constant:1.0->2.0#0": SCENES_560,  # 647
    # the camera's stack rows beyond its depth hold 1 instead of −1: never read (372)
    "media.py:84:35-84:37:unary:USub->drop#0": SCENES_560,  # 372
    # culling masks for lights of 2 rays a point; shadow offsets once or per ray (207, 281)
    "shadows.py:48:76-48:77:constant:1->2#0": SCENES_560,  # 207
    "shadows.py:159:22-159:40:binop:Mult->Div#0": SCENES_560,  # 281
    # accuracy-only, bit for bit here: _light_side's margin terms at the roundoff scale
    # (299, 304) and its equality (316, measure zero)
    "shadows.py:209:19-209:28:dropcall:abs(x)->x#0": SCENES_560,  # 299
    "shadows.py:210:22-210:64:binop:Mult->Div#0": SCENES_560,  # 304
    "shadows.py:211:49-211:65:compare:Lt->LtE#0": SCENES_560,  # 316
    # a point light's direction at distance exactly 0 (measure zero) (667)
    "lights/point.py:17:24-17:29:compare:Gt->GtE#0": SCENES_560,  # 667
    # radius = falloff through the smoothstep: (c − cos_f)/0 is ±inf, clipped to 0 or 1,
    # and every such c is below (0) or at the radius (unchanged) (704; the range-end scenes
    # have radius = falloff = 0° and 90°)
    "lights/spot.py:43:11-43:24:compare:Gt->GtE#0": SCENES_560,  # 704
    # the below-the-plane side code −2 for −1: every use is a sign test (319)
    "shadows.py:211:68-211:69:constant:1->2#0": SCENES_560,  # 319
}

#: 99 (a reflected ray of weight exactly ``min_weight`` dropped) is live: it changes the
#: range-end scene of ``min_weight = 1`` and kr = 1 (27 pixels, by up to 0.18), none of
#: them judged.

#: Annotation mutants (479, 172, 200, 254): PEP 563, never evaluated.
ANNOTATIONS_560 = ("image.py:101:19-101:29:binop:BitOr->BitAnd#0",
                   "integrator.py:335:36-335:53:binop:BitOr->BitAnd#0",
                   "shadows.py:37:25-37:42:binop:BitOr->BitAnd#0",
                   "shadows.py:123:24-123:41:binop:BitOr->BitAnd#0")


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(HELDOUT_560))
def test_mutant_renders_its_scenes_bit_identically(key, scenes_r8):
    r6.assert_bit_identical(scenes_r8, key, HELDOUT_560[key])


@pytest.mark.parametrize("key", ANNOTATIONS_560)
def test_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    r6.r4.test_annotation_mutant_changes_only_an_unevaluated_annotation(key)


def test_no_legal_povray_radius_has_a_cosine_of_exactly_zero():
    """701 (``cos_r > 0`` → ``>=``): the branches differ only where cos(radius) is exactly
    0.0; radius ≤ 90° is enforced and cos(radians(90)) = 6.1e-17 > 0, so no legal radius
    reaches it (equivalent)."""
    assert math.cos(math.radians(90.0)) > 0.0
    below = np.nextafter(90.0, 0.0)
    assert math.cos(math.radians(below)) > math.cos(math.radians(90.0))


#: Validation mutants: key -> (a light table, the original's answer, the mutant's).
VALIDATION_560 = {
    # 514: seed-naive allowed on tubes and windows, refused on spheres (a legal scene)
    "lights/area.py:131:36-131:58:compare:NotEq->Eq#0":
        ({"type": "sphere", "center": [0, 0, 3], "radius": 0.5, "samples": 4,
          "strategy": "seed-naive"}, "loaded", "rejected lights[0].strategy"),
    # 521: samples = 1, the lower end of its range, refused (a legal scene)
    "lights/area.py:143:41-143:42:constant:1->2#0":
        ({"type": "sphere", "center": [0, 0, 3], "radius": 0.5, "samples": 1},
         "loaded", "rejected lights[0].samples"),
    # 541: the too-many-points message says n1/n2 instead of n1·n2: the same scenes load
    "lights/area.py:157:68-157:75:binop:Mult->Div#0":
        ({"type": "window", "center": [0, 0, 3], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
          "strategy": "grid", "grid": [300, 300]},
         "rejected lights[0].grid", "rejected lights[0].grid"),
    # 582: the parallel-axes test's scale 1e-12·|a1|·|a2| read 1e-12/|a1|·|a2|: nearly
    # parallel axes accepted (|a1 × a2| = 1e-12, against 1e-10 and 1e-14)
    "lights/area.py:213:47-213:73:binop:Mult->Div#0":
        ({"type": "window", "center": [0, 0, 3], "axis1": [100, 0, 0], "axis2": [1, 1e-14, 0],
          "strategy": "grid", "grid": [2, 2]},
         "rejected lights[0].axis2", "loaded"),
    # 599: the attenuation vector also under the magnitude rule, which its own range
    # [1e-12, 1e12] already implies: the same scenes load
    "lights/attenuation.py:13:78-13:83:constant:False->True#0":
        ({"type": "point", "position": [0, 0, 3], "attenuation": [1.0, 0.0, 1e-31]},
         "rejected lights[0].attenuation", "rejected lights[0].attenuation"),
    # 605: out-of-range coefficients accepted
    "lights/attenuation.py:17:22-17:67:binop:BitOr->BitAnd#0":
        ({"type": "point", "position": [0, 0, 3], "attenuation": [1.0, 0.0, 1e-13]},
         "rejected lights[0].attenuation", "loaded"),
}


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(VALIDATION_560))
def test_validation_mutant_changes_only_which_scenes_load(key, tmp_path):
    r6.assert_loads(key, *VALIDATION_560[key], tmp_path)
