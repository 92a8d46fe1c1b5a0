"""The Mitsuba 3 adapter: a real peer passes the suite, through Mitsuba's own functions only.

Needs the optional extra ``pip install -e '.[mitsuba]'``; the tests that call Mitsuba skip
with that reason where it cannot be installed. The convention-declaration tests do not need
Mitsuba and always run.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks._common import refraction_table
from optics_checks.protocol import ImplementationError, load_implementation

NON_RENDER = ["reflection", "snell", "tir", "energy", "sampling"]
NEEDS = "Mitsuba 3 is the optional extra [mitsuba]: pip install -e '.[mitsuba]'"


@pytest.fixture(scope="module")
def adapter():
    pytest.importorskip("mitsuba", reason=NEEDS)
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    return MitsubaAdapter()


@pytest.fixture(scope="module")
def results(adapter):
    return {r.name: r for r in run_checks(adapter, NON_RENDER)}


def _glass_rays(count: int = 64, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    n = rng.standard_normal((count, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = rng.standard_normal((count, 3))
    d -= (np.sum(d * n, axis=1, keepdims=True) + 0.5) * n  # toward the surface
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return d.astype(np.float32).astype(np.float64), n.astype(np.float32).astype(np.float64)


# -- a correct peer passes -----------------------------------------------------------------
def test_short_name_selects_the_scalar_float32_adapter(adapter):
    impl = load_implementation("mitsuba")
    assert type(impl) is type(adapter)
    assert impl.dtype is np.float32 and impl.variant == "scalar_rgb"


def test_mitsuba_passes_every_applicable_check(results):
    assert {n: r.message for n, r in results.items() if not r.ok} == {}
    skipped = {n for n, r in results.items() if r.status == "skipped"}
    assert skipped == {n for n in results if n.startswith("render_")}  # no render
    assert {"snell_oracle", "tir_condition", "fresnel_golden", "sampling_chi2"} <= set(results)


def test_grazing_cases_stay_on_the_incident_side_after_rounding():
    # The case that made tir_condition fail on Mitsuba: rounding a grazing d to float32
    # moved it across the surface, and Mitsuba (like pbrt) then swaps the indices.
    assert np.all(refraction_table("float32")["cos_i"] >= 0)
    assert len(refraction_table("float64")["d"]) > len(refraction_table("float32")["d"])


def test_float32_frame_rotation_is_what_flips_grazing_rays(adapter):
    # Documented finding: with Mitsuba's own float32 Frame3f, wi.z = dot(wi, n) of a ray
    # 1.8e-9 from grazing comes out -7.5e-9, so Mitsuba sees it from the other side.
    from optics_checks.adapters.mitsuba import MitsubaFrameAdapter

    out = run_checks(MitsubaFrameAdapter(), ["reflection", "snell", "tir", "energy"])
    assert {r.name for r in out if not r.ok} == {"tir_condition"}


# -- conventions ---------------------------------------------------------------------------
def test_mitsuba_index_matched_grazing_convention_is_declared_and_true(adapter):
    declared = adapter.conventions["fresnel_index_matched_grazing"]
    assert declared == 0.0
    assert adapter.fresnel(np.array([0.0, 0.5]), 1.0).tolist() == [declared, 0.0]
    assert adapter.fresnel(np.array([0.0]), 1 / 1.5)[0] == 1.0  # grazing, η ≠ 1: F = 1


class _PbrtGrazing(ReferenceAdapter):
    """pbrt-v4's FrDielectric: F = 1 at cos θi = 0 whatever η (also at η = 1)."""

    def fresnel(self, cos_i, eta):
        c = np.asarray(cos_i, dtype=np.float64)
        return np.where(c == 0.0, 1.0, super().fresnel(c, eta))


class _PbrtDeclared(_PbrtGrazing):
    conventions = {"fresnel_index_matched_grazing": 1.0}


class _Nonsense(ReferenceAdapter):
    conventions = {"fresnel_index_matched_grazing": 0.5}


def test_convention_is_accepted_either_way_and_only_reported():
    # Issue 13 item 6: the η = 1 grazing point is a 0/0 limit, accepted as 0 or 1 by every
    # check (the stability catalogue always did); the declaration only changes the report.
    for impl in (_PbrtGrazing(), _PbrtDeclared()):
        res = run_checks(impl, ["fresnel_golden"])[0]
        assert res.status == "passed" and "the pbrt (1) convention" in res.message
    liar = run_checks(type("Liar", (ReferenceAdapter,), {
        "conventions": _PbrtDeclared.conventions})(), ["fresnel_golden"])[0]
    assert liar.status == "passed" and "not the declared one" in liar.message
    bad = run_checks(_Nonsense(), ["fresnel_golden"])[0]
    assert bad.status == "error" and "must be one of" in bad.message


# -- every number comes from Mitsuba -------------------------------------------------------
def test_fresnel_values_come_from_mi_fresnel(adapter, monkeypatch):
    cos_i = np.linspace(0.0, 1.0, 9)
    before = adapter.fresnel(cos_i, 1 / 1.5)
    real = adapter.mi.fresnel
    monkeypatch.setattr(adapter.mi, "fresnel",
                        lambda c, e: (real(c, e)[0] + 0.25, *real(c, e)[1:]))
    np.testing.assert_array_equal(adapter.fresnel(cos_i, 1 / 1.5), before + 0.25)


