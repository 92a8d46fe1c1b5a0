"""The image-output checks (the implementation's own PNG files, decoded) and the reach
checks (a camera inside a medium, a grid light of more than 16 points).

Each wrong encoder fails exactly its image-output check, each reach control exactly its
check among the whole render group; the designed values are what the checks claim; the
reference (float64 and float32) and POV-Ray pass; Mitsuba skips with the reason.
"""

from __future__ import annotations

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import controls, run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.checks import render_camera_in_glass as cg
from optics_checks.checks import render_grid_light as gl
from optics_checks.checks import render_image_output as io
from optics_checks.files import srgb
from optics_checks.protocol import ProtocolError, Subject
from optics_checks.registry import all_checks

OUTPUT = ["render_png_encoding", "render_preview_encoding"]
REACH = ["render_camera_in_glass", "render_grid_light"]
NEW = OUTPUT + REACH


@pytest.mark.slow  # renders
def test_reference_passes_the_new_checks(reference):
    got = {r.name: r for r in run_checks(reference, NEW)}
    assert {n: (r.status, r.message) for n, r in got.items() if r.status != "passed"} == {}
    for name in NEW:  # per-scene results filled
        assert got[name].scenes and all(s["status"] == "passed" for s in got[name].scenes)


def test_float32_reference_passes_the_image_output_checks():
    from optics_checks.adapters.reference32 import Reference32Adapter

    for r in run_checks(Reference32Adapter(), OUTPUT):
        assert r.status == "passed", (r.name, r.message)


def test_only_the_image_output_checks_write_files():
    """An encoding control changes ``render_png``/``render_preview`` only: no other check
    asks for them, so failing exactly its check among these two is failing exactly it."""
    users = {c.name for c in all_checks() if c.requires & {"render_png", "render_preview"}}
    assert users == set(OUTPUT)
    for c in controls.ENCODING_NEGATIVE_CONTROLS:
        assert set(vars(c)) - {"__doc__", "__module__", "name", "output", "caught_by",
                               "curve", "offset", "scale", "clip", "order", "flip_rows",
                               "bits", "gamma"} == set()


