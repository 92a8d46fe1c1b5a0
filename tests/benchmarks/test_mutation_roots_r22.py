"""The sixteenth stop's roots.py survivors (docs/function-checks.md §4): 2021 measured
accuracy-only on the corpus, 169 and 563 live on rows the reference itself fails (184 and
195 are killed by ``roots_quartic_corpus``'s found rows ``tiny-pair-*``,
tests/optics_checks/checks/test_quartic_found.py).

Each changed row is judged by ``roots_quartic_corpus``'s rule against the mpmath clusters
(``_poly_record``), for the mutant and, where it fails, for the reference (the triage's
rule: live only where the reference passes; rows 300 decades apart, a double 0 beside a
simple root ~1e-301, fail the reference too).
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as corpus
from optics_checks.protocol import Subject
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import _poly_record
from reference_tracer import roots as R

CASE = Case("r22", "quartic", "r22", "test", "", "", {})


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


@pytest.fixture(scope="module")
def subject():
    return Subject(ReferenceAdapter())


def _solve(mod, coeffs):
    with np.errstate(all="ignore"):
        return np.asarray(mod.quartic(tuple(coeffs.T))).T


def _tiny_b_terms(rng, n):
    """Monic quartics with one root of magnitude 0.5..1 and three below 1e-285 (real, or
    one real and a pair): every b-term of a factorisation, |be1|, |be2|, |al1·al2|, |b|,
    is then below 2^53·tiny ≈ 2e-292 once scaled, the only rows 169 can change."""
    r = rng.choice([-1.0, 1.0], (n, 4)) * 10.0 ** rng.uniform(-330, -285, (n, 4))
    r[:, 0] = rng.choice([-1.0, 1.0], n) * rng.uniform(0.5, 1.0, n)
    z = r.astype(complex)
    pair = rng.random(n) < 0.5
    z[pair, 2] = r[pair, 2] + 1j * r[pair, 3]
    z[pair, 3] = np.conj(z[pair, 2])
    return np.real(np.array([np.poly(x) for x in z]))


def test_169_changes_only_rows_the_reference_fails_too(by_id, subject):
    """169 stays live: the rows it changes (b-terms below 2^53·tiny) are rows the
    reference fails as well (roots 300 decades apart), so they decide nothing."""
    m = by_id[169]
    assert m.key() not in M.VERDICTS
    mod = S._module(m, "roots_r22_169", "reference_tracer")
    c = np.column_stack([np.ones(1500), _tiny_b_terms(np.random.default_rng(169), 1500)[:, 1:]])
    g0, g1 = _solve(R, c), _solve(mod, c)
    changed, count, _ = S._row_changes(g0, g1)
    assert changed.sum() > 300 and count.sum() > 50  # the premise reaches the change
    idx = np.flatnonzero(changed)
    ref_fails = 0
    for j in idx[np.linspace(0, idx.size - 1, 40).astype(int)]:
        if _poly_record(CASE, subject, c[j], g1[j])["status"] != "passed":
            # the triage's rule: live only where the reference passes the row
            assert _poly_record(CASE, subject, c[j], g0[j])["status"] == "failed", c[j].tolist()
            ref_fails += 1
    assert ref_fails >= 30
    # the big root keeps its bits on every row (only the tiny cluster's reports move)
    big = lambda g: np.nanmax(np.where(np.isfinite(g), np.abs(g), np.nan), axis=1)  # noqa: E731
    assert np.array_equal(big(g0), big(g1))


def test_2021_drops_only_a_pairs_two_copies_on_the_corpus_and_passes(by_id):
    m = by_id[2021]
    assert M.VERDICTS[m.key()][0] == "accuracy"
    mod = S._module(m, "roots_r22_2021", "reference_tracer")
    coeffs, kinds, clusters = corpus._table("float64")
    s = Subject(ReferenceAdapter())
    g0, g1 = _solve(R, coeffs), _solve(mod, coeffs)
    changed, _, _ = S._row_changes(g0, g1)
    assert changed.sum() >= 40
    for j in np.flatnonzero(changed):
        f0, f1 = np.isfinite(g0[j]), np.isfinite(g1[j])
        assert f0.sum() == f1.sum() + 2  # two reports fewer...
        kept = np.sort(g1[j][f1])
        assert all(np.any(g0[j] == x) for x in kept)  # ...the others the same bits
        case = Case(f"{kinds[j]}-{j}", "quartic", kinds[j], "test", "", "", {})
        assert _poly_record(case, s, coeffs[j], g1[j], clusters[j])["status"] == "passed"


@pytest.mark.slow  # the oracle's wide rule: about a CPU-second a row
@pytest.mark.parametrize("row", [(1e-300, 1e10, 0.0, 0.0, -1e-290), (1e-300, 1e300, 0.0, 0.0, 0.0),
                                 (5e-324, 1.0, -1e-310, 1e-320, -1e-310)])
def test_563_changes_only_rows_whose_quotient_a3_over_a4_overflows_where_the_reference_fails(
        by_id, subject, row):
    """563 ((lead ≠ 0) | isfinite(a3/a4)): differs only where a4 ≠ 0 and a3/a4 alone
    overflows. Such a quartic's other three roots are the cubic part's, of magnitude
    below 2 (Cauchy: 1 + max|a_k/a3| with |a3| > 1.8e308·|a4|), one at least real: the
    reference, which reports no root where a quotient overflows, fails every such row,
    so no check the reference passes can hold one (live; docs/function-checks.md §4)."""
    c = np.array([row])
    with np.errstate(over="ignore"):
        assert np.isinf(c[0, 1] / c[0, 0]) and np.isfinite(c[0, 2:] / c[0, 0]).all()
    g0 = _solve(R, c)
    assert not np.isfinite(g0).any()
    assert _poly_record(CASE, subject, c[0], g0[0])["status"] == "failed"
