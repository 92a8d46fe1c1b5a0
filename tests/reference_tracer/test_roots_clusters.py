"""The quartic on clustered roots, judged by the stability checks' rule against mpmath.

Three families the earlier solver failed (found by ``roots_quartic_corpus``'s rule on
1,200 near-triple and 1,500 random quartics): a double root beside a third root at a
relative gap 1e-8..1e-2 (dropped: its factor's discriminant came out negative beyond the
tangent band), a near-triple cluster (a spurious root outside the cluster's radius: the
factorisation was kept at a backward error of ~600u), and a small double root beside
roots 1e3..1e5 times larger (spurious: the largest resolvent root is then itself double
and pairs the two copies apart). Each reported root must lie within the 32u backward
radius of a cluster of the exact roots, and every real root must be reported.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from mpmath import mp

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.protocol import Subject
from optics_checks.stability import oracle as O
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import C_POLY, _poly_record
from reference_tracer.roots import quartic

SUBJECT = Subject(ReferenceAdapter())


def _judge(coeffs) -> dict:
    coeffs = np.asarray(coeffs, dtype=np.float64)
    got = quartic(tuple(np.array([c]) for c in coeffs))[:, 0]
    with mp.workdps(O.DIGITS):
        clusters = O.root_clusters(tuple(map(float, coeffs)), SUBJECT.u, C_POLY)
    return _poly_record(Case("t", "quartic", "", "", "", "", {}), SUBJECT, coeffs, got,
                        clusters)


#: Rows of each family that the earlier solver failed (coefficients, highest first).
FAILED_BEFORE = {
    # roots -0.02967 (double), -0.02939, 0.0495: the double root was dropped
    "double-beside-simple": [1.0, 0.03925574087520848, -0.001764908494738618,
                             -0.00010392625453135996, -1.279459602331987e-06],
    # roots -27.86, -0.0116602 (double), -0.0116586: the double root was dropped
    "double-beside-simple-2": [1.0, 27.899406894926695, 0.9750806387874619,
                               0.011365979637198122, 4.416848519297581e-05],
    # a triple cluster at 9.4026 (radius 9.6e-4) and 9.93: a root 1.6 radii out
    "near-triple": [1.0, -38.13569651468774, 545.270850593965, -3464.4175701487766,
                    8252.80255488092],
    "near-triple-2": [1.0, -101.89885312629661, 3890.948062206273, -65982.23085253683,
                      419255.34408144985],
    # a double root -0.0235 beside -256 and 36.7: a spurious root beside it
    "small-double-beside-large": [1.0, 219.3151841884616, -9379.286304412271,
                                  -441.39263882970766, -5.1901713061644905],
    "small-double-beside-large-2": [1.0, -497.83685450836623, -15815.65086500555,
                                    -190.4570530661635, -0.5734946890745007],
}


@pytest.mark.parametrize("name", sorted(FAILED_BEFORE))
def test_rows_the_earlier_solver_failed(name):
    rec = _judge(FAILED_BEFORE[name])
    assert rec["status"] == "passed", rec


def _signed(mag, sign):
    return mag if sign else -mag


#: Counterexamples of the near-triple property below that the solver failed until the
#: fifteenth stop (docs/stability.md, "Clustered roots the reference still fails"): a double
#: root of the cluster came back as a complex pair that ``_pairs_as_double`` did not accept,
#: the simple root 1.6–1.8ρ beside it counted as one of its copies (within 2ρ, not the
#: judges' radius). Roots as written (np.poly of them is judged); the first was drawn by
#: CI's hypothesis run, the others by fixed-seed samples of the same family (4 of 1,500
#: near-triple draws).
DROPPED_DOUBLE_BEFORE = {
    "double+simple-ci": [-3.1622776601683795, -3.1622776601683795, -3.162144308025163,
                         -1.018151721718182],
    "double+simple-1": [0.5073290556396973, 0.5073290556396973, 0.5073428362951465,
                        -1.2753950475084441],
    "double+simple-2": [0.017711580356451144, 0.017711580356451144, 0.017712241260433765,
                        0.0788047896265525],
    "spread-1": [-0.4516301954698829, -0.45162976818476697, -0.4516499737741009,
                 -0.2022126897452936],
    "spread-2": [-0.24935961530222606, -0.24935958274131168, -0.24936852613660157,
                 -6.394667574545096],
}


@pytest.mark.parametrize("name", sorted(DROPPED_DOUBLE_BEFORE))
def test_a_double_beside_a_close_simple_root_is_kept(name):
    rec = _judge(np.poly(DROPPED_DOUBLE_BEFORE[name]))
    assert rec["status"] == "passed", rec


#: Counterexample of the small-cluster property, kept as a fixed case until the solver is
#: mended (docs/stability.md, "Clustered roots the reference still fails"): drawn by a
#: fixed-seed sample of the family (1 of 900 small-cluster draws).
KNOWN_FAILURES = {
    "near-double-1": [0.008857232562124112, 0.008857234055660123, 217.57919935353232,
                      -33.98104680978527],
}


def _merged_close_pair(rec: dict, lo: float, hi: float, scale: float) -> bool:
    """The documented limit of the solver (reference_tracer/roots.py, ``quartic``): a pair
    of roots closer than about √ε times the largest root may come back as one root, here
    reported between them, which the judge calls spurious."""
    if rec["status"] != "failed" or not rec.get("note", "").startswith("spurious real root"):
        return False
    between = [x for x in rec["reported"] if min(lo, hi) <= x <= max(lo, hi)]
    return bool(between) and abs(hi - lo) < 4 * np.sqrt(2.0 ** -52) * scale


@pytest.mark.xfail(strict=True, reason="known limit of the reference quartic: a pair closer "
                   "than ~√ε × the largest root comes back as one root (docs/stability.md)")
@pytest.mark.parametrize("name", sorted(KNOWN_FAILURES))
def test_known_clustered_failures(name):
    # strict: when the solver is mended these pass, and the xfail must be removed
    rec = _judge(np.poly(KNOWN_FAILURES[name]))
    assert rec["status"] == "passed", rec


@pytest.mark.parametrize("name", sorted(KNOWN_FAILURES))
def test_the_property_sets_aside_exactly_the_known_class(name):
    roots = KNOWN_FAILURES[name]
    rec = _judge(np.poly(roots))
    assert _merged_close_pair(rec, roots[0], roots[1], max(abs(r) for r in roots[2:]))
    passed = _judge(np.poly([1.0, 2.0, 3.0, 4.0]))
    assert not _merged_close_pair(passed, 1.0, 2.0, 4.0)


@pytest.mark.slow  # mpmath roots of many quartics
@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.floats(-2, 2), st.booleans(), st.floats(-8, -2), st.floats(-8, -2),
       st.booleans(), st.booleans(), st.floats(-2, 2), st.booleans(), st.sampled_from(
           ["spread", "double+simple", "symmetric"]))
def test_near_triple_clusters_keep_every_real_root(lr, sr, l1, l2, s1, s2, ls, ss, kind):
    r = _signed(10.0 ** lr, sr)
    d1, d2 = _signed(10.0 ** l1, s1), _signed(10.0 ** l2, s2)
    far = _signed(10.0 ** ls, ss)
    roots = {"spread": [r, r * (1 + d1), r * (1 + d2), far],
             "double+simple": [r, r, r * (1 + d1), far],
             "symmetric": [r, r * (1 + d1), r * (1 - d1), far]}[kind]
    rec = _judge(np.poly(roots))
    assert rec["status"] == "passed", (roots, rec)


@pytest.mark.slow  # mpmath roots of many quartics
@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.floats(-3, -1), st.booleans(), st.floats(3, 5), st.floats(3, 5),
       st.booleans(), st.booleans(), st.sampled_from(["double", "near-double", "pair"]),
       st.floats(-12, -4))
def test_a_small_cluster_beside_roots_1e3_to_1e5_larger(lc, sc, l3, l4, s3, s4, kind, lg):
    c = _signed(10.0 ** lc, sc)
    big = [_signed(abs(c) * 10.0 ** l3, s3), _signed(abs(c) * 10.0 ** l4, s4)]
    if kind == "pair":  # the large roots a complex pair
        big = [complex(big[0], big[1]), complex(big[0], -big[1])]
    second = c if kind != "near-double" else c * (1 + 10.0 ** lg)
    rec = _judge(np.real(np.poly([c, second, *big])))
    if kind == "near-double" and _merged_close_pair(rec, c, second, max(map(abs, big))):
        event("documented limit: a close pair reported as one root")
        return
    assert rec["status"] == "passed", (c, second, big, rec)


#: Rows of normal coefficients whose roots span the float range, which the reference
#: fails (docs/stability.md, "Wide-span rows the reference fails"): scaling ``t = s y`` so
#: that every coefficient is at most 1 underflows the small roots' coefficients, and where
#: a quotient ``a_k / a4`` overflows no root is reported at all. Kept as fixed cases until
#: the solver is mended; none of them is in a check.
WIDE_SPAN_FAILURES = {
    "root-1e300": (1.0, -1e300, -1.0, 1e300, 0.0),  # reports 0 three times and 1e300
    "lead-1e-300": (1e-300, -1.0, 1e-300, 0.0, 1e-305),  # 0 three times for 2.2e-102
    "lead-1e-300-roots-0-1-2": (1e-300, 1.0, -3.0, 2.0, 0.0),  # 0 three times for 0, 1, 2
    "quotient-overflows": (1e-300, 1e10, 0.0, 0.0, -1e10),  # no root; t = 1 is one
}


@pytest.mark.slow  # the wide rule's mpmath clusters: up to seconds a row
@pytest.mark.xfail(strict=True, reason="known defect of the reference quartic: roots "
                   "spanning the float range (docs/stability.md)")
@pytest.mark.parametrize("name", sorted(WIDE_SPAN_FAILURES))
def test_known_wide_span_failures(name):
    # strict: when the solver is mended these pass, and the xfail must be removed
    rec = _judge(WIDE_SPAN_FAILURES[name])
    assert rec["status"] == "passed", rec


@pytest.mark.slow
def test_a_wide_span_failure_is_a_real_root_lost():
    """What the judge says of each: a real root missing, reported too often or spurious
    (the small roots collapsed onto 0), never an error of the judge itself; and the
    overflowing quotient's row reports nothing."""
    notes = {name: _judge(c).get("note", "") for name, c in WIDE_SPAN_FAILURES.items()}
    assert all(n.startswith(("a simple real root is missing", "a root is reported too often",
                             "spurious real root 0.0")) for n in notes.values()), notes
    got = quartic(tuple(np.array([c]) for c in WIDE_SPAN_FAILURES["quotient-overflows"]))
    assert np.isinf(got).all()
