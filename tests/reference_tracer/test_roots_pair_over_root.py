"""A complex pair over a real root: taken as a double root only where it is one.

Until the eleventh stop of 2026-12-24 the quartic reported a complex pair ``x ± iy`` as the
double real root ``x`` wherever ``x`` was a root within the backward error — necessary, not
sufficient: the pair ``±i`` of ``t(t+1)(t²+1)`` has real part 0, a root through the other
factor, and came back as ``(−1, 0, 0, 0)``. Now ``x`` must be a cluster of at least two roots
more than are reported there (docs/function-checks.md §2, pairs as doubles). Judged by the
stability checks' rule against the mpmath clusters, in float64 and float32.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import mp

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.protocol import Subject
from optics_checks.stability import oracle as O
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import C_POLY, _poly_record
from reference_tracer import roots
from reference_tracer.roots import quartic

SUBJECTS = {dt: Subject(ReferenceAdapter(dtype=dt)) for dt in ("float64", "float32")}


def _judge(coeffs, dtype: str = "float64") -> tuple[dict, np.ndarray]:
    s = SUBJECTS[dtype]
    given_ = s.exact(np.asarray(coeffs, dtype=np.float64)[None])
    with np.errstate(all="ignore"):
        got = s.solve_quartic(given_)[0]
    with mp.workdps(O.DIGITS):
        clusters = O.root_clusters(tuple(map(float, given_[0])), s.u, C_POLY)
    rec = _poly_record(Case("t", "quartic", "", "", "", "", {}), s, given_[0], got, clusters)
    return rec, got


def _real(got) -> list[float]:
    return sorted(float(x) for x in got if np.isfinite(x))


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
def test_the_pair_over_the_other_factors_root_is_not_a_root(dtype):
    # t(t+1)(t²+1): real roots −1, 0; t²(t²+1): 0 twice (the earlier −1, 0, 0, 0 / 0 ×4)
    for coeffs, want in (([1.0, 1.0, 1.0, 1.0, 0.0], [-1.0, 0.0]),
                         ([1.0, 0.0, 1.0, 0.0, 0.0], [0.0, 0.0])):
        got = quartic([np.array([c], dtype=dtype) for c in coeffs])[:, 0]
        assert _real(got) == want
        assert _judge(coeffs, dtype)[0]["status"] == "passed"


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
@pytest.mark.parametrize("x0", [1.0, -3.5, 1e-3, 700.0])
@pytest.mark.parametrize("y_rel", [1.0, 1e-2, 1e-4])
def test_a_pair_over_a_simple_or_double_root_adds_nothing(dtype, x0, y_rel):
    """(t − x0)(t − s)((t − x0)² + y²) and (t − x0)²((t − x0)² + y²): judged right; and
    where the pair is well outside a 4-cluster's radius ``(32u)^(1/4)·|x0|`` (inside it the
    judge rightly accepts 1..4 reports), x0 is reported once (twice), never 3 (4) times."""
    y = abs(x0) * y_rel
    far = y_rel >= 10.0 * (32.0 * SUBJECTS[dtype].u) ** 0.25
    for other, m in ((-2.0 * x0 - 1.0, 1), (x0, 2)):
        rec, got = _judge(np.real(np.poly([x0, other, x0 + 1j * y, x0 - 1j * y])), dtype)
        assert rec["status"] == "passed", (x0, other, y, got, rec.get("note"))
        if far:
            assert sum(abs(g - x0) <= 1e-3 * abs(x0) for g in _real(got)) == m


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
@pytest.mark.parametrize("delta", [0.0, 1e-9, 1e-4])
@pytest.mark.parametrize("centre", [1.0, -0.02])
def test_genuine_clusters_keep_their_roots(dtype, delta, centre):
    """(t − c)⁴ and (t − c)²(t − c(1 + δ))², whose factors may come back as complex pairs
    (split clusters): every real cluster reported, within its radius, ≤ m times."""
    for rts in ([centre] * 4, [centre, centre, centre * (1 + delta), centre * (1 + delta)],
                [centre, centre * (1 + delta), centre * (1 - delta), 3.0 * centre]):
        rec, got = _judge(np.poly(rts), dtype)
        assert rec["status"] == "passed", (rts, got, rec.get("note"))
        assert _real(got), rts


def test_the_rule_accepts_a_subset_of_the_earlier_one():
    """Every pair taken as a double root has a real part that is a root within the backward
    error (the earlier test, j = 0 of the new one), on random pairs near and far."""
    rng = np.random.default_rng(5)
    a, b, c, d = rng.normal(size=(4, 4000)) * 10.0 ** rng.uniform(-1, 1, (4, 4000))
    x = np.where(rng.random((4, 4000)) < 0.5, rng.normal(size=(4, 4000)), np.nan)
    x[1], x[3] = x[0], x[2]
    y = np.full((4, 4000), np.inf)
    new = roots._pairs_as_double(x, y, a, b, c, d)
    assert not np.any(new & ~roots._near_root(x, a, b, c, d))


def _family(lx0, zero, sx, ly, ld, exact, other_kind, lo, so):
    x0 = 0.0 if zero else (10.0 ** lx0) * (1 if sx else -1)
    scale = abs(x0) if x0 else 10.0 ** lx0
    delta = 0.0 if exact else scale * 10.0 ** ld
    y = scale * 10.0 ** ly
    other = x0 if other_kind else (10.0 ** lo) * (1 if so else -1)
    return [x0, other, x0 + delta + 1j * y, x0 + delta - 1j * y]


@pytest.mark.slow  # mpmath roots of many quartics
@pytest.mark.parametrize("dtype", ["float64", "float32"])
@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.floats(-3, 3), st.booleans(), st.booleans(), st.floats(-6, 0), st.floats(-12, -2),
       st.booleans(), st.booleans(), st.floats(-3, 3), st.booleans())
def test_pairs_over_roots_are_judged_right(dtype, lx0, zero, sx, ly, ld, exact, other_kind,
                                           lo, so):
    rts = _family(lx0, zero, sx, ly, ld, exact, other_kind, lo, so)
    rec, got = _judge(np.real(np.poly(rts)), dtype)
    assert rec["status"] == "passed", (rts, got, rec.get("note"))
