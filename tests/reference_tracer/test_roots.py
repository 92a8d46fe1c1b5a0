"""Quadratic and quartic root finders against closed forms and 50-digit mpmath roots."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from reference_tracer.roots import quadratic_general_half_b, quartic

EPS = float(np.finfo(np.float64).eps)


def _poly_from_roots(roots) -> np.ndarray:
    """Float64 coefficients (highest first) of ``Π(x − r)``; the test's exact input."""
    return np.poly(np.asarray(roots, dtype=complex)).real


def _mp_real_roots(coeffs) -> list[float]:
    """Real roots of the polynomial with these exact float coefficients, at 50 digits."""
    with mp.workdps(50):
        asc = [mp.mpf(float(c)) for c in coeffs][::-1]
        r = mp.polyroots(asc, maxsteps=2000, extraprec=2000, asc=True)
        return sorted(float(mp.re(z)) for z in r if abs(mp.im(z)) <= mp.mpf(10) ** -40 * abs(z))


def _solve(coeffs) -> np.ndarray:
    t = quartic([np.array([c]) for c in coeffs])[:, 0]
    return t[np.isfinite(t)]


def _rel_err(got, ref) -> float:
    return max((abs(g - r) / abs(r) for g, r in zip(got, ref, strict=True)), default=0.0)


S = 1e30
# Orellana & De Michele 2020, Table 1 (docs/verification-methods.md §3.1) plus two probes.
# Each entry: coefficients, expected number of real roots reported, and the bound on
# max |x − x_ref| / |x_ref|. Bounds: ~10 ε for well-separated roots; for a root cluster
# of width δ the condition number is ~ ε·scale/δ, hence 1e-5 (case 2, δ = 1e-3·2) and
# 1e-6 (case 17); a double root moves by ~ √ε relative (cases 19–21), hence 3e-8.
HARD = {
    1: (_poly_from_roots([1e9, 1e6, 1e3, 1]), 4, 10 * EPS),
    2: (_poly_from_roots([2.003, 2.002, 2.001, 2]), 4, 1e-5),
    3: (_poly_from_roots([1e53, 1e50, 1e49, 1e47]), 4, 10 * EPS),
    4: (_poly_from_roots([1e14, 2, 1, -1]), 4, 10 * EPS),
    5: (_poly_from_roots([-2e7, 1e7, 1, -1]), 4, 10 * EPS),
    6: (_poly_from_roots([1e7, -1e6, 1 + 1j, 1 - 1j]), 2, 10 * EPS),
    7: (_poly_from_roots([-7, -4, -1e6 + 1e5j, -1e6 - 1e5j]), 2, 10 * EPS),
    8: (_poly_from_roots([1e8, 11, 1e3 + 1j, 1e3 - 1j]), 2, 10 * EPS),
    9: (_poly_from_roots([1e7 + 1e6j, 1e7 - 1e6j, 1 + 2j, 1 - 2j]), 0, 0.0),
    10: (_poly_from_roots([1e4 + 3j, 1e4 - 3j, -7 + 1e3j, -7 - 1e3j]), 0, 0.0),
    11: (_poly_from_roots([1.001 + 4.998j, 1.001 - 4.998j, 1 + 5.001j, 1 - 5.001j]), 0, 0.0),
    12: (_poly_from_roots([1e3 + 3j, 1e3 - 3j, 1e3 + 1j, 1e3 - 1j]), 0, 0.0),
    13: (_poly_from_roots([2 + 1e4j, 2 - 1e4j, 1 + 1e3j, 1 - 1e3j]), 0, 0.0),
    17: (_poly_from_roots([1e4, 10001, 10010, 10100]), 4, 1e-6),
    18: (_poly_from_roots([4e5 + 300j, 4e5 - 300j, 3e4 + 7e3j, 3e4 - 7e3j]), 0, 0.0),
    19: (_poly_from_roots([1e44, 1e30, 1e30, 1]), 4, 3e-8),
    21: (_poly_from_roots([1e15, 1e7, 1e7, 1]), 4, 3e-8),
    22: (_poly_from_roots([1e154, 1e152, 10, 1]), 4, 100 * EPS),
    23: (np.array([1, 1, 1, 3 / 8, 0.001]), 2, 10 * EPS),
    24: (np.array([1, -(1 + 1 / S), 1 / S - S * S, S * S + S, -S]), 4, 10 * EPS),
    # diagrams/diagrams-solve PR #7: a torus quartic a solver returned no roots for
    "diagrams7": (np.array([1, -240, 25449, -1325880, 26471900.25]), 2, 10 * EPS),
}


@pytest.mark.parametrize("case", list(HARD), ids=str)
def test_quartic_hard_cases_against_mpmath(case):
    coeffs, count, bound = HARD[case]
    ref = _mp_real_roots(coeffs)
    got = _solve(coeffs)
    assert len(ref) == count
    assert len(got) == count
    assert _rel_err(got, ref) <= bound


