"""The polynomial oracle on quartics whose roots span hundreds of decades.

mpmath's ``polyroots`` stops on an absolute change of 10^-DIGITS, so before the wide rule
(docs/stability.md, "The polynomial oracle's precision") a root pair ±ε with ε = 1e-160..
1e-154 beside 0 and an O(1) root came back as garbage (±2.7e-51, complex), and a triple
zero (ε subnormal: ε² underflows) as three clusters of radius inf. Here the oracle's
clusters are compared with roots computed independently at ``mp.dps = 700`` from the exact
rational coefficients, the judge's verdict with one computed from those roots, and the
ordinary rows of the corpus are shown to keep the original rule.
"""

from __future__ import annotations

import functools
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from mpmath import mp, mpf

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R
from optics_checks.protocol import Subject
from optics_checks.stability import oracle as O
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import C_POLY, _poly_record

SUBJECT = Subject(ReferenceAdapter())
U = SUBJECT.u
#: The O(1) root of each ε row.
_A = (1.0, -1.0, 0.5, 2.0, -3.0, 0.75, -1.25, 1.5, -0.6, 3.0, 1.0, -2.0, 0.8, -0.9, 1.1,
      -1.7, 2.5, -1.0)


def _row(eps: float, a: float) -> tuple[float, ...]:
    """t(t − a)(t² − ε²), each coefficient rounded to float64 (ε² subnormal)."""
    return (1.0, -a, -(eps * eps), a * (eps * eps), 0.0)


#: The wide-span family: ε = 10^(−160 + 6k/17), k = 0..17, and two rows whose ε is
#: subnormal (ε² underflows to 0: a triple root 0 beside a).
WIDE = tuple((f"eps-{10.0 ** (-160 + 6 * k / 17):.3g}", _row(10.0 ** (-160 + 6 * k / 17), a))
             for k, a in enumerate(_A)) + (
    ("subnormal-eps-1e-310", _row(1e-310, 1.0)),
    ("subnormal-eps-5e-324", _row(5e-324, -2.5)),
)
#: Further legal rows: a subnormal root beside 0, 1 and −2 (and beside 0, 0.5, −3), a root
#: 1e300 beside ±1 and 0, a leading coefficient 1e-300 (a root 1e300 beside ones 0.02),
#: an exact quadruple 0.
EXTRA = (
    ("subnormal-root-1e-310", (1.0, 1.0, -2.0, 2e-310, 0.0)),
    ("subnormal-root-6.6e-324", (1.0, 2.5, -1.5, 1.5 * 5e-324, 0.0)),
    ("root-1e300", (1.0, -1e300, -1.0, 1e300, 0.0)),
    ("lead-1e-300", (1e-300, -1.0, 1e-300, 0.0, 1e-305)),
    ("quadruple-zero", (1.0, 0.0, 0.0, 0.0, 0.0)),
)


@functools.lru_cache(maxsize=64)
def _exact(coeffs: tuple[float, ...]) -> tuple[list, int]:
    """The nonzero roots at 700 digits (exact rational coefficients) and the number of
    zero roots (trailing zero coefficients: exact)."""
    with mp.workdps(700):
        c = [mpf(Fraction(x).numerator) / Fraction(x).denominator for x in coeffs]
        while c[0] == 0:
            c = c[1:]
        zeros = 0
        while c[-1] == 0:
            c, zeros = c[:-1], zeros + 1
        roots = (mpmath.polyroots(c[::-1], maxsteps=4000, extraprec=4000, asc=True)
                 if len(c) > 1 else [])
        return list(roots), zeros


@functools.lru_cache(maxsize=128)
def _clusters(coeffs, dps: int = O.DIGITS) -> list[dict]:
    with mp.workdps(dps):
        return O.root_clusters(coeffs, U, C_POLY)


ALL = WIDE + EXTRA


