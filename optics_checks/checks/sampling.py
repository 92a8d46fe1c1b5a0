"""Uniform sphere sampling: a function of ``u``, area-preserving pointwise, and uniform in law.

Two kinds of check (docs/verification-methods.md §1.1, §5):

* **deterministic** ones, which hold exactly for any warp: the same ``u`` gives the same
  vector bit for bit whatever batch it sits in (``sampling_deterministic``), a different
  ``u`` a different vector (``sampling_sensitive``), and where the warp is smooth its
  Jacobian ``|∂v/∂u₁ × ∂v/∂u₂|`` equals ``4π`` (``sampling_jacobian``, central finite
  differences with a Richardson-checked bound from the step and ``u``). The Jacobian check
  detects any smooth bias far below 1 %; a sampler that is not a smooth warp of ``u`` (a
  rejection sampler, a hash of ``u``) is reported as such (skipped, message "not a smooth
  warp") and left to the statistical tests.
* **statistical** ones on 4 × 10⁶ samples from fixed seeds: two-sided Pearson χ² on a
  50 × 101 equal-area grid (Mitsuba's ``ChiSquareTest``; too good a fit fails too), the
  Legendre moments ``E[P₁(z)] = E[P₂(z)] = 0``, the azimuth marginal (Fourier
  coefficients 1..4 of φ) and z–φ independence (``E[P_l(z)·e^{ikφ}] = 0``, l, k = 1, 2).
  The family-wise false-alarm level is ``α = 10⁻³``, Šidák-corrected over every p-value
  the registered suite computes; ``benchmarks/power.py`` measures the power.

Bare § numbers in this module refer to docs/verification-methods.md.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import cases
from ..context import context_of
from ..protocol import Subject
from ..registry import SkipCheck, check, statistical_test_count
from ..results import Outcome, combine, worst_case
from ._common import tagged

#: Family-wise false-alarm level of the whole run (every p-value of the suite).
ALPHA = 1e-3
#: Cells in φ and in cos θ (Mitsuba's default: 50 × 101; 101 is odd so that no cell edge
#: sits exactly on the equator).
PHI_BINS, Z_BINS = 50, 101
#: Samples per seed; one χ² p-value per seed, the moment tests pool all seeds.
SAMPLES = 1_000_000
SAMPLE_SEEDS = (1, 2, 3, 4)
MIN_EXPECTED = 5.0
#: Fourier orders of the azimuth marginal test, and (Legendre degree, Fourier order)
#: pairs of the independence test.
AZIMUTH_ORDERS = (1, 2, 3, 4)
CROSS_TERMS = ((1, 1), (1, 2), (2, 1), (2, 2))
#: Variances of P₁(z), P₂(z) for z uniform in [-1, 1].
LEGENDRE_VAR = {1: 1 / 3, 2: 1 / 5}
#: Unit-length tolerance of a sample, in units of the unit roundoff.
C_UNIT = 16.0
#: Rows of the deterministic checks and interior points of the Jacobian check.
DETERMINISM_ROWS = 20_000
JACOBIAN_POINTS = 4096
#: Rounding-error multiplier of the finite-difference Jacobian (per sample, in u).
C_JACOBIAN = 16.0
#: Largest relative disagreement of the h and 2h estimates at a point where the warp is
#: smooth (a kink or jump disagrees by O(1)); above half of the points: not a smooth warp.
SMOOTH_AGREEMENT = 0.05
SMOOTH_FRACTION = 0.5


def sidak_alpha(alpha: float = ALPHA, tests: int | None = None) -> float:
    """Per-test level ``1 − (1 − α)^(1/m)``, ``m`` = p-values of the registered suite."""
    m = statistical_test_count() if tests is None else tests
    return 1.0 - (1.0 - alpha) ** (1.0 / m)


def two_sided_chi2_p(chi2: float, dof: int) -> float:
    """``2·min(P(X ≥ chi2), P(X ≤ chi2))`` for ``X ~ χ²(dof)``: a too-good fit is suspect."""
    from scipy import stats  # on first use: importing scipy.stats is ~1 s of CPU per process
    return float(min(1.0, 2.0 * min(stats.chi2.sf(chi2, dof), stats.chi2.cdf(chi2, dof))))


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


# --- statistics of one batch of samples --------------------------------------------------

def draw_u(seed: int, count: int, dtype: np.dtype) -> np.ndarray:
    """``count`` uniform pairs in [0, 1) from ``seed``, rounded to ``dtype`` (kept below 1)."""
    u = np.random.default_rng(seed).random((count, 2))
    # (no copies where the dtype is float64 already: the draw is this function's own)
    u = u.astype(dtype, copy=False).astype(np.float64, copy=False)
    return np.minimum(u, float(np.nextafter(np.asarray(1.0, dtype), np.asarray(0.0, dtype))))


def sphere_statistics(v: np.ndarray) -> dict[str, Any]:
    """Sufficient statistics of samples ``v`` (N, 3) for every statistical test here.

    Returns the grid counts, ``Σ P_l(z)``, ``Σ e^{ikφ}`` and ``Σ P_l(z) e^{ikφ}``
    (complex), and ``N``. Samples are normalised first (their length is checked apart).
    """
    w = v / np.linalg.norm(v, axis=1, keepdims=True)
    x, y, z = w[:, 0], w[:, 1], np.clip(w[:, 2], -1.0, 1.0)
    rho = np.hypot(x, y)
    pole = rho == 0
    rho[pole] = 1.0
    c1, s1 = np.where(pole, 1.0, x / rho), y / rho
    iphi = ((np.arctan2(y, x) + np.pi) * (PHI_BINS / (2 * np.pi))).astype(np.int64)
    iz = ((z + 1.0) * (Z_BINS / 2.0)).astype(np.int64)
    np.clip(iphi, 0, PHI_BINS - 1, out=iphi)
    np.clip(iz, 0, Z_BINS - 1, out=iz)
    iphi *= Z_BINS
    iphi += iz
    counts = np.bincount(iphi, minlength=PHI_BINS * Z_BINS)
    legendre = {1: z, 2: 1.5 * z * z - 0.5}
    harmonics = {1: (c1, s1)}
    for k in range(2, max(AZIMUTH_ORDERS) + 1):
        c, sn = harmonics[k - 1]
        harmonics[k] = (c * c1 - sn * s1, sn * c1 + c * s1)
    return {"n": len(v), "counts": counts,
            "legendre": {lv: float(np.sum(p)) for lv, p in legendre.items()},
            "fourier": {k: complex(np.sum(harmonics[k][0]), np.sum(harmonics[k][1]))
                        for k in AZIMUTH_ORDERS},
            "cross": {(lv, k): complex(legendre[lv] @ harmonics[k][0],
                                       legendre[lv] @ harmonics[k][1])
                      for lv, k in CROSS_TERMS}}


def _domain(s: Subject, u: np.ndarray, v: np.ndarray, seed: int) -> Outcome:
    """Hard failure for samples that are not finite unit vectors (outside the domain)."""
    length = np.linalg.norm(v, axis=1)
    err = np.where(np.isfinite(length), np.abs(length - 1.0), np.inf)
    out = worst_case(err, C_UNIT * s.u, {"u": u, "v": v}, "||v| − 1|")
    if out.counterexample is not None:
        out.counterexample["seed"] = seed
    return tagged(out, "forward")


def seeds(s: Subject) -> tuple[int, ...]:
    """The run's seed set (``--seeds``, a campaign's), else :data:`SAMPLE_SEEDS`."""
    return context_of(s).seeds_for(SAMPLE_SEEDS)


def _seed_statistics(s: Subject) -> list[tuple[int, Outcome, dict | None]]:
    """Per seed: the domain outcome and the statistics (cached in the run context)."""
    cache = context_of(s).cache.setdefault("sphere_statistics", {})
    key = seeds(s)  # a campaign may swap the seed set between blocks
    if key not in cache:
        out = []
        for seed in key:
            u = draw_u(seed, SAMPLES, s.dtype)
            with np.errstate(all="ignore"):
                v = s.sample_sphere(u)
            dom = _domain(s, u, v, seed)
            out.append((seed, dom, sphere_statistics(v) if dom.passed else None))
        cache[key] = out
    return cache[key]


def chi2_test(st: dict, alpha: float) -> tuple[bool, float, int, float, dict]:
    """Two-sided pooled χ² of one seed's grid counts: (ok, chi2, dof, p, worst cell)."""
    cells = PHI_BINS * Z_BINS
    expected = np.full(cells, st["n"] / cells)  # uniform density on an equal-area grid
    chi2, dof, pooled = pooled_chi2(st["counts"], expected)
    p = two_sided_chi2_p(chi2, dof) if dof >= 1 else 0.0
    worst = int(np.argmax((st["counts"] - expected) ** 2 / expected))
    cell = {"pooled_cells": pooled, "worst_cell_phi_bin": worst // Z_BINS,
            "worst_cell_cos_theta_bin": worst % Z_BINS,
            "worst_cell_observed": int(st["counts"][worst]),
            "worst_cell_expected": float(expected[worst])}
    return bool(np.isfinite(p) and p >= alpha), chi2, dof, p, cell


