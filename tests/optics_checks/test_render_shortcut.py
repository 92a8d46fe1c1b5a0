"""The render shortcut of the controls' tests (tests/render_shortcut.py): a control's render is
answered from a recorded reference render only where its rebound functions never ran, and
then it is the control's own render bit for bit; the verdicts of a control's render-group run
are those of a run without it."""

from __future__ import annotations

import cProfile
import dataclasses

import pytest
from render_shortcut import RenderShortcut, ShortcutMemo, eligible, site

from optics_checks import run_checks, scenes
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_grid_tangent as gt
from optics_checks.context import RunContext


def _scene(tmp_path, name, glass):
    mats = {"floor": scenes.material([1.0, 0.9, 0.8], kd=0.8),
            "ball": (scenes.material([1.0, 1.0, 1.0], kt=0.9, ior=1.5) if glass
                     else scenes.material([0.5, 0.5, 0.5], kd=0.5))}
    sc = scenes.scene(gt.VIEW.table(), scenes.image(10, 8, max_depth=3), mats,
                      [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
                       scenes.shape("sphere", [0.1, 0.1, 0.5], 0.4, mat="ball")],
                      [scenes.point_light([1.0, 1.0, 3.0], [1.0, 1.0, 1.0])])
    return scenes.write_scene(tmp_path / f"{name}.toml", sc)


def _active(shortcut, render, *args):
    shortcut.depth += 1
    try:
        return render(*args)
    finally:
        shortcut.depth -= 1


def test_the_site_of_a_rebinding_control_is_the_function_it_rebinds():
    from reference_tracer import optics

    originals, replacements = site(rp.EtaScaled())
    assert originals == {optics.refract.__code__}
    assert replacements and optics.refract.__code__ not in replacements


@pytest.mark.parametrize("control", [rp.PlaneNotSolid(), rp.Supersampled(2),
                                     rp.LightTurned(), rp.DepthOffset(1)],
                         ids=lambda c: c.name)
def test_a_control_changing_anything_but_functions_is_never_answered(control):
    # a class attribute set to a constant, a wrapped render, an edited scene
    assert not eligible(control) or site(control) is None


def test_an_unreached_scene_is_answered_and_equals_the_controls_own_render(tmp_path):
    plain, glass = _scene(tmp_path, "plain", False), _scene(tmp_path, "glass", True)
    shortcut, ref, ctl = RenderShortcut(), ReferenceAdapter(), rp.EtaScaled(1.01)
    shortcut.install(ref)
    shortcut.install(ctl)
    ref_plain = _active(shortcut, ref.render, str(plain), 10, 8)
    ref_glass = _active(shortcut, ref.render, str(glass), 10, 8)
    assert dataclasses.astuple(shortcut.stats) == (0, 2, 0)
    got_plain = _active(shortcut, ctl.render, str(plain), 10, 8)
    got_glass = _active(shortcut, ctl.render, str(glass), 10, 8)
    assert dataclasses.astuple(shortcut.stats) == (1, 2, 1)  # refract runs only for glass
    assert got_plain.tobytes() == ctl._render(str(plain), 10, 8).tobytes() == ref_plain.tobytes()
    assert got_glass.tobytes() == ctl._render(str(glass), 10, 8).tobytes()
    assert got_glass.tobytes() != ref_glass.tobytes()  # the control changes what it reaches
    got_plain[0, 0] = 7.0  # an answer is the caller's own array
    assert _active(shortcut, ctl.render, str(plain), 10, 8).tobytes() == ref_plain.tobytes()


def test_a_controls_render_that_ran_none_of_its_replacements_is_recorded(tmp_path):
    plain = _scene(tmp_path, "plain", False)
    shortcut, ctl, other = RenderShortcut(), rp.EtaScaled(1.01), rp.EtaScaled(1.02)
    shortcut.install(ctl)
    shortcut.install(other)
    first = _active(shortcut, ctl.render, str(plain), 10, 8)
    assert dataclasses.astuple(shortcut.stats) == (0, 1, 0)
    assert _active(shortcut, other.render, str(plain), 10, 8).tobytes() == first.tobytes()
    assert shortcut.stats.reused == 1


def test_outside_a_check_and_under_a_profiler_it_renders_for_real(tmp_path):
    plain = _scene(tmp_path, "plain", False)
    shortcut, ref = RenderShortcut(), ReferenceAdapter()
    shortcut.install(ref)
    ref.render(str(plain), 10, 8)  # not inside a memo's check
    assert dataclasses.astuple(shortcut.stats) == (0, 0, 0)
    prof = cProfile.Profile()
    prof.enable()
    try:
        _active(shortcut, ref.render, str(plain), 10, 8)
    finally:
        prof.disable()
    assert dataclasses.astuple(shortcut.stats) == (0, 0, 1)


def test_a_tracer_patched_around_a_run_is_neither_recorded_nor_answered(tmp_path, monkeypatch):
    from reference_tracer import optics

    plain = _scene(tmp_path, "plain", False)
    shortcut, ref = RenderShortcut(), ReferenceAdapter()
    shortcut.install(ref)
    shortcut.check_pristine()  # the names first seen
    monkeypatch.setattr(optics, "reflect", lambda d, n: d)
    shortcut.check_pristine()
    assert not shortcut.pristine
    _active(shortcut, ref.render, str(plain), 10, 8)
    assert dataclasses.astuple(shortcut.stats) == (0, 0, 0)
    monkeypatch.undo()
    shortcut.check_pristine()
    assert shortcut.pristine


def _verdicts(results):
    return [(r.name, r.status, r.ok, repr(r.worst_error), repr(r.bound)) for r in results]


#: The sample's checks: what the two controls fail, and checks they pass whose scenes they
#: reach and do not reach (refraction, highlights, mirrors, shadows, light totals).
SAMPLE_CHECKS = ["render_refraction_index", "render_tir_edge", "render_highlight_lobe",
                 "render_highlight_position", "render_reflection_direction",
                 "render_camera_in_glass", "render_light_total", "render_shadow_filter_product",
                 "render_oracle"]


@pytest.fixture(scope="module")
def recorded():
    """A verifying shortcut and its memo, after the reference's run of the sample."""
    shortcut = RenderShortcut(verify=True)
    memo = ShortcutMemo(shortcut)
    run_checks(ReferenceAdapter(), SAMPLE_CHECKS, ctx=RunContext(memo=memo))
    return shortcut, memo


@pytest.mark.slow
@pytest.mark.parametrize("control", [rp.EtaScaled, rp.PhongHighlight], ids=lambda c: c.__name__)
def test_a_controls_verdicts_are_those_of_a_run_without_the_shortcut(control, recorded):
    """Each answered render is also made for real and compared bit for bit (``verify``); the
    verdicts equal those of a run with neither memo nor shortcut."""
    shortcut, memo = recorded
    reused, verified = shortcut.stats.reused, shortcut.verified
    fast = run_checks(control(), SAMPLE_CHECKS, ctx=RunContext(memo=memo))
    assert shortcut.stats.reused > reused and shortcut.verified - verified == \
        shortcut.stats.reused - reused
    plain = run_checks(control(), SAMPLE_CHECKS)
    assert _verdicts(fast) == _verdicts(plain)
    assert [r.message for r in fast if r.ok] == [r.message for r in plain if r.ok]
    assert {r.name for r in fast if not r.ok} == control.caught_by & set(SAMPLE_CHECKS)