@pytest.mark.parametrize(
    ("roots", "bound"),
    [
        # exact coefficients, so the roots are known exactly (mpmath does not converge on
        # a quadruple root); a k-fold root is conditioned as ε^(1/k), we get it exactly
        ([1000.0] * 4, 0.0),  # case 14
        ([1000.0, 1000.0, 1000.0, 2.0**-48], 0.0),  # case 15
    ],
)
def test_quartic_multiple_roots_exact(roots, bound):
    got = _solve(_poly_from_roots(roots))
    assert len(got) == 4
    assert _rel_err(got, sorted(roots)) <= bound


@pytest.mark.parametrize(
    ("coeffs", "pair", "others"),
    [
        # case 16: 1e16 ± 1e7 i, |Im/Re| = 1e-9 < √ε: a near-double pair, reported as
        # two real roots near 1e16 (the tangent tolerance); 1 ± 0.1 i is not reported
        (_poly_from_roots([1e16 + 1e7j, 1e16 - 1e7j, 1 + 0.1j, 1 - 0.1j]), 1e16, []),
        # case 20: the double root 1e7 of the float polynomial is a pair 1e7 ± ~0.1 i
        (_poly_from_roots([1e14, 1e7, 1e7, 1]), 1e7, [1.0, 1e14]),
    ],
)
def test_quartic_near_double_complex_pair_reported_near_its_real_part(coeffs, pair, others):
    got = _solve(coeffs)
    near = np.abs(got - pair) <= 1e-7 * pair  # √ε-relative: the pair's conditioning
    assert near.sum() == 2
    assert _rel_err(got[~near], others) <= 10 * EPS


def test_quartic_general_coefficients_and_batching():
    # 2(x−1)(x−2)(x−3)(x−4), x⁴ − 1 (two real roots), and a zero leading coefficient
    c = np.array([[2, 2 * -10, 2 * 35, 2 * -50, 2 * 24], [1, 0, 0, 0, -1], [0, 1, 1, 1, 1]]).T
    t = quartic(list(c.astype(float)))
    assert t.shape == (4, 3)
    np.testing.assert_allclose(t[:, 0], [1, 2, 3, 4], rtol=4 * EPS)
    np.testing.assert_allclose(t[:2, 1], [-1, 1], rtol=4 * EPS)
    assert np.all(np.isinf(t[2:, 1])) and np.all(np.isinf(t[:, 2]))


def test_quartic_biquadratic_and_zero_roots():
    # x⁴ − 5x² + 4 (odd coefficients 0: the symmetric ray) and x⁴ (all zero)
    t = quartic([np.array([0.0, 0.0]), np.array([-5.0, 0.0]), np.zeros(2), np.array([4.0, 0.0])])
    np.testing.assert_allclose(t[:, 0], [-2, -1, 1, 2], rtol=4 * EPS)
    np.testing.assert_array_equal(t[:, 1], 0.0)


def test_quartic_random_real_roots_match_mpmath():
    # sample A of Algorithm 1010's statistics: 4 real roots ~ U(−½, ½); the bound is
    # relative to the root scale (½) because a root near 0 has absolute, not relative,
    # conditioning; pairs closer than 1e-3 are skipped (their condition number is larger)
    rng = np.random.default_rng(7)
    roots = np.sort(rng.uniform(-0.5, 0.5, (40, 4)), axis=1)
    keep = np.min(np.diff(roots, axis=1), axis=1) > 1e-3
    for r in roots[keep]:
        c = _poly_from_roots(r)
        got = _solve(c)
        ref = _mp_real_roots(c)
        assert len(got) == len(ref) == 4
        assert np.max(np.abs(got - ref)) <= 1e-12


def test_quadratic_general_linear_and_degenerate():
    a = np.array([0.0, 0.0, 1.0, 1.0, 2.0])
    b_half = np.array([1.0, 0.0, 0.0, 0.0, -3.0])
    c = np.array([-4.0, 1.0, 0.0, 1.0, 4.0])
    disc = b_half * b_half - a * c
    r = quadratic_general_half_b(a, b_half, c, disc)
    # 2t − 4 = 0; 1 = 0 (none); t² = 0 (double 0); t² + 1 (none); 2t² − 6t + 4 = 0
    np.testing.assert_array_equal(r[:, 0], [2.0, np.inf])
    assert np.all(np.isinf(r[:, 1])) and np.all(np.isinf(r[:, 3]))
    np.testing.assert_array_equal(r[:, 2], [0.0, 0.0])
    np.testing.assert_allclose(r[:, 4], [1.0, 2.0], rtol=EPS)
