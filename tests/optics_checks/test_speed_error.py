"""speed-error: the closed-form models, the slope fit, the subcommand's input errors, and one
real (reference) convergence series."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optics_checks import analytic
from optics_checks.cli import main
from optics_checks.speed_error import SCENES, Series, SoftShadowScene, measure, register


@pytest.fixture(scope="module")
def scene() -> SoftShadowScene:
    return SoftShadowScene("test-edge", camera_height=0.99, width=16, height=12, rows=(6,))


def test_physical_prediction_is_lambert_lit_and_zero_in_the_umbra(scene):
    """Far on the lit side the whole window is seen (Lambert's formula unclipped); in the
    umbra (x < −½ under the edge at height 1, window half-width ½ at 2) nothing is."""
    pts = scene.floor_points()[0]
    pred = scene.prediction("physical")[0]
    c, a = np.array(scene.window_centre), scene.window_size / 2
    square = c + np.array([[-a, -a, 0], [a, -a, 0], [a, a, 0], [-a, a, 0]])
    for p, v in zip(pts, pred, strict=True):
        if p[0] > 0.5 + 1e-9:
            assert v == pytest.approx(scene.albedo / math.pi
                                      * analytic.polygon_lambert(1.0, square, p, [0, 0, 1]),
                                      rel=1e-12)
        if p[0] < -0.5 - 1e-9:
            assert v == 0.0
    x = pts[:, 0]
    pen = np.abs(x) < 0.4
    assert np.any(pen) and np.all(np.diff(pred[pen]) > 0)  # brighter toward the lit side


def test_chapter_and_grid_models_are_different_limits(scene):
    """Both black in the umbra; elsewhere POV-Ray's rule (shading from the centre) is not
    the chapter's average, which is why each renderer is held to its own model."""
    chapter, grid = scene.prediction("chapter")[0], scene.prediction("grid")[0]
    umbra = scene.floor_points()[0][:, 0] < -0.5 - 1e-9
    assert np.any(umbra) and np.all(chapter[umbra] == 0) and np.all(grid[umbra] == 0)
    assert np.abs(chapter - grid).max() > 1e-3


def test_slope_is_the_log_log_fit():
    s = Series("x", "physical", counts=[4, 16, 64, 256],
               rmse=[0.1 / math.sqrt(n) for n in (4, 16, 64, 256)])
    assert s.slope() == pytest.approx(-0.5, abs=1e-12)
    assert Series("x", "physical", counts=[4], rmse=[0.1]).slope() is None


def test_scene_list_is_extensible():
    extra = register(SoftShadowScene("test-extra-scene"))
    try:
        assert SCENES["test-extra-scene"] is extra
    finally:
        del SCENES["test-extra-scene"]


@pytest.mark.parametrize("argv, field", [
    (["--impl", "nosuch"], "--impl 'nosuch'"),
    (["--impl", "reference", "--scene", "nosuch"], "--scene 'nosuch'")])
def test_bad_names_are_one_line_and_status_2(tmp_path, capsys, argv, field):
    assert main(["speed-error", *argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert field in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


@pytest.mark.slow  # renders at several sample counts
def test_reference_converges_toward_its_closed_form(scene):
    """The reference's stratified window light: the error falls with N, against the limit."""
    s = measure("reference", scene, counts=[4, 64])
    assert s.rmse[1] < s.rmse[0] / 3
    assert all(w >= r > 0 for w, r in zip(s.process_s, s.render_s, strict=True))
