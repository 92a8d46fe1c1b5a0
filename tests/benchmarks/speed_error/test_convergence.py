"""Convergence slopes of the tracer's multi-point lights (fast configuration).

Bounds are wide enough to be robust to the seeds and narrow enough to catch a broken
sampler: i.i.d. points converge as N^-0.5, stratified and Fibonacci points as N^-0.75
on a shadow edge and ~N^-1 on smooth integrands, the chapter's θ-uniform recipe levels
off (biased).
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks.speed_error import convergence as conv
from optics_checks import analytic


@pytest.fixture(scope="module")
def result():
    return conv.run_convergence(conv.QUICK)


@pytest.mark.parametrize("light", ["sphere", "window"])
@pytest.mark.parametrize("integrand", ["smooth", "horizon", "edge"])
@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_random_is_root_n(result, light, integrand):
    if integrand not in conv.RECEIVERS[light]:
        pytest.skip("no such integrand for this light")
    s = result.get(light, "random", integrand)
    assert -0.6 <= s.slope <= -0.4, s


@pytest.mark.parametrize("light", ["sphere", "window"])
@pytest.mark.parametrize("strategy", ["stratified", "fibonacci"])
@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_low_discrepancy_on_edge(result, light, strategy):
    assert result.get(light, strategy, "edge").slope <= -0.65


@pytest.mark.parametrize("light", ["sphere", "window"])
@pytest.mark.parametrize("strategy", ["stratified", "fibonacci"])
@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_low_discrepancy_on_smooth(result, light, strategy):
    assert result.get(light, strategy, "smooth").slope <= -0.85


@pytest.mark.parametrize("strategy", ["stratified", "fibonacci"])
@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_low_discrepancy_on_horizon(result, strategy):
    assert result.get("sphere", strategy, "horizon").slope <= -0.85


@pytest.mark.parametrize("integrand", ["horizon", "edge"])
@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_seed_naive_levels_off(result, integrand):
    s = result.get("sphere", "seed-naive", integrand)
    assert s.rmse_at(1024) > 0.5 * s.rmse_at(64)
    assert abs(s.bias[-1]) > 0.02  # converges to the wrong value


@pytest.mark.slow  # the QUICK convergence run (module fixture)
def test_grid_bias_reported_not_fitted(result):
    s = result.get("window", "grid", "smooth")
    assert np.isnan(s.slope)
    assert s.rmse[-1] > 0.01  # centre shading is not the chapter's average
    assert max(s.rmse_own_limit) < 1e-12  # but it is exact against its own limit
    e = result.get("window", "grid", "edge")
    assert e.rmse_own_limit[-1] < e.rmse_own_limit[0]


def test_estimator_matches_direct_sum():
    light = conv.make_light("sphere", "random", 37, seed=4)
    p = np.array([[0.5], [0.2], [0.0]])
    n = np.array([[0.0], [0.0], [1.0]])
    est = conv.estimate(light, p, n, np.array([True]))
    q = light.points
    w = q - p
    d = np.linalg.norm(w, axis=0)
    vis = conv.OCCLUDER.visible(np.repeat(p, q.shape[1], 1), q)
    direct = np.mean(analytic.attenuation((1, 0, 0.005), d) * np.maximum(0, w[2] / d) * vis)
    assert est[0] == pytest.approx(direct, rel=1e-12)


def test_seed_changes_points():
    a = conv.make_light("sphere", "stratified", 16, 0).points
    b = conv.make_light("sphere", "stratified", 16, 1).points
    assert not np.allclose(a, b)
    with pytest.raises(ValueError):
        conv.make_light("window", "grid", 10, 0)


def test_total_evaluations_counts_the_work():
    calls = []
    cfg = conv.ConvergenceConfig(n_max=4, seeds=2, fit_range=(1, 4))
    conv.run_convergence(cfg, progress=calls.append)
    assert len(calls) == conv.total_evaluations(cfg)
