"""The third round's rule-coverage scenes: a grid light across a tangent plane with a light
whose shadow rays all miss (``render_grid_tangent``), more media than a fixed stack holds
(``render_media_overlap``'s deep scene), a spot with its profile fields left out
(``render_spot_cone``'s defaults scene), a ray tree branching at every hit for 15 levels
(``render_branching_tree``). Each control fails exactly its check."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import run_checks, scenes
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_branching_tree as bt
from optics_checks.checks import render_grid_tangent as gt
from optics_checks.checks import render_media_overlap as mo
from optics_checks.checks import render_spot as sp

CHANGED = ["render_grid_tangent", "render_media_overlap", "render_spot_cone",
           "render_branching_tree"]


def test_reference_passes_the_changed_checks():
    got = {r.name: r for r in run_checks(ReferenceAdapter(), CHANGED)}
    assert all(r.status == "passed" for r in got.values()), {
        n: r.message for n, r in got.items()}


def test_grid_tangent_closed_form():
    assert gt.visibility() == 0.75  # the row at z = −½ of four equal rows is behind the plane
    p = gt.VIEW.floor_points(gt.W, gt.H).reshape(-1, 3)
    assert np.all(np.abs(p[:, :2]) < 1.0)  # every pixel sees the box top
    lo, mid, hi = (gt.predicted(p, k) for k in (-1.0, 0.0, 1.0))
    assert np.all(lo < mid) and np.all(mid < hi)
    assert np.max((hi - lo) / mid) < 1e-3  # the sphere light's interval is narrow
    # V = 1 (the straddling rows let through) is far outside the allowance
    assert np.min(np.abs(gt.KD * np.asarray(gt.TOP) * np.asarray(gt.GRID_COLOR)
                         * 0.25 * 0.2)) > 100 * np.max(hi - lo)


def test_deep_scene_nests_eight_and_touches_two():
    slabs, emitter, depth = mo.SCENES["deep"]
    spans = {m: (x - w / 2, x + w / 2) for m, _, x, w in slabs}
    s = [spans[f"s{k}"] for k in range(1, 9)]
    assert all(a[0] < b[0] and b[1] < a[1] for a, b in zip(s[:6], s[1:7], strict=True))
    assert s[7] == (8.0, 9.0) and s[6][0] < 8.0 and s[6][1] > 11.0
    assert spans["t1"][0] == spans["t2"][0] == 9.0  # both touch S8's far face
    assert spans["t2"][0] < spans["u"][0] and spans["u"][1] < spans["t2"][1]
    assert len(slabs) == 11 and emitter > s[0][1] and depth == 21  # 20 faces + 1
    assert mo.DEEP_T ** 2 / mo.DEEP_U == pytest.approx(0.6)


def test_spot_defaults_scene_leaves_the_profile_fields_out():
    light = sp.scene("povray", {})["lights"][0]
    assert not {"radius", "falloff", "tightness"} & set(light)
    cos_a = np.linspace(0.6, 1.0, 9)
    np.testing.assert_array_equal(sp.profile("povray", {}, cos_a),
                                  sp.profile("povray", sp.POVRAY_DEFAULTS, cos_a))


def test_branching_tree_programme():
    total, counts = bt.tree()
    assert counts[:4] == [1, 1, 2, 3] and counts[-1] == 2069 and sum(counts) == 4645
    # one slab, hand-summed: the bottom face (1), then the ray inside bouncing between the
    # faces: kt·kr^m at level m + 2, m = 0 … 13 (its refracted children leave: no hit)
    one = bt.SLABS
    try:
        bt.SLABS = 1
        assert bt.tree("surface")[0] == pytest.approx(
            1 + bt.KT * (1 - bt.KR ** 14) / (1 - bt.KR), rel=1e-12)
    finally:
        bt.SLABS = one
    assert bt.tree("object")[0] > bt.tree("surface")[0]  # leaving filters by 1, not kt


def test_branching_tree_scene_exceeds_the_reference_ray_cap(tmp_path):
    """Sixteen pixels' level 15 is more rays than the reference traces at once: the check
    reaches the generation split."""
    from reference_tracer import load_scene
    from reference_tracer.integrator import ray_cap

    cap = ray_cap(load_scene(scenes.write_scene(tmp_path / "t.toml", bt.scene())))
    assert bt.W * bt.H * bt.tree()[1][-1] > cap


@pytest.mark.parametrize("control", rp.coverage_controls(), ids=lambda c: c.name)
def test_coverage_control_fails_its_check_among_the_changed(control):
    failed = {r.name for r in run_checks(control, CHANGED) if not r.ok}
    assert failed == control.caught_by & set(CHANGED)  # later rounds' checks: the slow test


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.coverage_controls(), ids=lambda c: c.name)
def test_coverage_control_fails_exactly_its_check(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by


@pytest.mark.parametrize("k", [2, pytest.param(4, marks=pytest.mark.slow)])  # 4: 16 renders a pixel
def test_area_averaging_renderer_passes_the_new_scenes(k):
    for r in run_checks(rp.Supersampled(k, centred=True),
                        ["render_grid_tangent", "render_media_overlap",
                         "render_branching_tree"]):
        assert r.status == "passed", (r.name, r.message)


def test_float32_reference_passes_grid_tangent_media_and_tree():
    from optics_checks.adapters.reference32 import Reference32Adapter

    for r in run_checks(Reference32Adapter(), ["render_grid_tangent", "render_media_overlap",
                                               "render_branching_tree"]):
        assert r.status == "passed", (r.name, r.message)


@pytest.mark.slow  # real POV-Ray renders
def test_povray_passes_grid_tangent_the_spot_defaults_and_the_tree(povray):
    got = {r.name: r for r in run_checks(povray, CHANGED)}
    assert got["render_grid_tangent"].status == "passed", got["render_grid_tangent"].message
    assert got["render_spot_cone"].status == "passed", got["render_spot_cone"].message
    assert got["render_branching_tree"].status == "passed", got["render_branching_tree"].message
    assert got["render_media_overlap"].status == "skipped"