def pooled(sts: list[dict]) -> dict:
    """Sum of the moment statistics of several seeds."""
    return {"n": sum(st["n"] for st in sts),
            "legendre": {lv: sum(st["legendre"][lv] for st in sts) for lv in LEGENDRE_VAR},
            "fourier": {k: sum(st["fourier"][k] for st in sts) for k in AZIMUTH_ORDERS},
            "cross": {t: sum(st["cross"][t] for st in sts) for t in CROSS_TERMS}}


def legendre_scores(st: dict) -> dict[int, float]:
    """``Z_l = Σ P_l(z)/√(N Var P_l)`` (standard normal for a uniform sampler)."""
    return {lv: st["legendre"][lv] / math.sqrt(st["n"] * var) for lv, var in LEGENDRE_VAR.items()}


def azimuth_statistic(st: dict) -> tuple[float, int]:
    """``Σ_k |Σ e^{ikφ}|²/(N/2)`` over the azimuth orders: χ² with 2K dof under the null."""
    n = st["n"]
    return sum(abs(st["fourier"][k]) ** 2 for k in AZIMUTH_ORDERS) / (n / 2), \
        2 * len(AZIMUTH_ORDERS)


def cross_statistic(st: dict) -> tuple[float, int]:
    """``Σ |Σ P_l e^{ikφ}|²/(N Var P_l/2)``: χ² with 2·|terms| dof under independence."""
    n = st["n"]
    return sum(abs(st["cross"][(lv, k)]) ** 2 / (n * LEGENDRE_VAR[lv] / 2)
               for lv, k in CROSS_TERMS), 2 * len(CROSS_TERMS)


