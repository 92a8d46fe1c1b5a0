"""Render-level checks on the reference tracer; skipped until its renderer exists."""

import pytest


def _has_render() -> bool:
    try:
        from reference_tracer import render_file  # noqa: F401
    except ImportError:
        return False
    return True


needs_render = pytest.mark.skipif(not _has_render(),
                                  reason="reference_tracer.render_file is not available yet")


@pytest.mark.slow
@needs_render
@pytest.mark.parametrize("name", ["mirrors_image_count", "render_light_total",
                                  "render_filter_never_brightens",
                                  "render_attenuation_bounded"])
def test_reference_passes_render_checks(reference_results, name):
    r = reference_results[name]
    assert r.status == "passed", r.message


def test_render_checks_skip_without_render():
    from optics_checks import run_checks
    from optics_checks.controls import Float32Implementation

    results = run_checks(Float32Implementation(), ["render"])
    assert results and all(r.status == "skipped" for r in results)
    assert all("lacks render" in r.message for r in results)
