"""The sub-pixel geometric render checks: estimators, three real renderers, perturbed controls.

The reference passing every render check is tested in test_render_checks.py (the group
includes these checks). Here: the estimators are exact where they should be, POV-Ray and
Mitsuba pass every applicable geometric check (no false alarm) and skip the others with
their reason, and each perturbed reference renderer fails exactly its checks.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.checks import _subpixel as sp
from optics_checks.context import RunContext
from optics_checks.registry import SkipCheck, select

pytestmark = pytest.mark.slow

GEOMETRY = [c.name for c in select(["geometry"])]
#: Geometric checks that need no chapter shading and no Fresnel-free glass.
PHYSICAL = ["render_pixel_sampling", "render_refraction_index", "render_reflection_direction",
            "render_recursion_depth"]


# Estimators --------------------------------------------------------------------------

def _edge_rows(edges: np.ndarray, width: int, point: bool, lit_right: bool = True,
               level=lambda x: 1.0) -> np.ndarray:
    cols = np.arange(width)[None, :]
    e = edges[:, None]
    frac = (cols > e).astype(float) if point else np.clip(cols + 0.5 - e, 0.0, 1.0)
    if not lit_right:
        frac = 1.0 - frac
    return frac * level(cols)


def test_area_sampled_edges_are_recovered_exactly():
    rng = np.random.default_rng(1)
    edges = rng.uniform(10, 20, 50)
    for lit_right in (True, False):
        img = _edge_rows(edges, 32, point=False, lit_right=lit_right)
        got = sp.edge_per_row(img, edges + rng.uniform(-0.4, 0.4, 50),
                              np.full(50, lit_right))
        np.testing.assert_allclose(got, edges, atol=1e-12)


def test_a_drifting_level_does_not_move_the_edge():
    edges = np.linspace(12.0, 14.0, 40)
    img = _edge_rows(edges, 32, point=False, level=lambda x: 0.8 + 0.01 * x)
    got = sp.edge_per_row(img, edges, np.ones(40, dtype=bool))
    np.testing.assert_allclose(got, edges, atol=1e-12)


def test_point_sampled_slanted_edge_averages_to_the_truth():
    edges = 10.0 + 0.1234567 * np.arange(240)
    img = _edge_rows(edges, 64, point=True)
    off = sp.offset_estimate(sp.edge_per_row(img, edges, np.ones(240, dtype=bool)), edges)
    assert abs(off.mean) < 0.01 < off.bound  # bound conservative, mean accurate
    shifted = sp.offset_estimate(sp.edge_per_row(img, edges, np.ones(240, dtype=bool)),
                                 edges + 0.125)
    assert abs(shifted.mean) > shifted.bound  # an eighth of a pixel is detected


def test_an_edge_missing_from_most_lines_is_reported_missing():
    edges = np.linspace(12.0, 14.0, 40)
    img = _edge_rows(edges, 32, point=False, lit_right=False)  # the other way round
    off = sp.offset_estimate(sp.edge_per_row(img, edges, np.ones(40, dtype=bool)), edges)
    assert math.isnan(off.mean)


def test_predicted_crossing_interpolates_a_single_sign_change():
    assert sp.predicted_crossing(np.array([-3.0, -1.0, 1.0, 3.0])) == pytest.approx(1.5)
    assert math.isnan(sp.predicted_crossing(np.array([-1.0, 1.0, -1.0])))
    assert math.isnan(sp.predicted_crossing(np.array([1.0, 2.0])))


def test_quadratic_peak_is_exact_and_affine_invariant():
    yy, xx = np.mgrid[0:11, 0:11].astype(float)
    f = -((xx - 5.3) ** 2) - 2 * (yy - 4.8) ** 2 + 0.5 * (xx - 5.3) * (yy - 4.8)
    pos, sd = sp.quadratic_peak(f, (5, 5), 1e-3)
    np.testing.assert_allclose(pos, [5.3, 4.8], atol=1e-9)
    np.testing.assert_allclose(sp.quadratic_peak(7.0 * f - 2.0, (5, 5))[0], pos, atol=1e-9)
    assert np.all(sd > 0)


# Real renderers ----------------------------------------------------------------------

def test_povray_passes_every_geometric_check(povray):
    results = run_checks(povray, GEOMETRY + ["render_highlight_colour"])
    for r in results:
        assert r.status == "passed", (r.name, r.message)
    colour = next(r for r in results if r.name == "render_highlight_colour")
    assert "p = 0.4 skipped" in colour.message and "plasticity" in colour.message


@pytest.fixture(scope="module")
def mitsuba_results():
    pytest.importorskip("mitsuba", reason="Mitsuba 3 is the optional extra [mitsuba]")
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    return {r.name: r for r in run_checks(MitsubaAdapter(), GEOMETRY
                                          + ["render_highlight_colour", "render_light_total"])}


@pytest.mark.parametrize("name", PHYSICAL)
def test_mitsuba_passes_the_physical_geometric_checks(mitsuba_results, name):
    r = mitsuba_results[name]
    assert r.status == "passed", r.message


@pytest.mark.parametrize(("name", "reason"), [
    ("render_highlight_position", "chapter shading"),
    ("render_highlight_colour", "chapter shading"),
    ("render_tir_edge", "Fresnel"),
    ("render_light_total", "kd/ks shading"),
])
def test_mitsuba_skips_what_it_cannot_express_with_the_reason(mitsuba_results, name, reason):
    r = mitsuba_results[name]
    assert r.status == "skipped" and reason in r.message, r.message


def test_mitsuba_translation_refuses_what_it_cannot_express():
    pytest.importorskip("mitsuba", reason="Mitsuba 3 is the optional extra [mitsuba]")
    from optics_checks.adapters import mitsuba_scene as ms

    # a legal scene (the default up, +z, would be parallel to this view), so that each
    # case is a skip of what Mitsuba cannot express, not the gate's refusal
    base = {"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0]},
            "image": {"max_depth": 3},
            "lights": [{"type": "ambient", "color": [1, 1, 1]}]}
    glow = {"color": [1, 0.5, 0], "ka": 1.0, "kd": 0.0, "ks": 0.0}
    ok = ms.scene_dict({**base, "materials": {"g": glow}, "objects": [
        {"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "g"}]}, 8, 6)
    assert ok["object0_0"]["emitter"]["radiance"]["value"] == [1.0, 0.5, 0.0]
    assert ok["integrator"]["max_depth"] == 3
    cases = [
        ({"m": {"kd": 0.8}}, "sphere", "kd/ks"),
        ({"m": {**glow}}, "cone", "cone"),
        ({"m": {"ka": 0, "kd": 0, "ks": 0, "kt": 0.5, "ior": 1.5}}, "sphere", "partial"),
        ({"m": {"ka": 0, "kd": 0, "ks": 0, "kt": 1, "kr": 0.1, "ior": 1.5}}, "sphere",
         "kr and kt"),
    ]
    for mats, shape, words in cases:
        obj = ({"shape": shape, "center": [0, 0, 0], "radius": 1, "material": "m"}
               if shape == "sphere" else
               {"shape": shape, "base": [0, 0, 0], "apex": [0, 0, 1], "radius": 1,
                "material": "m"})
        with pytest.raises(SkipCheck, match=words):
            ms.scene_dict({**base, "materials": mats, "objects": [obj]}, 8, 6)


# Perturbed renderers -----------------------------------------------------------------

@pytest.mark.parametrize("control", rp.controls(), ids=lambda c: c.name)
def test_perturbed_renderer_fails_exactly_its_checks(control, tmp_path, verdict_memo):
    ctx = RunContext(artifacts=tmp_path, memo=verdict_memo)  # failures save images there
    results = run_checks(control, list(control.runs_on), ctx=ctx)
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)  # not "error"
    for r in results:
        if r.name in failed and r.name in GEOMETRY:
            assert str(tmp_path) in r.message, r.message


def test_replaced_functions_are_restored():
    from reference_tracer import optics

    orig = optics.reflect
    with rp.replaced(orig, lambda d, n: d):
        assert optics.reflect is not orig
    assert optics.reflect is orig


def test_a_tracer_module_imported_inside_the_block_is_restored_too():
    """A module first imported while a function is replaced binds the replacement (``from
    .optics import refract``); it must not keep it for every later render of the process."""
    import sys
    import types

    from reference_tracer import optics

    orig = optics.refract
    late = types.ModuleType("reference_tracer._late_import_probe")
    try:
        with rp.replaced(orig, lambda d, n, eta: d):
            late.refract = optics.refract  # what its import would bind, inside the block
            sys.modules[late.__name__] = late
        assert late.refract is orig and optics.refract is orig
    finally:
        sys.modules.pop(late.__name__, None)