def statistical_pvalues(sts: list[dict]) -> dict[str, list[float]]:
    """Every p-value the statistical checks compute from per-seed statistics ``sts``."""
    from scipy import stats
    allst = pooled(sts)
    az, az_dof = azimuth_statistic(allst)
    cr, cr_dof = cross_statistic(allst)
    return {"sampling_chi2": [chi2_test(st, 0.0)[3] for st in sts],
            "sampling_moments": [float(2 * stats.norm.sf(abs(z)))
                                 for z in legendre_scores(allst).values()],
            "sampling_azimuth": [two_sided_chi2_p(az, az_dof)],
            "sampling_independence": [two_sided_chi2_p(cr, cr_dof)]}


def statistical_verdict(sts: list[dict], alpha: float) -> dict[str, bool]:
    """Pass/fail of every statistical check on per-seed statistics at per-test level ``alpha``
    (what the checks below decide; used by ``benchmarks/power.py`` on other seeds)."""
    return {name: min(ps) >= alpha for name, ps in statistical_pvalues(sts).items()}


def _statistics_or_failure(s: Subject) -> tuple[list[dict] | None, Outcome | None]:
    per_seed = _seed_statistics(s)
    bad = [dom for _, dom, st in per_seed if st is None]
    if bad:
        return None, combine(*bad)
    return [st for _, _, st in per_seed], None


# --- statistical checks -------------------------------------------------------------------

