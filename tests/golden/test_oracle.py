"""The closed-form oracle of the masked golden cases: right where POV-Ray can tell, and
sensitive where the chapter's model and POV-Ray's differ."""

from __future__ import annotations

import ast
import inspect

import numpy as np
import pytest

from reference_tracer.compare import compare
from reference_tracer.povray import golden, golden_oracle
from reference_tracer.povray.golden_oracle import OracleError, oracle_image
from reference_tracer.povray.tolerances import contact_pixels

CASES = {c.name: c for c in golden.read_manifest().cases}
ROOT = golden.DEFAULT_ROOT


def _oracle(name):
    c = CASES[name]
    return oracle_image(ROOT / c.scene, c.width, c.height)


def _povray(name):
    return golden._read16(CASES[name].paths(ROOT)[1]) / 65535.0


@pytest.mark.parametrize("name", ["attenuation", "spot_hard", "shadow_one", "shadow_two"])
def test_oracle_matches_povray_on_exact_cases_it_models(name):
    """POV-Ray is an independent check of the oracle where the models coincide: lit and
    shadowed floors, a hard spot, camera rays through one and two transparent spheres.
    shadow_two's pixels within POV-Ray's distance tolerances are left out."""
    orc = _oracle(name)
    sel = orc.covered & ~contact_pixels(CASES[name].load(ROOT)).any
    cmp = compare(orc.image, _povray(name), sel)
    assert cmp.passed and cmp.max <= 1.0 / 65535.0 + 1e-12, cmp.report()
    assert cmp.compared >= 0.99 * orc.covered.size and orc.lit.sum() > 3000


@pytest.mark.parametrize("name", ["spot_linear", "attenuation_general", "filter_object"])
def test_oracle_departs_from_povray_where_the_masked_feature_acts(name):
    """Outside the POV-Ray mask the oracle sees the chapter's model, not POV-Ray's."""
    c = CASES[name]
    orc = _oracle(name)
    outside = orc.covered & ~golden.agreement_mask(c.load(ROOT), c.mask)
    assert not compare(orc.image, _povray(name), outside).passed


def test_oracle_refuses_what_it_does_not_model():
    c = CASES["torus_tangent"]
    with pytest.raises(OracleError, match=r"objects\[\d\]: shape 'torus'"):
        oracle_image(ROOT / c.scene, c.width, c.height)


def test_oracle_leaves_out_refracting_and_mirror_surfaces(tmp_path):
    text = (ROOT / CASES["shadow_one"].scene).read_text(encoding="utf-8")
    full = oracle_image(ROOT / CASES["shadow_one"].scene, 160, 120)
    assert full.covered.all()
    for extra in ("ior = 1.5", "kr = 0.5"):
        scene = tmp_path / "s.toml"
        scene.write_text(text.replace("kt = 0.8", f"kt = 0.8\n{extra}", 1), encoding="utf-8")
        orc = oracle_image(scene, 160, 120)
        seen = np.count_nonzero(~orc.covered)
        assert 500 < seen < 0.5 * orc.covered.size, (extra, seen)  # the sphere, only
    c = CASES["spot_povray"]
    with pytest.raises(OracleError, match=r"lights\[1\]"):
        oracle_image(ROOT / c.scene, c.width, c.height)


def test_oracle_is_independent_of_the_tracer():
    tree = ast.parse(inspect.getsource(golden_oracle))
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    imported |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    # safe_io is the shared reading layer (no tracer code): the oracle reads through it
    assert imported <= {"__future__", "math", "tomllib", "dataclasses", "pathlib", "numpy",
                        "safe_io", "warnings"}


@pytest.mark.slow
def test_masked_cases_compare_their_feature_pixels_with_the_oracle():
    for name in ("spot_linear", "attenuation_general", "filter_object"):
        r = golden.check_case(CASES[name], povray=False)
        assert r.passed, (name, r.problems)
        floor = golden.MIN_COMPARED_FRACTION * r.pixels
        assert r.comparison.compared >= floor and r.oracle_only >= floor, name
        assert r.oracle.passed, r.oracle.report()


def test_an_empty_mask_fails(monkeypatch):
    monkeypatch.setattr(golden, "agreement_mask",
                        lambda scene, kind: np.zeros((120, 160), dtype=bool))
    r = golden.check_case(CASES["spot_linear"], povray=False)
    assert not r.passed and any("fewer than" in p for p in r.problems), r.problems


def test_an_oracle_that_covers_nothing_fails(monkeypatch):
    real = golden.oracle_image

    def blind(path, width, height):
        o = real(path, width, height)
        o.covered[:] = False
        return o

    monkeypatch.setattr(golden, "oracle_image", blind)
    r = golden.check_case(CASES["attenuation_general"], povray=False)
    assert not r.passed and any("oracle covers 0 px" in p for p in r.problems), r.problems
