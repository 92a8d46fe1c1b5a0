"""The ``pair-over-root`` rows of ``roots_quartic_corpus`` (a complex pair whose real part
is a root through the other factor): the control with the earlier rule (a pair is a double
root wherever its real part is a root) fails exactly that check, on those rows only; the
reference passes them in both precisions (their stored clusters are checked in
test_quartic_clusters.py)."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter

KIND = "pair-over-root"
FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "sampling", "roots",
                  "stability_quadratic", "stability_quartic", "intersections", "batch"]


def _failed(res) -> list[str]:
    return [d["id"] for d in res.details if d["status"] == "failed"]


@pytest.mark.slow
def test_the_control_fails_exactly_the_corpus_on_pairs_over_roots():
    with np.errstate(all="ignore"):
        results = run_checks(controls.QuarticPairOverAnyRoot(), FUNCTION_LEVEL)
    assert {r.name for r in results if not r.ok} == controls.QuarticPairOverAnyRoot.caught_by
    corpus = next(r for r in results if r.name == "roots_quartic_corpus")
    bad = _failed(corpus)
    assert len(bad) >= 20  # 43 of the 96 rows on this machine
    # besides the found row pair-over-root-4 (a pair over the root −4 of t(t + 4))
    assert {b.rsplit("-", 1)[0] for b in bad if not b.startswith("found-")} == {KIND}
    assert all(d["note"] == "a root is reported too often"
               for d in corpus.details if d["status"] == "failed")


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
def test_the_control_in_both_precisions_and_the_reference_passes(dtype):
    with np.errstate(all="ignore"):
        (ref,) = run_checks(ReferenceAdapter(dtype=dtype), ["roots_quartic_corpus"])
        (bad,) = run_checks(controls.QuarticPairOverAnyRoot(dtype=dtype),
                            ["roots_quartic_corpus"])
    assert ref.status == "passed", ref.message
    assert sum(d["id"].startswith(KIND) for d in ref.details) == 96
    assert bad.status == "failed"
    assert {b.rsplit("-", 1)[0] for b in _failed(bad) if not b.startswith("found-")} == {KIND}


def test_the_control_leaves_the_tracer_as_it_was():
    from reference_tracer import roots

    before = roots._pairs_as_double
    with np.errstate(all="ignore"):
        got = controls.QuarticPairOverAnyRoot().solve_quartic(
            np.array([[1.0, 1.0, 1.0, 1.0, 0.0]]))
    assert roots._pairs_as_double is before
    assert sorted(got[0]) == [-1.0, 0.0, 0.0, 0.0]  # the defect, re-introduced


def test_the_judge_takes_a_root_of_radius_0():
    """t(t+1)(t²+1): the root 0 has radius 0 (no constant term, Σ|a_k||0|^k = 0); the judge
    divided by it. (−1, 0) passes, the earlier (−1, 0, 0, 0) reports 0 too often."""
    from mpmath import mp

    from optics_checks.protocol import Subject
    from optics_checks.stability import oracle as O
    from optics_checks.stability.catalogue import Case
    from optics_checks.stability.checks import C_POLY, _poly_record

    s, coeffs = Subject(ReferenceAdapter()), np.array([1.0, 1.0, 1.0, 1.0, 0.0])
    with mp.workdps(O.DIGITS):
        clusters = O.root_clusters(tuple(coeffs), s.u, C_POLY)
    assert any(c["radius"] == 0 for c in clusters)
    case = Case("t", "quartic", "", "", "", "", {})
    assert _poly_record(case, s, coeffs, np.array([-1.0, 0.0, np.inf, np.inf]),
                        clusters)["status"] == "passed"
    bad = _poly_record(case, s, coeffs, np.array([-1.0, -0.0, -0.0, -0.0]), clusters)
    assert bad["status"] == "failed" and bad["note"] == "a root is reported too often"