@check("sampling_chi2", "sampling", {"sample_sphere"},
       "two-sided Pearson χ² on a 50 × 101 equal-area (φ, cos θ) grid, 10^6 samples per "
       "seed × 4 seeds, Šidák-corrected family-wise α = 10^-3", statistical_tests=len(SAMPLE_SEEDS),
       seeds=SAMPLE_SEEDS)
def sampling_chi2(s: Subject) -> Outcome:
    from scipy import stats
    alpha = sidak_alpha()
    sts, fail = _statistics_or_failure(s)
    if fail is not None:
        return fail
    parts = []
    for seed, st in zip(seeds(s), sts, strict=True):
        ok, chi2, dof, p, cell = chi2_test(st, alpha)
        lo, hi = stats.chi2.ppf(alpha / 2, dof), stats.chi2.isf(alpha / 2, dof)
        cex = {"seed": seed, "chi2": chi2, "dof": dof, "p_two_sided": p, "alpha_sidak": alpha,
               "accepted_chi2": [float(lo), float(hi)], **cell}
        side = "" if ok else (" (too good a fit: not independent uniforms)" if chi2 < lo
                              else " (too poor a fit)")
        parts.append(Outcome(ok, chi2 / dof, float(hi) / dof, cex, st["n"],
                             f"chi2/dof = {chi2 / dof:.4g}, two-sided p = {p:.3g} "
                             f"({'≥' if ok else '<'} α' = {alpha:.3g}; seed {seed}){side}"))
    return combine(*parts)


@check("sampling_moments", "sampling", {"sample_sphere"},
       "Legendre moments E[P₁(z)] = E[P₂(z)] = 0 (Var 1/3, 1/5), 4·10^6 pooled samples, "
       "two-sided z-tests at the Šidák level", statistical_tests=len(LEGENDRE_VAR),
       seeds=SAMPLE_SEEDS)
def sampling_moments(s: Subject) -> Outcome:
    alpha = sidak_alpha()
    sts, fail = _statistics_or_failure(s)
    if fail is not None:
        return fail
    st = pooled(sts)
    from scipy import stats
    crit = float(stats.norm.isf(alpha / 2))
    parts = []
    for lv, z in legendre_scores(st).items():
        p = float(2 * stats.norm.sf(abs(z)))
        mean = st["legendre"][lv] / st["n"]
        ok = abs(z) <= crit
        parts.append(Outcome(ok, abs(z), crit, {"moment": f"P{lv}(z)", "mean": mean,
                                                "expected": 0.0, "z_score": z, "p_value": p,
                                                "alpha_sidak": alpha, "seeds": list(seeds(s))},
                             st["n"], f"mean P{lv}(z) = {mean:.3g} (0 expected), |Z| = "
                                      f"{abs(z):.3g}, p = {p:.3g}"))
    out = combine(*parts)
    out.cases = st["n"]  # both moments come from the same samples
    return out


def _pooled_chi2_check(s: Subject, statistic, what: str) -> Outcome:
    """A two-sided χ² test of ``statistic(pooled statistics)`` at the Šidák level."""
    sts, fail = _statistics_or_failure(s)
    if fail is not None:
        return fail
    st = pooled(sts)
    stat, dof = statistic(st)
    return _chi2_outcome(stat, dof, st["n"], sidak_alpha(), what, seeds(s))


def _chi2_outcome(stat: float, dof: int, n: int, alpha: float, what: str,
                  seed_set: tuple[int, ...] = SAMPLE_SEEDS) -> Outcome:
    p = two_sided_chi2_p(stat, dof)
    from scipy import stats
    hi = float(stats.chi2.isf(alpha / 2, dof))
    ok = p >= alpha
    return Outcome(ok, stat / dof, hi / dof, {"statistic": stat, "dof": dof, "p_two_sided": p,
                                               "alpha_sidak": alpha, "seeds": list(seed_set)},
                   n, f"{what}: χ²/dof = {stat / dof:.3g}, two-sided p = {p:.3g}")


@check("sampling_azimuth", "sampling", {"sample_sphere"},
       "φ marginal uniform: Fourier coefficients 1..4 of φ vanish (χ² with 8 dof, "
       "two-sided), 4·10^6 pooled samples", statistical_tests=1, seeds=SAMPLE_SEEDS)
