"""Uniform sphere sampling: Pearson chi-square on an equal-area grid and the z² moment test.

Both follow Mitsuba 3's ``ChiSquareTest`` (docs/verification-methods.md §1.1): the (φ, cos θ)
parameterisation is equal-area, so a uniform sampler has the same expected count in each
of the 50 × 101 cells; cells expected below 5 are pooled; the significance α = 0.01 is
Šidák-corrected over every p-value the registered suite computes, and the seeds are fixed,
so a run is reproducible and its false-alarm rate is at most α.

Bare § numbers in this module refer to docs/verification-methods.md.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from ..protocol import Subject
from ..registry import check, statistical_test_count
from ..results import Outcome, combine, worst_case

#: Family-wise significance level of the whole run.
ALPHA = 0.01
#: Cells in φ and in cos θ (Mitsuba's default: 50 × 101; 101 is odd so that no cell edge
#: sits exactly on the equator).
PHI_BINS, Z_BINS = 50, 101
CHI2_SAMPLES = 1_000_000
CHI2_SEEDS = (1, 2, 3)
MIN_EXPECTED = 5.0
#: The moment test needs ~190 samples against the θ-uniform sampler at α = 1e-6 (§5).
MOMENT_SAMPLES = 100_000
MOMENT_SEEDS = (11, 12, 13)
#: Unit-length tolerance of a sample, in units of the unit roundoff.
C_UNIT = 16.0


def sidak_alpha(alpha: float = ALPHA, tests: int | None = None) -> float:
    """Per-test level ``1 − (1 − α)^(1/m)``, ``m`` = p-values of the registered suite."""
    m = statistical_test_count() if tests is None else tests
    return 1.0 - (1.0 - alpha) ** (1.0 / m)


def pooled_chi2(observed: np.ndarray, expected: np.ndarray, min_expected: float = MIN_EXPECTED
                ) -> tuple[float, int, int]:
    """Pearson statistic with low-expectation cells pooled (Mitsuba ``math::chi2``).

    Cells are sorted by expected count; those below ``min_expected`` are accumulated into
    a pooled cell until it reaches ``min_expected``. Cells with both counts 0 are skipped.

    Returns
    -------
    chi2 : float
    dof : int
        Number of bins used minus 1.
    pooled : int
        Number of cells that were pooled.
    """
    order = np.argsort(expected, kind="stable")
    obs, exp = observed[order].astype(np.float64), expected[order].astype(np.float64)
    chi2, bins, pooled = 0.0, 0, 0
    acc_o = acc_e = 0.0
    low = exp < min_expected
    for o, e in zip(obs[low], exp[low], strict=True):
        if o == 0 and e == 0:
            continue
        acc_o += o
        acc_e += e
        pooled += 1
        if acc_e >= min_expected:
            chi2 += (acc_o - acc_e) ** 2 / acc_e
            bins += 1
            acc_o = acc_e = 0.0
    if acc_e > 0:
        chi2 += (acc_o - acc_e) ** 2 / acc_e
        bins += 1
    o, e = obs[~low], exp[~low]
    chi2 += float(np.sum((o - e) ** 2 / e))
    bins += int(o.size)
    return chi2, bins - 1, pooled


def _samples(s: Subject, seed: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    u = np.random.default_rng(seed).random((count, 2))
    u = np.minimum(s.exact(u), np.nextafter(1.0, 0.0, dtype=s.dtype))  # stay in [0, 1)
    return u, s.sample_sphere(u)


def _domain(s: Subject, u: np.ndarray, v: np.ndarray, seed: int) -> Outcome:
    """Hard failure for samples that are not finite unit vectors (outside the domain)."""
    length = np.linalg.norm(v, axis=1)
    err = np.where(np.isfinite(length), np.abs(length - 1.0), np.inf)
    out = worst_case(err, C_UNIT * s.u, {"u": u, "v": v}, "||v| − 1|")
    if out.counterexample is not None:
        out.counterexample["seed"] = seed
    return out


@check("sampling_chi2", "sampling", {"sample_sphere"},
       "Pearson chi-square on a 50 x 101 equal-area (φ, cos θ) grid, 10^6 samples per seed, "
       "Šidák-corrected α = 0.01", statistical_tests=len(CHI2_SEEDS))
def sampling_chi2(s: Subject) -> Outcome:
    alpha = sidak_alpha()
    cells = PHI_BINS * Z_BINS
    expected = np.full(cells, CHI2_SAMPLES / cells)  # uniform density on an equal-area grid
    parts = []
    for seed in CHI2_SEEDS:
        u, v = _samples(s, seed, CHI2_SAMPLES)
        dom = _domain(s, u, v, seed)
        if not dom.passed:
            parts.append(dom)
            continue
        w = v / np.linalg.norm(v, axis=1, keepdims=True)
        phi = np.arctan2(w[:, 1], w[:, 0])
        iphi = np.clip(((phi + np.pi) / (2 * np.pi) * PHI_BINS).astype(np.int64), 0, PHI_BINS - 1)
        iz = np.clip(((w[:, 2] + 1.0) / 2.0 * Z_BINS).astype(np.int64), 0, Z_BINS - 1)
        observed = np.bincount(iphi * Z_BINS + iz, minlength=cells)
        chi2, dof, pooled = pooled_chi2(observed, expected)
        if dof < 1:
            parts.append(Outcome(False, message="fewer than 1 degree of freedom"))
            continue
        p = float(stats.chi2.sf(chi2, dof))
        critical = float(stats.chi2.isf(alpha, dof))
        worst = int(np.argmax((observed - expected) ** 2 / expected))
        cex = {"seed": seed, "chi2": chi2, "dof": dof, "p_value": p, "alpha_sidak": alpha,
               "pooled_cells": pooled, "worst_cell_phi_bin": worst // Z_BINS,
               "worst_cell_cos_theta_bin": worst % Z_BINS,
               "worst_cell_observed": int(observed[worst]),
               "worst_cell_expected": float(expected[worst])}
        ok = np.isfinite(p) and p >= alpha
        parts.append(Outcome(bool(ok), chi2 / dof, critical / dof, cex, CHI2_SAMPLES,
                             f"chi2/dof = {chi2 / dof:.4g}, p = {p:.3g} "
                             f"({'≥' if ok else '<'} α' = {alpha:.3g}; seed {seed})"))
    return combine(*parts)


@check("sampling_z2_moment", "sampling", {"sample_sphere"},
       "E[z²] = 1/3 (Var z² = 4/45), 10^5 samples per seed, two-sided z-test at the Šidák α",
       statistical_tests=len(MOMENT_SEEDS))
def sampling_z2_moment(s: Subject) -> Outcome:
    alpha = sidak_alpha()
    critical = float(stats.norm.isf(alpha / 2))
    parts = []
    for seed in MOMENT_SEEDS:
        u, v = _samples(s, seed, MOMENT_SAMPLES)
        dom = _domain(s, u, v, seed)
        if not dom.passed:
            parts.append(dom)
            continue
        z2 = (v[:, 2] / np.linalg.norm(v, axis=1)) ** 2
        mean = float(np.mean(z2))
        score = abs(mean - 1 / 3) / np.sqrt(4 / 45 / MOMENT_SAMPLES)
        p = float(2 * stats.norm.sf(score))
        ok = bool(score <= critical)
        parts.append(Outcome(ok, float(score), critical,
                             {"seed": seed, "mean_z2": mean, "expected": 1 / 3, "p_value": p,
                              "alpha_sidak": alpha}, MOMENT_SAMPLES,
                             f"mean z² = {mean:.5f} (1/3 expected), |Z| = {score:.3g}, "
                             f"p = {p:.3g}"))
    return combine(*parts)
