"""The eleventh round's class scenes (render_area_light's pane, two-pixel and inside-the-ball
scenes, render_media_overlap's overlap-in-C scene, render_light_defaults' twins,
render_highlight_colour's metallic case), the
census survivors they were made for (docs/render-checks.md, "Rule coverage", eleventh
round).

The scene properties are asserted from the scenes themselves (no render); that each
control (``eleventh_round_controls``) fails exactly its check over the render group is
tested with the eighth round's, in test_class_scenes_r8.py."""

from __future__ import annotations

import numpy as np

from optics_checks import scenes
from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_light_defaults as rld
from optics_checks.checks import render_media_overlap as rmo
from reference_tracer.lights.base import POINTS_PER_RECORD
from reference_tracer.scene import parse_scene


def _pane_hits(view, w: int, h: int) -> np.ndarray:
    """Whether each pixel's centre camera ray (H, W) meets the pane."""
    d = view.rays(w, h)
    t = (ra.PANE_Z - view.position[2]) / d[..., 2]
    x = view.position[0] + t * d[..., 0]
    y = view.position[1] + t * d[..., 1]
    return ((t > 0) & (x >= ra.PANE_X[0]) & (x <= ra.PANE_X[1])
            & (y >= ra.PANE_Y[0]) & (y <= ra.PANE_Y[1]))


def test_pane_scenes_judge_both_sides_of_a_pane_no_camera_ray_meets():
    """The camera never sees the pane (its filter acts on shadow rays only); both sides of
    its shadow are judged; the 2 × 1 scene's pixels are one in the umbra, one judged outside
    it, and its light has a record of one point (17 = 16 + 1)."""
    for view, w, h in ((ra.VIEW, ra.W, ra.H), ra.PANE_TWO):  # every sub-pixel's ray too
        assert not _pane_hits(view, w * 16, h * 16).any()
    q = ra.VIEW.floor_points(ra.W, ra.H)
    keep = ra.pane_judged(ra.VIEW, ra.W, ra.H)
    behind = ra.pane_crossing(q) > 0
    assert (keep & behind).sum() >= 100 and (keep & ~behind).sum() >= 100
    view, w, h = ra.PANE_TWO
    q2 = view.floor_points(w, h)
    assert (ra.pane_crossing(q2) > 0).tolist() == [[True, False]]
    assert ra.pane_judged(view, w, h, ra.PANE_TWO_SUB, neighbours=False).tolist() == [
        [False, True]]
    assert ra.PANE_LIGHT["samples"] % POINTS_PER_RECORD == 1
    assert ra.PANE_LIGHT["attenuation"][1:] == [0.0, 0.0] != ra.PANE_LIGHT["attenuation"][:1]


def test_pane_filter_is_coloured_and_the_prediction_is_the_chapters():
    """S = kt·colour, not grey (a coloured transmittance row per channel); far from the
    pane the floor is the light as a point at its centre, A = 1/c."""
    s = ra.PANE_KT * np.asarray(ra.PANE_COLOR)
    assert len(set(s.tolist())) == 3
    q = np.array([[-3.0, 2.0, 0.0]])
    v = np.asarray(ra.PANE_LIGHT["center"]) - q[0]
    d = np.linalg.norm(v)
    want = ra.KD * np.asarray(ra.P) * 0.5 * (v[2] / d) / ra.PANE_LIGHT["attenuation"][0]
    np.testing.assert_allclose(ra.pane_floor(q)[0], want, rtol=1e-14)


def test_inside_scene_sees_only_the_ball_from_its_centre_with_a_grid_of_records():
    """The camera is at the opaque ball's centre, both lights are outside it, the grid
    window takes its documented default, more points than one record, and most pixels
    are judged."""
    c, r = ra.INSIDE_BALL
    assert tuple(ra.INSIDE[0].position) == tuple(c)
    for t in ra.INSIDE_LIGHTS:
        assert np.linalg.norm(np.asarray(t["center"]) - c) > r + ra.ONE_SIZE
    grid = next(t for t in ra.INSIDE_LIGHTS if t.get("strategy") == "grid")
    assert "grid" not in grid
    n1, n2 = scenes.GRID_DEFAULTS["window"]
    assert n1 * n2 > POINTS_PER_RECORD
    keep = ra.inside_judged()
    assert keep.sum() >= 0.9 * keep.size


def test_overlap_in_c_holds_the_overlap_inside_a_third_solid():
    """C contains B and A, which overlap; the eye is in air, so at x = 3 the ray is in
    three solids and leaves the middle one (B, entered second); lit iff sin θ0 < n_A/n_B,
    and every pixel lit with no refraction leaving C."""
    slabs = {m: (n, x - w / 2, x + w / 2) for m, n, x, w in rmo.SCENES["overlap_in_c"][0]}
    (_, a0, a1), (_, b0, b1), (n_c, c0, c1) = slabs["a"], slabs["b"], slabs["c"]
    assert c0 < b0 < a0 < b1 < a1 < c1 < rmo.SCENES["overlap_in_c"][1]
    assert rmo.VIEW.position[0] < c0 and n_c > 1.0
    n_a, n_b = rmo.OVERLAP
    sin0 = np.sqrt(1.0 - rmo.VIEW.rays(rmo.W, rmo.H)[..., 0] ** 2)
    lit = rmo.margin("overlap_in_c") > 0
    assert 0.2 < lit.mean() < 0.8
    assert np.all(sin0 * n_b / n_a < min(n_a, n_c))  # a stack left "in C" lights all


def test_sampling_twins_read_as_one_scene():
    """The twin with the sampling fields left out and the one writing the documented
    defaults load to the same light points (the reader's defaults are the docs')."""
    lights = [parse_scene(rld.twin_scene(explicit)).lights[0] for explicit in (False, True)]
    assert "samples" not in rld.twin_scene(False)["lights"][0]
    assert lights[0].strategy == lights[1].strategy == rld.SAMPLING_DEFAULTS["strategy"]
    np.testing.assert_array_equal(lights[0].points, lights[1].points)
    assert lights[0].points.shape[1] == rld.SAMPLING_DEFAULTS["samples"]


def test_metallic_highlight_case_has_a_zero_specular_channel():
    """render_highlight_colour's third case: plasticity 0, so S_s = ks·P, and P has a zero
    channel (the others > 0): S_s is zero in exactly one channel, as the reader loads it."""
    from optics_checks.checks import render_highlight as rh

    p, colour = rh.COLOUR_CASES[-1]
    assert p == 0.0 and sorted(c > 0 for c in colour) == [False, True, True]
    sc = rh.colour_scenes(None)["highlight_p0"]
    world = parse_scene(sc)
    s_s = world.objects[0].material.specular
    assert int(np.sum(np.asarray(s_s) > 0)) == 2