@pytest.mark.parametrize("control", controls.ENCODING_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
@pytest.mark.slow  # a control's renders
def test_wrong_encoder_fails_exactly_its_check(control):
    results = run_checks(control(), OUTPUT)
    assert {r.name for r in results if not r.ok} == control.caught_by
    assert all(r.status == "failed" for r in results if not r.ok)


def test_the_configurable_encoder_is_correct_by_default():
    assert all(r.status == "passed" for r in run_checks(controls.WrongEncoding(), OUTPUT))


@pytest.mark.parametrize(("rule", "detected"), [
    ({"offset": 0.5 - 0.032}, True), ({"offset": 0.5 - 0.028}, False),
    ({"scale": 1 + 1e-6}, True), ({"scale": 1 + 3e-7}, False)])
def test_png_rounding_and_scale_thresholds(rule, detected):
    """Every value sits 0.03 steps or more from a half (but 0.5 itself): a rounding offset
    of 0.032 is caught, 0.028 is not; a scale of 1 + 1e-6 moves the top codes by 0.066
    steps, 1 + 3e-7 by 0.02."""
    impl = type("Rule", (controls.WrongEncoding,), rule)()
    (r,) = run_checks(impl, ["render_png_encoding"])
    assert (r.status == "failed") is detected, r.message


def test_designed_values_are_distinct_and_clear_of_the_half_steps():
    v = io.patch_values()
    assert np.unique(v).size == v.size
    over = v > 1.0
    assert over.any() and over.sum(axis=2).max() == 1  # one above 1 per pixel at most
    for bits, curve in ((16, lambda x: x), (8, srgb)):
        t = np.clip(curve(v), 0, 1) * ((1 << bits) - 1)
        frac = np.abs(t - np.floor(t) - 0.5)
        near = frac < 0.5 - 1e-9  # not an exact step
        # 0.03 steps or more from a half, but 0.5 (an exact half, and 0.016 in sRGB)
        assert np.all((frac[near] >= 0.03 - 1e-9) | (v[near] == 0.5))
    _, _, at_half = io.allowed(v, 16, lambda x: x, 2.0**-24)
    assert at_half.sum() == 1  # 0.5 only, even in float32


def test_patches_are_where_the_check_judges():
    """Each judged pixel's ray meets the wall inside its own patch, 1 px from its edge."""
    rr, cc = io.judged_pixels()
    pts = [io._corner_point(c, r) for r, c in zip(rr.ravel(), cc.ravel(), strict=True)]
    px = io.VIEW.project(np.asarray(pts), io.W, io.H)
    assert np.allclose(px, np.stack([cc.ravel(), rr.ravel()], axis=1), atol=1e-9)


def test_a_file_that_is_not_a_png_is_a_protocol_error(tmp_path):
    bad = tmp_path / "x.png"
    bad.write_bytes(b"not a png")
    with pytest.raises(ProtocolError, match="not a readable PNG"):
        io.decode(bad)

    class NoFile:
        def render_png(self, scene_path, width, height, path):
            return None

    with pytest.raises(ProtocolError, match="wrote no file"):
        Subject(NoFile()).render_png("s.toml", 2, 2, tmp_path / "none.png")


def test_camera_in_glass_prediction_is_the_critical_cone():
    m = cg.margin(2.0)
    d = cg.VIEW.rays(cg.W, cg.H)
    angle = np.degrees(np.arccos(d[..., 0]))
    assert np.array_equal(m > 0, angle < 30.0)  # asin(1/2)
    assert cg.judged_mask(m).sum() > 0.8 * m.size


def test_grid_light_has_more_than_16_points_and_a_coloured_penumbra():
    pts, w = gl.light_points()
    assert len(pts) == 48 and abs(w.sum() - 1.0) < 1e-15
    p = gl.VIEW.floor_points(gl.W, gl.H).reshape(-1, 3)
    v = gl.predicted(p, pts, w)
    ratio = v[:, 2] / v[:, 0]
    assert np.unique(np.round(ratio, 9)).size > 10  # a staircase of filter shares
    with pytest.raises(AssertionError):  # the capped grid predicts another image
        np.testing.assert_allclose(v, gl.predicted(p, *_capped(pts, w)))


def _capped(pts, w):
    keep = np.arange(48) % 16 < 5  # [3, 5]: another point set: just not the same image
    return pts[keep], w[keep] / w[keep].sum()


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.reach_controls(), ids=lambda c: c.name)
def test_reach_control_fails_exactly_its_check(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by


@pytest.mark.slow  # POV-Ray renders
def test_povray_passes_the_new_checks_it_can_express(povray):
    got = {r.name: r for r in run_checks(povray, NEW)}
    for name in ("render_png_encoding", *REACH):
        assert got[name].status == "passed", (name, got[name].message)
    assert got["render_preview_encoding"].status == "skipped"
    assert "lacks render_preview" in got["render_preview_encoding"].message


def test_mitsuba_skips_the_new_checks_with_reasons():
    pytest.importorskip("mitsuba", reason="Mitsuba 3 is the optional extra [mitsuba]")
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    got = {r.name: r for r in run_checks(MitsubaAdapter(), NEW)}
    assert all(r.status == "skipped" for r in got.values())
    assert "lacks render_png" in got["render_png_encoding"].message
    assert "Fresnel" in got["render_camera_in_glass"].message
    assert "chapter shading" in got["render_grid_light"].message


@pytest.mark.parametrize("k", [2, 4])
@pytest.mark.slow  # renders
def test_area_averaging_renderer_passes_the_reach_checks(k):
    for r in run_checks(rp.Supersampled(k, centred=True), REACH):
        assert r.status == "passed", (r.name, r.message)


def test_offset_scene_keeps_the_decoy_ball_out_of_every_camera_ray():
    """The decoy ball (centre −EYE_OFF, radius 0.5) lies behind every camera ray's first
    half unit in x: at x ≤ 0.5 a ray from the offset eye is above z = 2 − 0.5·max|d_z/d_x|."""
    d = cg.VIEW.rays(cg.W, cg.H)
    lowest = cg.EYE_OFF[2] - 0.5 * np.max(np.abs(d[..., 2] / d[..., 0]))
    assert lowest > -cg.EYE_OFF[2] + cg.DECOY_RADIUS
    obj = cg.scene(2.0, 2.5, offset=True)["objects"][-1]
    assert obj["shape"] == "sphere" and np.allclose(obj["center"], np.negative(cg.EYE_OFF))


@pytest.mark.slow
@pytest.mark.parametrize("control", (*controls.SPHERE_INSIDE_NEGATIVE_CONTROLS,
                                     *controls.DISK_SOLID_NEGATIVE_CONTROLS),
                         ids=lambda c: c.__name__)
def test_sphere_inside_control_fails_exactly_its_check_over_the_render_group(control,
                                                                             verdict_memo):
    failed, results = failed_over_render_group(control(), verdict_memo)
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)


@pytest.mark.parametrize(("k", "caught"), [(1.8, True), (1.7, False)])
def test_sphere_inside_smallest_detected_shift(k, caught):
    """The inside test about (1 − k)·c holds the offset eye iff 2·|2 − k| < 0.5 (k > 1.75)."""
    control = type("Shifted", (controls.SphereInsideMirrored,), {"k": k})()
    (r,) = run_checks(control, ["render_camera_in_glass"])
    assert (r.status == "failed") is caught, r.message


def test_disc_control_fails_the_disc_scene_by_its_error():
    """Taken for a solid, the clear disc is asked for an inside test it lacks."""
    (r,) = run_checks(controls.DiskTakenForASolid(), ["render_camera_in_glass"])
    assert r.status == "failed" and r.message.startswith("camera_in_glass_disc_n2"), r.message
    assert "NotImplementedError" in r.message, r.message


def test_a_disc_solid_with_an_empty_inside_fails_the_disc_scene_by_its_image():
    """Flagged closed and given an inside test (empty), the disc met from behind is left
    from n_g into the water: lit iff n_g·sin θ0 < 1, a smaller lit disc than predicted."""

    class EmptyInside(controls.DiskTakenForASolid):
        def render(self, scene_path, width, height):
            cls = self._shapes.SHAPES["disk"]
            cls.contains = lambda shape, p: np.zeros(p.shape[1], dtype=bool)
            try:
                return super().render(scene_path, width, height)
            finally:
                del cls.contains

    (r,) = run_checks(EmptyInside(), ["render_camera_in_glass"])
    assert r.status == "failed" and r.message.count("exceed the bound") == 1, r.message
    d = cg.VIEW.rays(cg.W, cg.H)
    sin0 = np.hypot(d[..., 1], d[..., 2])
    lit = int((sin0 < 1.0 / 2.5).sum())
    assert f"{lit} lit vs {int((cg.margin(2.0) > 0).sum())} predicted" in r.message, r.message