def sampling_azimuth(s: Subject) -> Outcome:
    return _pooled_chi2_check(s, azimuth_statistic, "Σ|E e^{ikφ}|², k = 1..4")


@check("sampling_independence", "sampling", {"sample_sphere"},
       "z and φ independent: E[P_l(z)·e^{ikφ}] = 0 for l, k = 1, 2 (χ² with 8 dof, "
       "two-sided), 4·10^6 pooled samples", statistical_tests=1, seeds=SAMPLE_SEEDS)
def sampling_independence(s: Subject) -> Outcome:
    return _pooled_chi2_check(s, cross_statistic, "Σ|E P_l(z) e^{ikφ}|²")


# --- deterministic checks -------------------------------------------------------------------

def _determinism_u(s: Subject) -> np.ndarray:
    u = draw_u(20261215, DETERMINISM_ROWS, s.dtype)
    below = float(np.nextafter(np.asarray(1.0, s.dtype), np.asarray(0.0, s.dtype)))
    special = np.array([[0.0, 0.0], [0.5, 0.5], [below, below], [0.0, below], [below, 0.0],
                        [0.25, 0.75]])
    return np.concatenate([special, u])


@check("sampling_deterministic", "sampling", {"sample_sphere"},
       "a function of u row by row: the same u gives the same vector bit for bit, called "
       "again, shuffled, or in a sub-batch of another size")
def sampling_deterministic(s: Subject) -> Outcome:
    u = _determinism_u(s)
    rng = np.random.default_rng(7)
    with np.errstate(all="ignore"):
        first = s.sample_sphere(u)
        again = s.sample_sphere(u.copy())
        perm = rng.permutation(len(u))
        shuffled = np.empty_like(first)
        shuffled[perm] = s.sample_sphere(u[perm])
        sub = np.arange(3, len(u), 7)
        alone = s.sample_sphere(u[sub])
    n = len(u)
    bad_rows = ~np.all(np.isfinite(first), axis=1)
    if bad_rows.any():  # not vectors at all: no verdict on determinism can pass them
        i = int(np.flatnonzero(bad_rows)[0])
        return Outcome(False, float("inf"), 0.0, {"u": u[i].tolist(), "v": first[i].tolist()},
                       n, f"{int(bad_rows.sum())} of {n} samples are not finite (e.g. u = "
                          f"{u[i].tolist()})")
    diff = np.zeros(n)
    where = np.full(n, "", dtype=object)
    for name, other, rows in (("called again", again, np.arange(n)),
                              ("shuffled", shuffled, np.arange(n)),
                              ("sub-batch", alone, sub)):
        ref = first[rows]
        same = np.all((ref == other) | (np.isnan(ref) & np.isnan(other)), axis=1)
        d = np.where(same, 0.0, np.max(np.abs(np.nan_to_num(ref - other, nan=np.inf)), axis=1))
        d = np.where(same | (d > 0), d, np.inf)
        upd = d > diff[rows]
        diff[rows[upd]] = d[upd]
        where[rows[upd]] = name
    out = worst_case(diff, np.full(n, np.finfo(np.float64).tiny),
                     {"u": u, "v": first, "differs_when": where}, "difference")
    out.passed = bool(np.all(diff == 0))
    bad = int(np.count_nonzero(diff))
    out.message = ("bit-identical for the same u in every batch" if out.passed else
                   f"{bad} of {n} rows change with the batch (worst when "
                   f"{out.counterexample['differs_when']}: {out.worst_error:.3g}); the answer "
                   "must be a function of u alone")
    out.bound = 0.0
    return out


def _steps(dtype: np.dtype) -> float:
    """Finite-difference step: a power of two near ``u^(1/3)`` (truncation ≈ rounding)."""
    u = float(np.finfo(dtype).eps) / 2
    return 2.0 ** round(math.log2(u ** (1 / 3)))


@check("sampling_sensitive", "sampling", {"sample_sphere"},
       "different u, different answer: moving u₁ or u₂ by the finite-difference step changes "
       "every interior sample")