@pytest.mark.slow
@pytest.mark.parametrize(("name", "coeffs"), ALL, ids=[n for n, _ in ALL])
def test_clusters_are_the_700_digit_roots(name, coeffs):
    exact, zeros = _exact(coeffs)
    clusters = _clusters(coeffs)
    assert sum(cl["m"] for cl in clusters) == len(exact) + zeros
    assert all(mpmath.isfinite(cl["radius"]) for cl in clusters)
    with mp.workdps(700):
        at_zero = [cl for cl in clusters if cl["centre"] == 0]
        assert sum(cl["m"] for cl in at_zero) == zeros
        assert all(cl["radius"] == 0 for cl in at_zero)  # p(0) = 0 exactly: no tolerance
        rest = list(exact)
        for cl in clusters:
            if cl["centre"] == 0:
                continue
            assert cl["m"] == 1, name  # every nonzero root of these rows is simple
            near = min(rest, key=lambda r: abs(r - cl["centre"]))
            assert abs(near - cl["centre"]) <= mpf(10) ** -O.CERT_DIGITS * abs(near), name
            assert cl["real"] == cl["exact_real"] == (mpmath.im(near) == 0), name
            rest.remove(near)
        assert not rest


@pytest.mark.slow
@pytest.mark.parametrize(("name", "coeffs"), ALL, ids=[n for n, _ in ALL])
def test_clusters_are_stable_under_twice_the_digits(name, coeffs):
    a, b = _clusters(coeffs), _clusters(coeffs, 2 * O.DIGITS)
    with mp.workdps(2 * O.DIGITS):
        assert O._same_clusters(a, b), name


def _independent_verdict(coeffs, reported: list[float]) -> bool:
    """The judge's rule on the 700-digit roots: each real report within the simple root's
    backward radius ρ₁ = C·u·Σ|a_k||x|^k/|p'(x)| of a real root (exactly 0 for a zero
    root), floored at half the smallest subnormal, every real root reported 1..m times."""
    exact, zeros = _exact(coeffs)
    with mp.workdps(700):
        c = [mpf(Fraction(x).numerator) / Fraction(x).denominator for x in coeffs]
        n = len(c) - 1
        dp = [(n - i) * a for i, a in enumerate(c[:-1])]
        floor = mpf(float(np.finfo(np.float64).smallest_subnormal)) / 2
        targets = [(mpf(0), floor, zeros)] if zeros else []
        for r in exact:
            if mpmath.im(r) == 0:
                s = sum(abs(a) * abs(r) ** (n - i) for i, a in enumerate(c))
                rho = C_POLY * U * s / abs(mpmath.polyval(dp[::-1], r, asc=True))
                targets.append((r, max(rho, floor), 1))
        count = [0] * len(targets)
        for x in reported:
            hit = [i for i, (r, rho, _) in enumerate(targets) if abs(mpf(x) - r) <= rho]
            if len(hit) != 1:
                return False
            count[hit[0]] += 1
        return all(1 <= k <= m for k, (_, _, m) in zip(count, targets, strict=True))


def _judge(coeffs, reported) -> dict:
    got = np.full(4, np.nan)
    got[:len(reported)] = reported
    case = Case("t", "quartic", "", "", "", "", {})
    with mp.workdps(O.DIGITS):
        return _poly_record(case, SUBJECT, np.array(coeffs), got, _clusters(coeffs))


def _correct(coeffs) -> list[float]:
    """The 700-digit real roots rounded to float64 (each zero root once)."""
    exact, zeros = _exact(coeffs)
    return sorted([float(r) for r in exact if mpmath.im(r) == 0] + [0.0] * bool(zeros))


@pytest.mark.slow
@pytest.mark.parametrize(("name", "coeffs"), ALL, ids=[n for n, _ in ALL])
def test_the_judge_agrees_with_the_700_digit_verdict(name, coeffs):
    ref = [float(x) for x in SUBJECT.solve_quartic(np.array([coeffs]))[0] if np.isfinite(x)]
    correct = _correct(coeffs)
    tiny = [x for x in correct if x != 0 and abs(x) < 1e-100]
    wrong = {
        "reference": ref,
        "correct": correct,
        "dropped-tiny": [x for x in correct if x not in tiny],
        "tiny-off-1e-10": [x * (1 + 1e-10) if x in tiny else x for x in correct],
        "zero-twice": correct + [0.0] if len(correct) < 4 else correct,
    }
    for label, reported in wrong.items():
        verdict = _judge(coeffs, reported)["status"] == "passed"
        assert verdict == _independent_verdict(coeffs, reported), (name, label, reported)
    assert _judge(coeffs, correct)["status"] == "passed"  # a correct answer passes


