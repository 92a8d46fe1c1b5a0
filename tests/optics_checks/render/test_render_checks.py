"""The render-physics checks: the reference and POV-Ray pass, each negative control fails
exactly the checks written for it, and failures leave their artefacts where asked."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.context import RunContext
from optics_checks.registry import select

pytestmark = pytest.mark.slow

#: Render checks run on POV-Ray in the test suite (the CLI runs all of them): one scene
#: family each, about 14 POV-Ray runs (~0.8 s each, mostly start-up).
POVRAY_SUBSET = ("render_shadow_filter_product", "render_inverse_square_cosine",
                 "render_attenuation_fit", "render_spot_cone", "render_spot_chapter_profile",
                 "render_penumbra", "render_tir_prism", "render_light_total")

RENDER_CHECKS = [c.name for c in select(["render"])]
NEW_CHECKS = ["render_shadow_filter_product", "render_inverse_square_cosine",
              "render_attenuation_fit", "render_spot_cone", "render_spot_chapter_profile",
              "render_penumbra", "render_tir_prism", "render_energy_bound",
              "render_lights_off_black"]


@pytest.fixture(scope="module")
def povray_results(povray):
    return {r.name: r for r in run_checks(povray, list(POVRAY_SUBSET))}


def test_render_group_holds_the_new_checks():
    assert set(NEW_CHECKS) <= set(RENDER_CHECKS)
    assert "mirrors_image_count" in RENDER_CHECKS


@pytest.mark.parametrize("name", RENDER_CHECKS)
def test_reference_passes_every_render_check(reference_results, name):
    r = reference_results[name]
    assert r.status == "passed", r.message


@pytest.mark.parametrize("name", POVRAY_SUBSET)
def test_povray_passes_or_skips_with_the_exporters_reason(povray_results, name):
    r = povray_results[name]
    if name == "render_spot_chapter_profile":  # the linear profile has no exact export
        assert r.status == "skipped"
        assert "linear spotlight profile" in r.message
    else:
        assert r.status == "passed", r.message


@pytest.mark.parametrize("control", controls.RENDER_NEGATIVE_CONTROLS, ids=lambda c: c.__name__)
def test_render_negative_control_fails_exactly_its_checks(control, tmp_path, verdict_memo):
    ctx = RunContext(artifacts=tmp_path, memo=verdict_memo)  # failures save images there
    results = run_checks(control(), ["render"], ctx=ctx)
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)  # not "error"
    # every failure saved its image and an annotated diagnostic, and said where
    for r in results:
        if r.name in failed:
            assert str(tmp_path) in r.message, r.message
    assert list(tmp_path.glob("*-diagnostic.png")) and len(list(tmp_path.glob("*.png"))) % 2 == 0


class _DeclaresSurface(ReferenceAdapter):
    """The reference, declaring POV-Ray's per-surface filtering (it supports both)."""

    conventions = {"shadow_filter": "surface"}


class _DeclaresObjectRendersSurface(ReferenceAdapter):
    """Declares the default per-object filtering but filters per surface crossing."""

    def __init__(self):
        super().__init__()
        inner = self.render

        def render(path, width, height):
            return controls._WrappedRender.edited(
                inner, path, width, height,
                lambda sc: {**sc, "shading": {"filter": "surface"}})

        self.render = render


def test_shadow_check_holds_each_declared_convention(tmp_path, monkeypatch):
    ctx = RunContext(artifacts=tmp_path)  # where failures save their images
    ok = run_checks(_DeclaresSurface(), ["render_shadow_filter_product"], ctx=ctx)[0]
    assert ok.status == "passed", ok.message
    assert "convention 'surface'" in ok.message
    bad = run_checks(_DeclaresObjectRendersSurface(), ["render_shadow_filter_product"],
                     ctx=RunContext(artifacts=tmp_path))[0]
    assert bad.status == "failed"
    assert (tmp_path / "reference_tracer-render_shadow_1filter-diagnostic.png").exists()


def test_unknown_declared_convention_is_an_error():
    class Odd(ReferenceAdapter):
        conventions = {"shadow_filter": "twice"}

    r = run_checks(Odd(), ["render_shadow_filter_product"])[0]
    assert r.status == "error" and "shadow_filter" in r.message


def test_checks_report_measured_prediction_and_tolerance(reference_results):
    msg = reference_results["render_penumbra"].message
    assert "width 1.0000 vs" in msg and "1 px" in msg and "stated grid error" in msg
    msg = reference_results["render_attenuation_fit"].message
    assert "fitted [0.5" in msg and "±" in msg
    msg = reference_results["render_tir_prism"].message
    assert "θc = 37.043°" in msg and "predicted" in msg


def test_lights_off_renders_exactly_black(reference_results):
    r = reference_results["render_lights_off_black"]
    assert r.status == "passed" and r.worst_error == 0.0


def test_render_checks_skip_without_render():
    results = run_checks(controls.Float32Implementation(), NEW_CHECKS)
    assert all(r.status == "skipped" and "lacks render" in r.message for r in results)


def test_povray_adapter_renders_the_linear_image(povray):
    from optics_checks.checks import render_falloff
    from optics_checks.checks._imaging import render_all
    from optics_checks.protocol import Subject

    s = Subject(povray)
    img = render_all(s, {"q": render_falloff.scene((0.5, 0.0, 1.0))})["q"]
    assert img.shape == (render_falloff.H, render_falloff.W, 3)
    q = img * 65535
    assert np.allclose(q, np.round(q), atol=1e-6)  # 16-bit steps, linear (no gamma)
    assert np.abs(img - render_falloff.predicted((0.5, 0.0, 1.0))).max() <= 0.5 / 65535 + 1e-6
