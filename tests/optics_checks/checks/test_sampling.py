import numpy as np
import pytest
from scipy import stats

from optics_checks.checks.sampling import pooled_chi2, sidak_alpha


def test_cells_below_five_expected_are_pooled():
    expected = np.array([1.0, 1.0, 2.0, 2.0, 50.0, 50.0])
    observed = np.array([2, 0, 2, 2, 48, 52])
    chi2, dof, pooled = pooled_chi2(observed, expected)
    # pooled bins: (1 + 1 + 2 + 2 = 6, observed 6) and the two large cells
    assert pooled == 4 and dof == 2
    assert chi2 == pytest.approx(0 + 4 / 50 + 4 / 50)


def test_cells_with_nothing_expected_and_nothing_seen_are_skipped():
    chi2, dof, _ = pooled_chi2(np.array([0, 10, 10]), np.array([0.0, 10.0, 10.0]))
    assert chi2 == 0 and dof == 1


def test_pooled_statistic_matches_scipy_without_pooling():
    rng = np.random.default_rng(0)
    expected = np.full(100, 50.0)
    observed = rng.multinomial(5000, np.full(100, 0.01))
    chi2, dof, _ = pooled_chi2(observed, expected)
    ref = stats.chisquare(observed, expected)
    assert chi2 == pytest.approx(ref.statistic) and dof == 99


def test_sidak_level():
    assert sidak_alpha(0.01, 1) == pytest.approx(0.01)
    assert sidak_alpha(0.01, 6) == pytest.approx(1 - 0.99 ** (1 / 6))


def test_two_sided_chi2_rejects_a_too_good_fit():
    from optics_checks.checks.sampling import two_sided_chi2_p

    dof = 100
    assert two_sided_chi2_p(dof, dof) > 0.9
    assert two_sided_chi2_p(20.0, dof) < 1e-15  # far too uniform
    assert two_sided_chi2_p(300.0, dof) < 1e-15
    assert two_sided_chi2_p(stats.chi2.ppf(0.01, dof), dof) == pytest.approx(0.02)


def test_statistics_are_calibrated_under_the_null():
    # The moment statistics are standard normal / χ² for exact uniform samples: over 200
    # seeds at 10^4 samples, about 5 % of the |Z| exceed 1.96 (binomial 99.9 % range).
    from optics_checks.checks.sampling import (
        azimuth_statistic,
        cross_statistic,
        legendre_scores,
        sphere_statistics,
    )

    rng = np.random.default_rng(5)
    z_hits, az_p, cr_p = 0, [], []
    for _ in range(200):
        v = rng.standard_normal((10_000, 3))
        st = sphere_statistics(v)
        z_hits += sum(abs(z) > 1.96 for z in legendre_scores(st).values())
        az_p.append(stats.chi2.sf(*azimuth_statistic(st)))
        cr_p.append(stats.chi2.sf(*cross_statistic(st)))
    assert 5 <= z_hits <= 40  # 400 scores, 20 expected
    assert stats.kstest(az_p, "uniform").pvalue > 1e-3
    assert stats.kstest(cr_p, "uniform").pvalue > 1e-3


@pytest.mark.slow
def test_rejection_sampler_is_not_a_smooth_warp_but_passes_the_rest():
    from optics_checks import controls, run_checks

    res = {r.name: r for r in run_checks(controls.HashedRejectionSampler(), ["sampling"])}
    assert res["sampling_jacobian"].status == "skipped"
    assert "not a smooth warp" in res["sampling_jacobian"].message
    assert all(r.status == "passed" for n, r in res.items() if n != "sampling_jacobian")


@pytest.mark.parametrize("eps", [1e-3, -1e-3])
def test_jacobian_catches_a_smooth_bias_far_below_one_percent(eps):
    # Sensitivity sweep: a 0.1 % tilt (either sign) fails the deterministic Jacobian check
    # with a margin of orders of magnitude, where the statistical tests have no power.
    from optics_checks import controls, run_checks

    (res,) = run_checks(controls.biased("P2 tilt", eps), ["sampling_jacobian"])
    assert res.status == "failed" and res.worst_error / res.bound > 1e3