def test_a_correctly_rounded_subnormal_root_passes():
    # a subnormal root's backward radius (4.7e-338 here) is below the float spacing there
    # (4.9e-324): the judge floors radii at half the dtype's smallest subnormal, so the
    # correctly rounded answer passes and the next float either side does not
    coeffs = dict(EXTRA)["subnormal-root-6.6e-324"]
    correct = _correct(coeffs)
    assert _judge(coeffs, correct)["status"] == "passed"
    tiny = [x for x in correct if x != 0 and abs(x) < 1e-300]
    assert tiny
    for step in (np.inf, -np.inf):
        off = [float(np.nextafter(x, step)) if x in tiny else x for x in correct]
        assert _judge(coeffs, off)["status"] == "failed"


@pytest.mark.slow
def test_the_wide_family_has_tiny_roots_the_judge_requires():
    # the family is what it claims: ±ε beside 0 and a, the tiny pair a dropped root
    for name, coeffs in WIDE[:18]:
        exact, zeros = _exact(coeffs)
        assert zeros == 1 and sum(abs(r) < 1e-150 for r in exact) == 2, name
        assert _judge(coeffs, [x for x in _correct(coeffs) if abs(x) >= 1e-150 or x == 0]
                      )["status"] == "failed", name


@pytest.mark.parametrize(("name", "coeffs"), [r for r in WIDE[:18] if abs(r[1][1]) == 1.0],
                         ids=lambda x: x if isinstance(x, str) else "")
def test_closed_form_rows(name, coeffs):
    """a = ±1: the rounded coefficients factor exactly, t(t − a)(t² − e) with e = fl(ε²),
    so the roots are 0, a and ±√e (the fast guard of this file; no 700-digit roots)."""
    e = -coeffs[2]
    with mp.workdps(O.DIGITS):
        want = sorted([mpf(0), mpf(coeffs[1]) * -1, mpmath.sqrt(e), -mpmath.sqrt(e)])
        got = sorted((cl["centre"] for cl in _clusters(coeffs)), key=mpmath.re)
        assert all(cl["m"] == 1 and cl["real"] for cl in _clusters(coeffs)), name
        assert len(got) == 4 and all(abs(g - w) <= mpf(10) ** -O.CERT_DIGITS * abs(w)
                                     for g, w in zip(got, want, strict=True)), name
        ref = SUBJECT.solve_quartic(np.array([coeffs]))[0]
        rec = _judge(coeffs, sorted(ref[np.isfinite(ref)]))
        # the judge's verdict is that of ±√e's backward radius (ρ₁ = C·u·Σ|a_k||x|^k/|p'(x)|)
        ok = True
        for x in ref[np.isfinite(ref)]:
            w = min(want, key=lambda r: abs(r - mpf(float(x))))
            if w:
                s = sum(abs(mpf(a)) * abs(w) ** (4 - i) for i, a in enumerate(coeffs))
                dp = abs(4 * w**3 + 3 * mpf(coeffs[1]) * w**2 + 2 * mpf(coeffs[2]) * w
                         + mpf(coeffs[3]))
                ok &= abs(mpf(float(x)) - w) <= C_POLY * U * s / dp
            else:
                ok &= float(x) == 0
        assert (rec["status"] == "passed") == (ok and len(ref[np.isfinite(ref)]) == 4), name


@pytest.mark.slow  # a sample of the corpus through the oracle in both dtypes
def test_ordinary_rows_keep_the_original_rule():
    """The corpus rows (a sample of every 25th, both dtypes) take the original call: their
    bounds lie in the ordinary range and its answer passes the certificate."""
    coeffs, kinds, _ = R._table("float64")
    with mp.workdps(O.DIGITS):
        for dtype in (np.float64, np.float32):
            for row in coeffs[::25].astype(dtype):
                assert not O._poly_roots(tuple(map(float, row)))[1], row


def test_the_certificate_refuses_garbage_roots():
    # the old answer for ±1e-160 (garbage ±2.7e-51 beside 1) is refused, the new one certified
    with mp.workdps(O.DIGITS):
        c = [mpf(x) for x in _row(1e-160, 1.0)[:-1]]
        assert not O._certified(c, [mpf(1), mpf("2.7e-51"), mpf("-2.7e-51")], 800)
        assert O._certified(c, [r for r in O.poly_roots(_row(1e-160, 1.0)) if r != 0], 800)
