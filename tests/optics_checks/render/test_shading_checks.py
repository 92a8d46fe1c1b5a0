"""The shading-rule render checks: the lobe fit, partial weights, combinations, area lights.

The reference passing every render check is tested in test_render_checks.py. Here: the
estimators are exact where they should be, each perturbed reference breaking one shading
rule fails exactly its check among the whole render group, a centred supersampler (an
area-averaging renderer) passes them, POV-Ray passes them and Mitsuba passes what it can
express and skips the rest with the reason.
"""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_lobe as rl
from optics_checks.context import RunContext
from optics_checks.registry import select

SHADING = [c.name for c in select(["shading"])]


def test_the_shading_group_has_the_new_checks():
    assert set(SHADING) == {"render_highlight_lobe", "render_mirror_weight",
                            "render_transmission_filter", "render_ambient_lights",
                            "render_highlight_in_shadow", "render_area_light"}


# Estimators --------------------------------------------------------------------------

def test_lobe_fit_recovers_amplitude_and_exponent():
    x = np.linspace(0.8, 1.0, 200)
    p, sd, rms = rl.fit_lobe(x, 0.9 * x**37.0, np.full(200, 1e-9), 20.0)
    np.testing.assert_allclose(p, [0.9, 37.0], rtol=1e-9)
    assert np.all(sd > 0) and rms < 1e-3


def test_lobe_fit_tells_phong_from_blinn():
    """Phong's R·V on the check's own geometry: the fitted exponent is far from n."""
    nh = rl.n_dot_h(rl.VIEW, rl.W, rl.H)
    use = np.isfinite(nh) & (nh > 0.9)
    # R·V = 2(N·H)² − 1 when L, V, N are coplanar: the in-plane Phong lobe
    phong = 0.9 * np.maximum(2.0 * nh[use] ** 2 - 1.0, 0.0) ** 10.0
    p, _, _ = rl.fit_lobe(nh[use], phong, np.full(int(use.sum()), 1e-6), 10.0)
    assert p[1] > 30.0


def test_area_mean_quadrature_matches_scipy_and_its_error_is_small():
    light = {"type": "window", "center": [0.0, 0.0, 5.0], "axis1": [1.0, 0.0, 0.0],
             "axis2": [0.0, 1.0, 0.0]}
    p = np.array([[0.0, 0.0, 0.0]])
    mean, err = ra.mean_and_error(light, p, 16, 16)
    # the point below a small distant square: cos θ ≈ 1, mean of z/d over the square
    from scipy.integrate import dblquad

    exact, _ = dblquad(lambda v, u: 5.0 / np.sqrt(u * u + v * v + 25.0), -0.5, 0.5,
                       -0.5, 0.5, epsabs=1e-14, epsrel=1e-13)
    assert mean[0] == pytest.approx(exact, rel=1e-10)
    assert 0 < err[0] < 1e-4


def test_stratified_error_shrinks_with_more_cells():
    light = ra.LIGHTS["sphere"]
    p = ra.VIEW.floor_points(ra.W, ra.H)[ra.floor_mask()][:50]
    _, e16 = ra.mean_and_error(light, p, 4, 4)
    m, e256 = ra.mean_and_error(light, p, 16, 16)
    assert np.all(e256 < e16) and np.all(m > 0)
    assert ra.grid_shape(256) == (16, 16) and ra.grid_shape(64) == (8, 8)
    assert ra.grid_shape(257) == (1, 257)


