"""The ``pair-over-root`` rows of ``roots_quartic_corpus`` (a complex pair whose real part
is a root through the other factor): the control with the earlier rule (a pair is a double
root wherever its real part is a root) fails exactly that check, on those rows only; the
reference passes them in both precisions; their stored clusters are the oracle's."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R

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
    assert {b.rsplit("-", 1)[0] for b in bad} == {KIND}
    assert all(d["note"] == "a root is reported too often"
               for d in corpus.details if d["status"] == "failed")


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_the_control_in_both_precisions_and_the_reference_passes(dtype):
    with np.errstate(all="ignore"):
        (ref,) = run_checks(ReferenceAdapter(dtype=dtype), ["roots_quartic_corpus"])
        (bad,) = run_checks(controls.QuarticPairOverAnyRoot(dtype=dtype),
                            ["roots_quartic_corpus"])
    assert ref.status == "passed", ref.message
    assert sum(d["id"].startswith(KIND) for d in ref.details) == 96
    assert bad.status == "failed" and {b.rsplit("-", 1)[0] for b in _failed(bad)} == {KIND}


def test_the_control_leaves_the_tracer_as_it_was():
    from reference_tracer import roots

    before = roots._pairs_as_double
    with np.errstate(all="ignore"):
        got = controls.QuarticPairOverAnyRoot().solve_quartic(
            np.array([[1.0, 1.0, 1.0, 1.0, 0.0]]))
    assert roots._pairs_as_double is before
    assert sorted(got[0]) == [-1.0, 0.0, 0.0, 0.0]  # the defect, re-introduced


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_stored_clusters_of_the_new_rows_are_the_oracles(dtype):
    coeffs, kinds, stored = R._table(dtype)
    rows = [i for i, k in enumerate(kinds) if k == KIND][::13]  # a sample
    fresh = R.exact_clusters(coeffs[rows], np.dtype(dtype))
    for i, cl in zip(rows, fresh, strict=True):
        got = [R._decode(c) for c in cl]
        assert [c["m"] for c in got] == [c["m"] for c in stored[i]]
        for a, b in zip(got, stored[i], strict=True):
            assert abs(a["centre"] - b["centre"]) <= 1e-30 * (1 + abs(b["centre"]))
