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
