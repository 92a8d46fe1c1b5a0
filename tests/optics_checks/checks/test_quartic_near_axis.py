"""The root judge's count rule near the real axis (docs/function-checks.md §1): a cluster
with no exactly real member — a complex pair closer to the axis than its backward radius,
together or each root alone — may be reported 0..m times; a real root is never dropped.

Row 631 of ``roots_quartic_corpus`` (kind ``near-real-pair``) is the case: the pair
9.8044 ± 9.04e-7i lies 9.04e-7 from the axis, each root alone a cluster of radius 9.05e-7;
the reference reports neither, which the judge called "a simple real root is missing"
until 2026-12-24, against the rule it states."""

from __future__ import annotations

import mpmath
import numpy as np

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R
from optics_checks.protocol import Subject
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import _poly_record

ROW = 631


def _judge(got, row=ROW):
    coeffs, kinds, clusters = R._table("float64")
    case = Case(f"{kinds[row]}-{row}", "quartic", kinds[row], "test", "", "", {})
    return _poly_record(case, Subject(ReferenceAdapter()), coeffs[row], np.asarray(got),
                        clusters[row])


def test_the_row_holds_a_lone_complex_root_within_its_radius_of_the_axis():
    _, kinds, clusters = R._table("float64")
    assert kinds[ROW] == "near-real-pair"
    lone = [c for c in clusters[ROW] if c["real"] and not c["exact_real"]]
    assert len(lone) == 2 and all(c["m"] == 1 for c in lone)
    assert all(0 < abs(mpmath.im(c["centre"])) <= c["radius"] for c in lone)


def test_dropping_the_near_axis_pair_is_accepted():
    coeffs, _, _ = R._table("float64")
    got = ReferenceAdapter().solve_quartic(coeffs[ROW:ROW + 1])[0]
    assert np.isfinite(got).sum() == 2  # the pair is not reported
    assert _judge(got)["status"] == "passed"
    pair = float(mpmath.re(next(c["centre"] for c in R._table("float64")[2][ROW]
                                if not c["exact_real"])))
    assert _judge([*got[np.isfinite(got)], pair, pair])["status"] == "passed"  # nor twice


def test_a_real_root_is_still_never_dropped():
    coeffs, kinds, _ = R._table("float64")
    got = ReferenceAdapter().solve_quartic(coeffs[ROW:ROW + 1])[0]
    fin = np.sort(got[np.isfinite(got)])
    rec = _judge([fin[1], np.inf, np.inf, np.inf])  # the simple root −0.0658 dropped
    assert rec["status"] == "failed" and "simple real root is missing" in rec["note"]
    clusters = R._table("float64")[2]
    double = next(i for i, k in enumerate(kinds)  # a real double root: never dropped either
                  if k == "double" and any(c["m"] == 2 and c["exact_real"] for c in clusters[i]))
    got = ReferenceAdapter().solve_quartic(coeffs[double:double + 1])[0]
    c = next(c for c in clusters[double] if c["m"] == 2)
    x = float(mpmath.re(c["centre"]))
    kept = [g for g in got if np.isfinite(g) and abs(g - x) > float(c["radius"])]
    rec = _judge([*kept, *[np.inf] * (4 - len(kept))], double)
    assert rec["status"] == "failed" and "multiplicity 2 is missing" in rec["note"]