def sampling_sensitive(s: Subject) -> Outcome:
    h = _steps(s.dtype)
    u = _interior_u(s, h)
    with np.errstate(all="ignore"):
        base = s.sample_sphere(u)
        moved = [s.sample_sphere(s.exact(u + h * e)) for e in np.eye(2)]
    change = np.minimum(*[np.max(np.abs(m - base), axis=1) for m in moved])
    change = np.where(np.isfinite(change), change, 0.0)
    # failure = no change at all: the reported "error" is 1 where the answer is unmoved
    err = (change == 0).astype(float)
    out = worst_case(err, 0.5, {"u": u, "v": base, "smallest_change": change},
                     "unchanged answer")
    out.message = ("every interior sample moves with u" if out.passed else
                   f"{int(err.sum())} of {len(u)} samples do not change when u moves by {h:g}: "
                   "the answer ignores u")
    return out


def _interior_u(s: Subject, h: float) -> np.ndarray:
    u = np.random.default_rng(424242).uniform(4 * h, 1 - 4 * h, (JACOBIAN_POINTS, 2))
    return s.exact(u)


#: Distances from the edges of [0, 1) of the edge points of the Jacobian check: the
#: near-special generator at 0 (``10^-k``, k = 1..15), each coordinate toward 0 and 1.
EDGE_DISTANCES = cases.approach(0.0, sides=(1,))
#: Nearest distance to an edge judged, in units of the unit roundoff (float64: 10^-15
#: is judged, float32: down to 10^-6).
EDGE_RESOLUTION = 8.0


def _edge_u(s: Subject) -> tuple[np.ndarray, np.ndarray]:
    """Points with one coordinate within ``10^-k`` of 0 or 1 (the other interior), and per
    point and axis the step: ``min(h, distance/8)`` so the stencil stays inside [0, 1)."""
    h = _steps(s.dtype)
    rng = np.random.default_rng(515151)
    rows, steps = [], []
    for axis in (0, 1):
        for near in (0.0, 1.0):
            # u is uniform on [0, 1) with absolute resolution u_dtype: an input error of
            # a few u is backward error (z = 1 − 2u₁ itself rounds by u), so points nearer
            # an edge than EDGE_RESOLUTION·u are not judged
            for dist in EDGE_DISTANCES[EDGE_DISTANCES >= EDGE_RESOLUTION * s.u]:
                p = rng.uniform(4 * h, 1 - 4 * h, 2)
                p[axis] = dist if near == 0.0 else 1.0 - dist
                st = np.full(2, h)
                st[axis] = min(h, dist / 8)
                rows.append(p)
                steps.append(st)
    return s.exact(np.array(rows)), np.array(steps)


def _stencil(s: Subject, u: np.ndarray, steps: np.ndarray) -> tuple[list, np.ndarray]:
    """The 8 rounded stencil points ``u ± k·h_j e_j`` (k = 1, 2) and the rows whose
    stencil is inside [0, 1) with distinct rounded points (float32 rounds 1 − 10^-8 to 1)."""
    pts = [s.exact(u + k * steps * e) for k in (1, -1, 2, -2) for e in np.eye(2)]
    ok = np.ones(len(u), dtype=bool)
    for p in pts:
        ok &= np.all((p >= 0) & (p < 1), axis=1)
    for i, j in ((0, 0), (1, 1), (4, 0), (5, 1)):
        ok &= pts[i][:, j] > pts[i + 2][:, j]
    return pts, ok


def _warp_multiplicity(jac: np.ndarray) -> int:
    """``k`` when the area element is ``k·4π`` (k ≥ 2 an integer) at 90 % of the points
    (a k-to-1 warp, e.g. φ = 4πu₂), else 1."""
    ratio = jac / (4 * np.pi)
    k = int(round(float(np.median(ratio)))) if len(ratio) else 1
    if k >= 2 and np.mean(np.abs(ratio - k) <= SMOOTH_AGREEMENT * k) >= 0.9:
        return k
    return 1


@check("sampling_jacobian", "sampling", {"sample_sphere"},
       "area-preserving pointwise: |∂v/∂u₁ × ∂v/∂u₂| = 4π at 4096 interior points and at "
       "points within 10^-k (k = 1..15) of each edge of [0, 1)² by central differences "
       "(forward bound from the step and u, truncation checked by Richardson); a k-to-1 "
       "warp (|J| = k·4π) and 'not a smooth warp' are named as such")