def test_area_light_distances_equal_the_norm_formulation_bit_for_bit():
    """The check takes its distances by cdist, not norm over (…, 3) broadcasts: the same
    sqrt(Σ (q − p)²), so every prediction (and verdict) is the norm formulation's, exactly."""
    p = ra.VIEW.floor_points(2 * ra.W, 2 * ra.H).reshape(-1, 3)[::7]
    for light in ra.FIB_LIGHTS.values():
        pts = ra.fibonacci_points(light, np.array([[0.1, 0.7], [0.55, 0.05]]))
        v = pts[:, None, :, :] - p[None, :, None, :]
        d = np.linalg.norm(v, axis=-1)
        c0, c1, c2 = light["attenuation"]
        att = 1.0 / (c0 + c1 * d + c2 * d * d)
        want = (att * np.maximum(0.0, v[..., 2] / d)).mean(axis=-1)
        got = ra.fibonacci_floor(light, pts, p)
        assert got.shape == want.shape and np.array_equal(got, want)
    q = ra.VIEW.floor_points(ra.W, ra.H)
    a, b = np.asarray(ra.GRID_LIGHT["start"]), np.asarray(ra.GRID_LIGHT["end"])
    want = np.zeros(q.shape[:-1])
    for k in range(16):  # one grid point at a time, as the check once did
        v = a + (k / 15) * (b - a) - q
        dist = np.linalg.norm(v, axis=-1)
        t = ra.cf.sphere_distance(q, v / dist[..., None], ra.BALL_CENTER, ra.BALL_RADIUS)
        want += np.where(np.isfinite(t) & (t < dist), 0.0, 1.0 / 16)
    got = ra.grid_visibility(ra.GRID_LIGHT, q)
    assert 0.0 < got.min() < 1.0 and np.array_equal(got, want)


# Perturbed renderers -----------------------------------------------------------------

@pytest.mark.parametrize("control", rp.shading_controls(), ids=lambda c: c.name)
@pytest.mark.slow
def test_shading_control_fails_exactly_its_check(control, tmp_path, verdict_memo):
    results = run_checks(control, ["render"], ctx=RunContext(artifacts=tmp_path,
                                                             memo=verdict_memo))
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)
    for r in results:
        if r.name in failed:
            assert str(tmp_path) in r.message, r.message


@pytest.mark.slow  # renders of every shading check
def test_area_averaging_renderer_passes_the_shading_checks():
    results = run_checks(rp.Supersampled(4, centred=True), SHADING)
    for r in results:
        assert r.status == "passed", (r.name, r.message)


@pytest.mark.parametrize(("amount", "detected"), [(1.0001, False), (1.001, True)])
def test_exponent_threshold_brackets(amount, detected):
    """n × 1.001 is caught, n × 1.0001 is not (the box-filter allowance is 0.02 % at n = 10)."""
    (r,) = run_checks(rp.ExponentScaled(amount), ["render_highlight_lobe"])
    assert (r.status == "failed") is detected, r.message


# Real renderers ----------------------------------------------------------------------

@pytest.mark.slow
def test_povray_passes_the_shading_checks(povray):
    for r in run_checks(povray, SHADING):
        assert r.status == "passed", (r.name, r.message)


def test_mitsuba_passes_the_mirror_weight_and_skips_the_rest_with_reasons():
    pytest.importorskip("mitsuba", reason="Mitsuba 3 is the optional extra [mitsuba]")
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    got = {r.name: r for r in run_checks(MitsubaAdapter(), SHADING)}
    assert got["render_mirror_weight"].status == "passed", got["render_mirror_weight"].message
    assert "partial transparency" in got["render_transmission_filter"].message
    for name in ("render_highlight_lobe", "render_ambient_lights",
                 "render_highlight_in_shadow", "render_area_light"):
        assert got[name].status == "skipped" and "chapter shading" in got[name].message


@pytest.mark.slow  # renders
def test_controls_do_not_outlive_their_render():
    """The first perturbed render of a process must not leave its change behind (a module
    first imported inside the perturbation would keep the replacement)."""
    import subprocess
    import sys

    def statuses_in_a_fresh_process(first: str, then: str, check: str) -> list[str]:
        code = ("from optics_checks import run_checks\n"
                "from optics_checks.adapters import reference_perturbed as rp\n"
                f"a = run_checks(rp.{first}, [{check!r}])[0].status\n"
                f"b = run_checks(rp.{then}, [{check!r}])[0].status\n"
                "print(a, b)\n")
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              check=True).stdout.split()

    assert statuses_in_a_fresh_process("AmbientPerLight(1.0)", "AmbientPerLight(0.0)",
                                       "render_ambient_lights") == ["failed", "passed"]
    assert statuses_in_a_fresh_process("EtaScaled(1.001)", "ReflectionTilted(0.5)",
                                       "render_refraction_index") == ["failed", "passed"]
