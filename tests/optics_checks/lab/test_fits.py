"""The Snell and critical-angle fits: honest uncertainties, shrinking as 1/sqrt(rows)."""

from __future__ import annotations

import math
from importlib import resources

import numpy as np
import pytest

from optics_checks.lab.critical import fit_critical, read_critical
from optics_checks.lab.snell import SnellRow, fit_snell, read_snell, refraction_angle
from optics_checks.lab.synthetic import critical_rows, snell_rows

N_TRUE = 1.49
DATA = resources.files("optics_checks.lab") / "data"


def to_rows(rows, errors=True):
    out = []
    for k, r in enumerate(rows):
        s_i = math.radians(r["incidence_err_deg"]) if errors else math.radians(1.0)
        s_r = math.radians(r["refraction_err_deg"]) if errors else math.radians(1.0)
        ref = r["refraction_deg"]
        out.append(SnellRow(k + 1, k + 2, r["direction"], math.radians(r["incidence_deg"]),
                            None if ref is None else math.radians(ref), s_i, s_r))
    return out


def bench(rng, repeat=1):
    rows = snell_rows(N_TRUE, list(range(5, 55, 5)) * repeat, rng)
    rows += snell_rows(N_TRUE, [10, 20, 30, 40, 45, 50, 60] * repeat, rng, direction="out")
    return rows


@pytest.mark.slow
def test_pull_distribution_is_honest():
    pulls, chi2 = [], []
    for seed in range(200):
        res = fit_snell(to_rows(bench(np.random.default_rng(seed))), True)
        pulls.append((res.n - N_TRUE) / res.n_sigma)
        chi2.append(res.chi2_reduced)
    pulls = np.array(pulls)
    assert abs(pulls.mean()) < 0.5
    assert 0.6 <= pulls.std(ddof=1) <= 1.5
    assert 0.8 < np.mean(chi2) < 1.2  # the stated 0.5° errors are recovered


@pytest.mark.slow
def test_pull_without_uncertainty_columns():
    pulls = []
    for seed in range(100):
        res = fit_snell(to_rows(bench(np.random.default_rng(10_000 + seed)), errors=False),
                        False)
        assert res.sigma_scaled and res.chi2_reduced is None
        pulls.append((res.n - N_TRUE) / res.n_sigma)
    assert abs(np.mean(pulls)) < 0.5 and 0.6 <= np.std(pulls, ddof=1) <= 1.5


@pytest.mark.slow  # 40 synthetic fits
def test_sigma_shrinks_as_one_over_sqrt_rows():
    s1, s4 = [], []
    for seed in range(20):
        rng = np.random.default_rng(500 + seed)
        s1.append(fit_snell(to_rows(bench(rng)), True).n_sigma)
        s4.append(fit_snell(to_rows(bench(rng, repeat=4)), True).n_sigma)
    assert np.mean(s4) / np.mean(s1) == pytest.approx(0.5, rel=0.2)


def test_example_set_is_fitted_back_within_its_uncertainty():
    rows, given = read_snell(DATA / "snell_acrylic.csv")
    res = fit_snell(rows, given)
    assert given and not res.sigma_scaled
    assert abs(res.n - N_TRUE) < 2 * res.n_sigma
    assert res.outliers == []
    assert [r["flag"] for r in res.rows].count("tir") == 3
    theta_c = math.degrees(math.asin(1 / res.n))
    assert res.critical_deg == pytest.approx(theta_c)
    # σ_θc = σ_n / (n sqrt(n² − 1)), in degrees
    assert res.critical_sigma_deg == pytest.approx(
        math.degrees(res.n_sigma / (res.n * math.sqrt(res.n**2 - 1))))


def test_tir_rows_and_outliers_are_flagged():
    rows = snell_rows(N_TRUE, range(5, 55, 5), np.random.default_rng(7))
    rows[4]["refraction_deg"] += 3.5  # a misread protractor (7 sigma)
    rows.append({"incidence_deg": 30.0, "refraction_deg": None, "incidence_err_deg": 0.5,
                 "refraction_err_deg": 0.5, "direction": "out"})  # "TIR" far below θc
    rows.append({"incidence_deg": 60.0, "refraction_deg": None, "incidence_err_deg": 0.5,
                 "refraction_err_deg": 0.5, "direction": "out"})
    res = fit_snell(to_rows(rows), True)
    flags = {r["row"]: r["flag"] for r in res.rows}
    assert flags[5] == "outlier" and flags[11] == "tir-inconsistent" and flags[12] == "tir"
    assert res.outliers == [5, 11]
    assert res.tir_lower_bound == pytest.approx(1 / math.sin(math.radians(60.0)))


def test_refracted_out_rows_bound_n_from_above():
    # a refracted ray leaving at incidence 44° is only possible for n <= 1/sin 44° = 1.4396
    rows = snell_rows(1.40, [10, 20, 30, 44], np.random.default_rng(1), 0.1, 0.1, "out")
    res = fit_snell(to_rows(rows), True)
    assert res.out_upper_bound == pytest.approx(1 / math.sin(math.radians(rows[3]
                                                                           ["incidence_deg"])))
    assert res.n <= res.out_upper_bound
    assert not np.isnan(refraction_angle(math.radians(rows[3]["incidence_deg"]), res.n, "out"))


def test_given_n_is_not_fitted():
    rows, given = read_snell(DATA / "snell_acrylic.csv")
    res = fit_snell(rows, given, n_given=1.5)
    assert res.n == 1.5 and res.n_sigma is None and not res.fitted and res.dof == 14


@pytest.mark.slow  # 200 synthetic fits
def test_critical_fit_back_and_honest_sigma():
    pulls = []
    for seed in range(200):
        rng = np.random.default_rng(seed)
        rows = [(k + 1, k + 2, math.radians(r["critical_deg"]), math.radians(0.5))
                for k, r in enumerate(critical_rows(N_TRUE, 6, rng))]
        res = fit_critical(rows, True)
        pulls.append((res.n - N_TRUE) / res.n_sigma)
    assert abs(np.mean(pulls)) < 0.5 and 0.6 <= np.std(pulls, ddof=1) <= 1.5
    rows, given = read_critical(DATA / "critical_acrylic.csv")
    res = fit_critical(rows, given)
    assert abs(res.n - N_TRUE) < 2 * res.n_sigma
    # each row's n = 1/sin θc
    assert res.rows[0]["n_row"] == pytest.approx(1 / math.sin(rows[0][2]))
