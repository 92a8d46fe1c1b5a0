"""The fourth round's rule-coverage checks (docs/render-checks.md, "Rule coverage"): lights
with their optional fields left out, the eye's medium read from inside a solid, a total
reflection that keeps the medium, nine nested slabs, a grid light's one-point remainder
batch, one pixel's tree over the ray cap. Each control fails exactly its checks; centred
supersamplers pass."""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import run_checks, scenes
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import render_grid_remainder as gr
from optics_checks.checks import render_light_defaults as ld
from optics_checks.checks import render_pixel_tree as pt
from optics_checks.checks import render_tir_medium as tm

NEW = ["render_light_defaults", "render_eye_inner_solid", "render_grid_remainder",
       "render_tir_medium", "render_nested_nine", "render_pixel_tree"]


def test_reference_passes_the_new_checks():
    got = {r.name: r for r in run_checks(ReferenceAdapter(), NEW)}
    assert set(got) == set(NEW)
    assert all(r.status == "passed" for r in got.values()), {
        n: r.message for n, r in got.items()}


def test_light_defaults_scene_leaves_the_optional_fields_out():
    lights = ld.scene()["lights"]
    required = {"ambient": set(), "point": {"position"}, "directional": {"direction"},
                "spot": {"position", "direction", "profile"}, "sphere": {"center", "radius"}}
    assert [li["type"] for li in lights] == list(required)
    for li in lights:
        assert set(li) - {"type"} == required[li["type"]], li


def test_light_defaults_judges_pixels_on_both_sides_of_every_shadow_line():
    p = ld.VIEW.floor_points(ld.W, ld.H).reshape(-1, 3)
    keep = ld.judged_mask(p)
    for name, (x, _) in ld.shadow_lines().items():
        assert np.any(keep & (p[:, 0] < x)) and np.any(keep & (p[:, 0] > x)), name
    # a colour default of 2 in one channel moves every judged pixel by far more than the
    # interval and the allowance
    lo, hi = ld.predicted(p, -1.0), ld.predicted(p, 1.0)
    assert np.max(hi - lo) < 1e-3 * ld.KD


def test_grid_remainder_only_the_last_point_is_ever_filtered():
    p = gr.VIEW.floor_points(gr.W, gr.H).reshape(-1, 3)
    pts, w = gr.light_points()
    crossed = (p[:, None, 0] + pts[None, :, 0]) / 2.0 > gr.FILTER_X
    assert not crossed[:, :-1].any() and crossed[:, -1].any()
    assert len(pts) == 17 and w.sum() == pytest.approx(1.0)


def test_tir_medium_ring_stays_inside_the_image():
    for na, nb in tm.INDICES:
        m = tm.ring_margin(na, nb)
        lit = m > 0
        assert lit.any() and not (lit[0].any() or lit[-1].any() or lit[:, 0].any()
                                  or lit[:, -1].any())


def test_pixel_tree_splits_one_pixel_in_the_reference(tmp_path, monkeypatch):
    """The reach premise: the reference's generation of this one pixel exceeds its ray cap,
    so ``split`` gets a generation of a single pixel."""
    from reference_tracer import integrator, load_scene, render

    sc = load_scene(scenes.write_scene(tmp_path / "t.toml", pt.scene()))
    calls = []
    original = integrator.split

    def spy(g):
        calls.append((int(g.pixel.min()), int(g.pixel.max()), g.size))
        return original(g)

    monkeypatch.setattr(integrator, "split", spy)
    render(sc)
    assert calls and all(lo == hi == 0 for lo, hi, _ in calls)
    assert calls[0][2] > integrator.ray_cap(sc)


@pytest.mark.slow  # k² renders of every new scene
@pytest.mark.parametrize("k", [2, 4])
def test_centred_supersamplers_pass(k):
    got = run_checks(rp.Supersampled(k, centred=True), NEW)
    assert all(r.status == "passed" for r in got), {r.name: r.message for r in got}


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.defaults_controls() + rp.inner_solid_controls(),
                         ids=lambda c: c.name)
def test_control_fails_exactly_its_checks_over_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by
