"""speed-error's ball-lens caustic: the closed form, the skips, and a real reference series."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optics_checks.checks import _ball_lens as lens
from optics_checks.speed_error import SCENES, measure, write_html
from optics_checks.speed_error_caustics import CausticScene, Unsupported, render_caustic


@pytest.fixture(scope="module")
def small() -> CausticScene:
    return CausticScene("test-ball", pixels=60)


def test_the_caustic_scene_is_registered_with_the_oracle_as_its_prediction():
    sc = SCENES["ball-lens"]
    assert isinstance(sc, CausticScene) and sc.z_screen > lens.paraxial_focus(1.5, 1.0)
    pred = sc.prediction()
    assert pred == pytest.approx([lens.encircled_fraction(r, 1.5, sc.z_screen)
                                  for r in sc.radii])
    assert np.all(np.diff(pred) > 0) and pred[-1] < lens.direct_transmittance(1.5)


@pytest.mark.slow  # photon-mapping renders
def test_a_perfect_image_has_no_error_and_a_scaled_one_has(small):
    """An image whose every pixel carries the oracle's flux (rings between the radii) gives
    the predicted fractions; the same image 1 % brighter is off by 1 % of them."""
    px = 2 * small.half / small.pixels
    c = (np.arange(small.pixels) + 0.5) * px - small.half
    rho = np.hypot(*np.meshgrid(c, c))
    f = lambda r: lens.encircled_fraction(r, 1.5, small.z_screen, samples=20_000)  # noqa: E731
    edges = np.linspace(0.0, small.half * math.sqrt(2) + px, 200)
    ring = np.array([f(b) - f(a) for a, b in zip(edges[:-1], edges[1:], strict=True)])
    e = ring * math.pi / (math.pi * (edges[1:] ** 2 - edges[:-1] ** 2))  # E/E0 per ring
    img = np.repeat((e[np.searchsorted(edges, rho) - 1] * small.p0("photons"))[..., None], 3, 2)
    base = small.error(img, "photons")
    assert base < 0.01 * small.prediction().min()
    assert small.error(img * 1.01, "photons") > 0.008 * small.prediction().min() + base


@pytest.mark.parametrize("impl", ["cycles", "luxcore", "nosuch"])
def test_renderers_without_a_caustic_are_skipped_with_the_reason(small, impl):
    with pytest.raises(Unsupported):
        small.model(impl)
    s = measure(impl, small)
    assert s.skipped and not s.counts and s.slope() is None


def test_skips_are_rows_of_the_report(tmp_path, small):
    page = write_html(tmp_path, {"ball": [measure("cycles", small)]}, {"ball": False})
    assert "skipped: not expressed" in page.read_text(encoding="utf-8")


def test_the_reference_screen_alone_is_its_closed_form_p0():
    """The unobstructed screen (the ball moved behind it) reads kd·C = 1: the closed form
    the reference's caustic series is normalised by."""
    sc = CausticScene("t", pixels=8)
    d = sc.scene("photons", 1000)
    d["objects"][0]["center"] = [0.0, 0.0, 4.0]
    img = render_caustic("reference", d, 1000)
    assert img == pytest.approx(sc.p0("photons"), abs=1e-12)


@pytest.mark.slow  # photon maps at several counts
def test_the_reference_photon_map_converges_toward_the_closed_form(small):
    s = measure("reference", small, counts=[4000, 64000])
    assert s.model == "photons" and s.counts == [4000, 64000]
    assert s.rmse[1] < s.rmse[0] / 2
    assert all(w >= r > 0 for w, r in zip(s.process_s, s.render_s, strict=True))


def test_a_scene_every_renderer_skips_has_no_plot(tmp_path, small):
    from optics_checks.speed_error import plot

    assert plot("ball", [measure("cycles", small), measure("luxcore", small)],
                tmp_path / "p.png") is False
    assert not (tmp_path / "p.png").exists()
