"""The found rows of ``roots_quartic_corpus`` (:data:`optics_checks.checks.roots.FOUND`):
their stored clusters are the oracle's, the reference passes them in both precisions, and
the control with a looser root test fails exactly that check, on found rows only."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import roots as R

FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "sampling", "roots",
                  "stability_quadratic", "stability_quartic", "intersections", "batch"]


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_found_rows_are_stored_with_the_oracles_clusters(dtype):
    coeffs, kinds, stored = R._table(dtype)
    first = len(kinds) - len(R.FOUND)
    assert [k for k in kinds[first:]] == [f"found-{label}" for label, _ in R.FOUND]
    assert np.array_equal(coeffs[first:], np.array([row for _, row in R.FOUND]))
    rows = [first, first + 5, len(kinds) - 1]
    fresh = R.exact_clusters(coeffs[rows], np.dtype(dtype))
    for i, cl in zip(rows, fresh, strict=True):
        again = [R._decode(c) for c in cl]
        assert [(c["m"], c["real"], c["exact_real"]) for c in again] == \
            [(c["m"], c["real"], c["exact_real"]) for c in stored[i]]


@pytest.mark.parametrize("adapter", [ReferenceAdapter, pytest.param(  # float64 stays quick
    Reference32Adapter, marks=pytest.mark.slow)], ids=lambda a: a.__name__)
def test_the_reference_passes_the_found_rows(adapter, reference_quartic_corpus):
    if adapter is ReferenceAdapter:  # the same run as test_quartic_clusters.py's, shared
        res = reference_quartic_corpus
    else:
        (res,) = run_checks(adapter(), ["roots_quartic_corpus"])
    assert res.status == "passed", res.message
    assert sum(d["id"].startswith("found-") for d in res.details) == len(R.FOUND)


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.FOUND_NEGATIVE_CONTROLS, ids=lambda c: c.__name__)
def test_found_control_fails_exactly_the_corpus(control):
    with np.errstate(all="ignore"):
        results = run_checks(control(), FUNCTION_LEVEL)
    assert {r.name for r in results if not r.ok} == control.caught_by
    corpus = next(r for r in results if r.name == "roots_quartic_corpus")
    bad = [d["id"] for d in corpus.details if d["status"] == "failed"]
    assert len(bad) == 4 and all(b.startswith("found-") for b in bad)


@pytest.mark.parametrize(("ulps", "caught"), [(8.108, False), (8.116, True)])
def test_found_control_smallest_detected(ulps, caught):
    wrong = type("Q", (controls.QuarticLooseRootTest,), {"ulps": ulps})()
    with np.errstate(all="ignore"):
        (res,) = run_checks(wrong, ["roots_quartic_corpus"])
    assert (res.status == "failed") == caught


@pytest.mark.parametrize(("ulps", "caught"), [
    # 16 is the tracer's own _CLUSTER_ULPS: that case is the reference, whose pass of the
    # whole corpus stays quick (test_the_reference_passes_the_found_rows)
    pytest.param(16.0, False, marks=pytest.mark.slow), (16.4, False), (16.6, True), (17.0, True)])
def test_the_count_radius_decides_the_double_beside_a_simple_root(ulps, caught):
    # found-double-beside-simple (fifteenth stop): its simple root lies 1.016 of the
    # double's radius from it, so a pair test counting reports within sqrt(ulps/16) of the
    # judge's radius takes it for one of the double's copies from ulps = 16 * 1.016**2 =
    # 16.5 on and drops the double (mutant 2017 is 17); no other row of the check fails
    wrong = type("Q", (controls._QuarticTolerance,), {"patch": {"_CLUSTER_ULPS": ulps}})()
    with np.errstate(all="ignore"):
        (res,) = run_checks(wrong, ["roots_quartic_corpus"])
    bad = [d["id"] for d in res.details if d["status"] == "failed"]
    assert bad == (["found-double-beside-simple-1267"] if caught else [])
    assert (res.status == "failed") == caught


def test_found_control_leaves_the_tracer_as_it_was():
    from reference_tracer import roots

    before = roots._ROOT_ULPS
    with np.errstate(all="ignore"):
        controls.QuarticLooseRootTest().solve_quartic(np.array([[1.0, 0.0, -5.0, 0.0, 4.0]]))
    assert roots._ROOT_ULPS == before


@pytest.mark.slow
def test_overflow_control_fails_exactly_stability_quartic():
    control = controls.QuarticUnguardedQuotients
    with np.errstate(all="ignore"):
        results = run_checks(control(), FUNCTION_LEVEL)
    assert {r.name for r in results if not r.ok} == control.caught_by
    (quartic,) = (r for r in results if r.name == "stability_quartic")
    assert "LinAlgError" in quartic.message


def test_the_overflowing_quotients_have_no_real_root():
    from optics_checks.stability.catalogue import QUOTIENT_OVERFLOW
    from optics_checks.stability.checks import C_POLY
    from optics_checks.stability.oracle import root_clusters

    ((_, _, data),) = QUOTIENT_OVERFLOW
    c = np.array(data["coeffs"])
    with np.errstate(over="ignore"):
        assert np.isinf(c[2] / c[0]) and np.all(np.isfinite(c))
    assert not any(cl["real"] for cl in root_clusters(tuple(c), 2.0**-53, C_POLY))
    with np.errstate(all="ignore"):
        got = ReferenceAdapter().solve_quartic(c[None, :])
    assert not np.isfinite(got).any()


def _factor_error_floors(floors):
    """``roots._factor_error`` with the floor ``tiny`` of each residual's denominator
    scaled by ``floors`` (the reference's is 1, 1, 1, 1)."""
    from reference_tracer import precision

    def err(a, b, c, d, al1, be1, al2, be2):
        tiny = precision.of(a).tiny
        fa, fb, fc, fd = (f * tiny for f in floors)
        e = np.abs(al1 + al2 - a) / (np.abs(al1) + np.abs(al2) + np.abs(a) + fa)
        t = al1 * al2
        e += np.abs(be1 + be2 + t - b) / (np.abs(be1) + np.abs(be2) + np.abs(t) + np.abs(b) + fb)
        u, v = al1 * be2, al2 * be1
        e += np.abs(u + v - c) / (np.abs(u) + np.abs(v) + np.abs(c) + fc)
        w = be1 * be2
        e += np.abs(w - d) / (np.abs(w) + np.abs(d) + fd)
        return e

    return err


@pytest.mark.parametrize(("floors", "caught"), [((1, 1, 1, 1), False), ((1, 1, -1, 1), True),
                                                ((1, 1, 1, -1), True)])
def test_the_backward_errors_floor_decides_the_tiny_pair_rows(floors, caught):
    # found-tiny-pair-* (sixteenth stop): the factors' c- and d-terms lie below 2^53·tiny,
    # where a floor of −tiny (mutants 184 and 195) makes the backward error negative or
    # infinite: a spurious double 0, or two spurious roots beside the axis; no other row
    # of the check fails. The patched copy with the reference's floors is the reference.
    wrong = type("Q", (controls._QuarticTolerance,),
                 {"patch": {"_factor_error": _factor_error_floors(floors)}})()
    with np.errstate(all="ignore"):
        (res,) = run_checks(wrong, ["roots_quartic_corpus"])
    bad = [d["id"] for d in res.details if d["status"] == "failed"]
    assert bad == (["found-tiny-pair-off-axis-1268", "found-tiny-pair-real-1269"]
                   if caught else [])
