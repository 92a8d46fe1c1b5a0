"""Per-scene results of render checks: filled by the runner from what the check rendered
and what it saved as a failure diagnostic (no code in the checks)."""

from __future__ import annotations

import numpy as np

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.context import RunContext
from optics_checks.controls import MirroredCamera
from optics_checks.protocol import Subject
from optics_checks.registry import run_check, select
from optics_checks.results import Outcome


def _check(name):
    (chk,) = select([name])
    return chk


def test_a_failing_render_check_names_its_failing_scenes():
    r = run_check(_check("render_shadow_filter_product"), Subject(MirroredCamera()), 600,
                  RunContext())
    assert r.status == "failed"
    by = {e["scene"]: e for e in r.scenes}
    assert list(by) == ["shadow_1filter", "shadow_2filter"]  # rendered order
    assert by["shadow_1filter"]["status"] == "failed"
    assert "render_shadow_1filter-diagnostic.png" in by["shadow_1filter"]["message"]
    assert by["shadow_2filter"]["status"] == "passed"
    assert r.to_dict()["scenes"] == r.scenes  # plain data, into the JSON record


def test_a_diagnostic_is_matched_by_its_image_not_only_its_name():
    # the diagnostic stems (render_tir_prism_n1.66) do not end with the scene names (tir_n1.66)
    r = run_check(_check("render_tir_prism"), Subject(MirroredCamera()), 600, RunContext())
    assert r.status == "failed"
    assert {e["scene"]: e["status"] for e in r.scenes} == {"tir_n1.66": "failed",
                                                           "tir_n1.3": "failed"}


def test_a_passing_render_check_passes_every_scene_and_a_skip_has_none():
    ctx = RunContext()
    s = Subject(ReferenceAdapter())
    r = run_check(_check("render_shadow_filter_product"), s, 600, ctx)
    assert r.status == "passed"
    assert [(e["scene"], e["status"]) for e in r.scenes] == [("shadow_1filter", "passed"),
                                                             ("shadow_2filter", "passed")]
    # the next check starts with a clean slate, even when it reads cached renders
    r = run_check(_check("reflection_angle"), s, 600, ctx)
    assert r.scenes is None


def _ctx_with(rendered, judged=()):
    ctx = RunContext()
    for name in rendered:
        ctx.scene_rendered(name, np.zeros((2, 2, 3)) + len(name))
    for name, ok in judged:
        ctx.judge_scene(name, ok, worst_error=0.5, bound=0.1)
    return ctx


def test_take_scenes_rules():
    # a failed check that named no failing scene has no per-scene verdicts
    assert _ctx_with(["a", "b"]).take_scenes(False) is None
    assert _ctx_with(["a"]).take_scenes(None) is None  # skipped or error
    assert RunContext().take_scenes(True) is None  # rendered nothing
    got = _ctx_with(["a", "bb"], [("bb", False), ("bb", True)]).take_scenes(False)
    assert [(e["scene"], e["status"]) for e in got] == [("a", "passed"), ("bb", "failed")]
    assert got[1]["worst_error"] == 0.5  # a later pass does not hide the failure


def test_scene_of_prefers_the_image_then_the_name():
    ctx = _ctx_with(["x", "yy"])
    img = ctx.rendered["yy"]
    assert ctx.scene_of(img) == "yy"
    assert ctx.scene_of(img[..., 0]) == "yy"  # a view of it
    assert ctx.scene_of(img.copy()) == "yy"  # equal to it
    assert ctx.scene_of(np.ones((5, 5)), "check_x") == "x"
    assert ctx.scene_of(np.ones((5, 5)), "check_z") is None


def test_a_check_own_scenes_have_the_last_word():
    from optics_checks.registry import Check

    own = [{"scene": "s", "status": "failed", "worst_error": 1.0, "bound": 0.5, "message": "m"}]
    chk = Check("own_scenes", ("render",), frozenset(), "own scenes",
                lambda s: Outcome(False, scenes=own))
    r = run_check(chk, Subject(ReferenceAdapter()), 60, RunContext())
    assert r.scenes == own