def sampling_jacobian(s: Subject) -> Outcome:
    h = _steps(s.dtype)
    inner = _interior_u(s, h)
    edge, edge_steps = _edge_u(s)
    u = np.concatenate([inner, edge])
    steps = np.concatenate([np.full(inner.shape, h), edge_steps])
    pts, inside = _stencil(s, u, steps)
    u, pts = u[inside], [p[inside] for p in pts]
    m, n_inner = len(u), len(inner)
    is_edge = np.arange(m) >= n_inner
    with np.errstate(all="ignore"):
        v = s.sample_sphere(np.concatenate(pts)).reshape(8, m, 3)
    if not np.all(np.isfinite(v)):
        i = int(np.flatnonzero((~np.all(np.isfinite(v), axis=2)).any(axis=0))[0])
        return Outcome(False, float("inf"), 0.0, {"u": u[i].tolist()}, m,
                       "samples near interior points are not finite: no area element")
    # actual steps between the rounded inputs
    du = [(pts[i] - pts[i + 2])[:, j] for i, j in ((0, 0), (1, 1))]
    du2 = [(pts[i] - pts[i + 2])[:, j] for i, j in ((4, 0), (5, 1))]
    with np.errstate(all="ignore"):
        d1, d2 = (v[0] - v[2]) / du[0][:, None], (v[1] - v[3]) / du[1][:, None]
        D1, D2 = (v[4] - v[6]) / du2[0][:, None], (v[5] - v[7]) / du2[1][:, None]
        jac_h = np.linalg.norm(np.cross(d1, d2), axis=1)
        jac_2h = np.linalg.norm(np.cross(D1, D2), axis=1)
        disagreement = np.abs(jac_h - jac_2h)
        smooth = np.isfinite(disagreement) & (disagreement <= SMOOTH_AGREEMENT * 4 * np.pi)
    if np.count_nonzero(smooth[~is_edge]) < SMOOTH_FRACTION * n_inner:
        raise SkipCheck(f"not a smooth warp: the h = {h:g} and 2h difference quotients of "
                        f"the area element disagree by more than {SMOOTH_AGREEMENT:g}·4π at "
                        f"{n_inner - int(np.count_nonzero(smooth[~is_edge]))} of {n_inner} "
                        "interior points (e.g. a rejection sampler); the statistical tests "
                        "decide")
    k = _warp_multiplicity(jac_h[smooth & ~is_edge])
    if k > 1:
        return Outcome(False, float(np.median(jac_h[smooth])), 4 * np.pi,
                       {"area_element_median": float(np.median(jac_h[smooth])),
                        "multiplicity": k}, m,
                       f"a {k}-to-1 warp: |∂v/∂u₁ × ∂v/∂u₂| = {k}·4π at the interior points "
                       f"(e.g. an azimuth 2π·{k}·u₂); area-uniform in law, but the protocol "
                       "requires a one-to-one warp (stratified and low-discrepancy sets rely "
                       "on it)")
    # rounding: each sample is off by ~C u, so each difference quotient by 2 C u/Δ
    rounding = C_JACOBIAN * s.u * 2 * (np.linalg.norm(d1, axis=1) / du[1]
                                       + np.linalg.norm(d2, axis=1) / du[0])
    bound = rounding + disagreement  # Richardson: truncation of the h estimate ≈ |Jh − J2h|/3
    bound = np.maximum(bound, 4 * np.pi * 1e-300)  # a constant warp has J = 0 exactly
    err = np.abs(jac_h - 4 * np.pi)
    keep = smooth
    out = worst_case(err[keep] / (4 * np.pi), bound[keep] / (4 * np.pi),
                     {"u": u[keep], "area_element": jac_h[keep], "area_element_2h": jac_2h[keep]},
                     "relative |J − 4π|")
    n_edge = int(np.count_nonzero(is_edge & keep))
    out.message += (f" (step h = {h:g}; {n_edge} points within 10^-k of an edge; "
                    f"{m - int(keep.sum())} of {m} points at a kink or seam excluded)")
    return tagged(out, "forward")