def test_refraction_and_tir_come_from_mi_fresnel_and_mi_refract(adapter, monkeypatch):
    d, n = _glass_rays()
    t, tir = adapter.refract(d, n, 1 / 1.5)
    assert not tir.any()
    real = adapter.mi.fresnel
    # Mitsuba's TIR signal is cos_theta_t = 0: faking it makes every row TIR.
    monkeypatch.setattr(adapter.mi, "fresnel", lambda c, e: (1.0, 0.0, *real(c, e)[2:]))
    assert adapter.refract(d, n, 1 / 1.5)[1].all()
    monkeypatch.undo()
    monkeypatch.setattr(adapter.mi, "refract", lambda wi, c, e: adapter.mi.Vector3f(0, 0, -1))
    np.testing.assert_allclose(adapter.refract(d, n, 1 / 1.5)[0], -n, atol=1e-15)


def test_reflection_comes_from_mi_reflect(adapter, monkeypatch):
    d, n = _glass_rays()
    monkeypatch.setattr(adapter.mi, "reflect", lambda wi: adapter.mi.Vector3f(0, 0, 1))
    np.testing.assert_allclose(adapter.reflect(d, n), n, atol=1e-15)


def test_sphere_samples_come_from_mi_warp(adapter, monkeypatch):
    u = np.array([[0.0, 0.0], [0.0, 0.5], [0.25, 0.5]])
    # Mitsuba's mapping: z = 1 − 2 u.y, φ = 2π u.x.
    np.testing.assert_allclose(adapter.sample_sphere(u), [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
                               atol=1e-7)
    monkeypatch.setattr(adapter.mi.warp, "square_to_uniform_sphere",
                        lambda p: adapter.mi.Vector3f(0, 0, -1))
    assert adapter.sample_sphere(u).tolist() == [[0.0, 0.0, -1.0]] * 3


def test_conversions_match_mitsubas_own_world_space_functions(adapter):
    # mi.refract(wi, m, cos_theta_t, eta_ti) in world space against the adapter's
    # local-frame round trip: same directions to float32 accuracy, and eta inverted.
    mi = adapter.mi
    d, n = _glass_rays(16)
    t, _ = adapter.refract(d, n, 1 / 1.5)
    for i in range(len(d)):
        wi, m = mi.Vector3f(*(-d[i])), mi.Normal3f(*n[i])
        _, ct, _, eti = mi.fresnel(float(-d[i] @ n[i]), 1.5)
        np.testing.assert_allclose(np.array(mi.refract(wi, m, ct, eti)), t[i], atol=4e-7)


# -- intersect through Mitsuba's scene ------------------------------------------------------
SHAPES = (
    {"shape": "sphere", "center": [1.0, 0.0, 0.0], "radius": 1.5},
    {"shape": "disk", "center": [1.0, 2.0, 3.0], "normal": [0.3, -0.4, 0.8], "radius": 2.0},
    {"shape": "rectangle", "corner": [0.0, 0.0, 1.0], "edge1": [2.0, 0.0, 0.5],
     "edge2": [0.0, 3.0, 0.0]},
    {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [1.0, 1.0, 2.0], "radius": 0.7},
    {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [1.0, 1.0, 2.0], "radius": 0.7,
     "capped": False},
)

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: s["shape"] + str(s.get("capped", "")))
def test_intersect_places_mitsubas_shapes_like_the_scene_format(adapter, shape):
    rng = np.random.default_rng(0)
    o = rng.normal(size=(300, 3)) * 6
    d = rng.normal(size=(300, 3)) + [0.5, 0.5, 1.5] - o
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o, d = (a.astype(np.float32).astype(np.float64) for a in (o, d))
    got, want = adapter.intersect(shape, o, d), ReferenceAdapter().intersect(shape, o, d)
    assert np.array_equal(np.isfinite(got), np.isfinite(want)) and np.isfinite(want).sum() > 50
    hit = np.isfinite(want)
    np.testing.assert_allclose(got[hit], want[hit], rtol=1e-5, atol=1e-5)


def test_intersect_declines_shapes_mitsuba_lacks(adapter):
    from optics_checks.adapters.mitsuba import UnsupportedShape
    from optics_checks.registry import SkipCheck

    torus = {"shape": "torus", "center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 1.0,
             "minor_radius": 0.25}
    with pytest.raises(UnsupportedShape, match="no 'torus'") as err:
        adapter.intersect(torus, np.zeros((1, 3)), np.array([[1.0, 0.0, 0.0]]))
    assert isinstance(err.value, SkipCheck) and isinstance(err.value, NotImplementedError)


def test_stability_catalogue_applicable_families(adapter):
    from optics_checks.registry import all_checks

    names = {"stability_sphere", "stability_refraction", "stability_fresnel"}
    if not names <= {c.name for c in all_checks()}:
        pytest.skip("the stability catalogue is not registered in this checkout")
    out = run_checks(adapter, sorted(names))
    assert {r.name: r.message for r in out if r.status != "passed"} == {}


# -- without Mitsuba -----------------------------------------------------------------------
def test_missing_mitsuba_is_a_clear_load_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "mitsuba", None)  # import mitsuba -> ImportError
    with pytest.raises(ImplementationError, match=r"\.\[mitsuba\]"):
        load_implementation("mitsuba")
