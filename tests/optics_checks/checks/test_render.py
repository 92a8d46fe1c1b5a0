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


class _Refusing:
    """The reference, raising ``exc`` instead of rendering the scene file named ``stem``."""

    def __new__(cls, stem: str, exc: Exception):
        from pathlib import Path

        from optics_checks.adapters.reference import ReferenceAdapter

        class Refusing(ReferenceAdapter):
            def render(self, scene_path, width, height):
                if Path(scene_path).stem == stem:
                    raise exc
                return super().render(scene_path, width, height)

        return Refusing()


@needs_render
def test_a_legal_scene_refused_fails_every_render_check():
    """The shared renderer (checks._imaging.render_all): a scene the implementation
    raises on is the check's failure, named with the exception, not an ``error``; the
    other scenes are still rendered."""
    from optics_checks import run_checks

    impl = _Refusing("many", ValueError("k coincident lights are not supported"))
    (res,) = run_checks(impl, ["render_light_total"])
    assert res.status == "failed", res.message
    assert res.counterexample == {"scene": "many", "raised": "ValueError",
                                  "reason": "k coincident lights are not supported"}
    assert res.message.startswith("many: the implementation raised ValueError on a legal "
                                  "scene")
    assert [(r["scene"], r["status"]) for r in res.scenes] == [("many", "failed")]


@needs_render
@pytest.mark.parametrize("kind,status", [("protocol", "error"), ("skip", "skipped")])
def test_a_protocol_error_or_a_skip_from_the_renderer_is_unchanged(kind, status):
    from optics_checks import run_checks
    from optics_checks.protocol import ProtocolError, SkipCheck

    exc = ProtocolError("wrong shape") if kind == "protocol" else SkipCheck("no export")
    (res,) = run_checks(_Refusing("one", exc), ["render_light_total"])
    assert res.status == status, res.message
