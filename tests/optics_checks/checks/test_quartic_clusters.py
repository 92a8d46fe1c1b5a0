"""The clustered rows of ``roots_quartic_corpus`` (near-triple, double beside a close
simple root, a small cluster beside roots 1e3..1e5 larger): the controls with the
solver's earlier tolerances fail exactly that check, on rows of the new kinds only; the
stored clusters of those rows are the oracle's; the judge accepts a report that lies in
two clusters' radii when one assignment keeps every count rule."""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R
from optics_checks.protocol import Subject
from optics_checks.stability import oracle as O
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import C_POLY, _poly_record

NEW_KINDS = ("near-triple", "double+close", "cluster+large", "triple", "4-cluster", "spread")
#: Kinds a tolerance control may fail: far-split, double-close-far and pair-between (a
#: tiny near-double root) are clustered too, and so are many pair-over-root rows (a double
#: root under the pair, or a pair near the axis: 4-clusters that 8 eps lets through).
CAUGHT_KINDS = (*NEW_KINDS, "far-split", "double-close-far", "pair-between", "pair-over-root")
FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "sampling", "roots",
                  "stability_quadratic", "stability_quartic", "intersections", "batch"]


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.QUARTIC_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_quartic_control_fails_exactly_the_corpus(control):
    with np.errstate(all="ignore"):
        results = run_checks(control(), FUNCTION_LEVEL)
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    corpus = next(r for r in results if r.name == "roots_quartic_corpus")
    assert corpus.status == "failed"
    bad = [d for d in corpus.details if d["status"] == "failed"]
    assert len(bad) >= 3
    # (and found rows: FOUND holds clustered rows too, pairs near the axis)
    assert {d["id"].rsplit("-", 1)[0] for d in bad
            if not d["id"].startswith("found-")} <= set(CAUGHT_KINDS)


@pytest.mark.parametrize("control", controls.QUARTIC_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_the_control_leaves_the_tracer_as_it_was(control):
    from reference_tracer import roots

    before = (roots._FACTOR_ULPS, roots._ROOT_ULPS)
    with np.errstate(all="ignore"):
        control().solve_quartic(np.array([[1.0, 0.0, -5.0, 0.0, 4.0]]))
    assert (roots._FACTOR_ULPS, roots._ROOT_ULPS) == before


def test_the_reference_passes_every_clustered_row(reference_quartic_corpus):
    res = reference_quartic_corpus
    assert res.status == "passed", res.message
    kinds = {d["id"].rsplit("-", 1)[0] for d in res.details}
    assert set(NEW_KINDS) <= kinds


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
def test_stored_clusters_of_the_new_rows_are_the_oracles(dtype):
    coeffs, kinds, stored = R._table(dtype)
    rows = [i for i, k in enumerate(kinds) if k in (*NEW_KINDS, "pair-over-root")][::29]
    fresh = R.exact_clusters(coeffs[rows], np.dtype(dtype))
    for i, cl in zip(rows, fresh, strict=True):
        got = [R._decode(c) for c in cl]
        assert [c["m"] for c in got] == [c["m"] for c in stored[i]]
        for a, b in zip(got, stored[i], strict=True):
            assert abs(a["centre"] - b["centre"]) <= 1e-30 * (1 + abs(b["centre"]))


def test_a_report_inside_two_radii_may_belong_to_either():
    """Roots 0.002290066298 and 0.002290066607 (a near-double pair 1.3e-7 apart, each a
    cluster of radius 2.6e-10), reported both at their midpoint: each report lies in both
    radii, so one to each keeps every rule; nearest-first gave both to one cluster and
    called the other dropped."""
    s = Subject(ReferenceAdapter())
    coeffs = np.array([1.0, 0.6391481013270828, -0.038752639076128456,
                       0.0001673883440012403, -1.877996164383326e-07])
    with mp.workdps(O.DIGITS):
        clusters = O.root_clusters(tuple(coeffs), s.u, C_POLY)
    pair = sorted(float(mp.re(c["centre"])) for c in clusters
                  if 0.002 < float(mp.re(c["centre"])) < 0.003)
    assert len(pair) == 2
    mid = 0.5 * (pair[0] + pair[1])
    others = [float(mp.re(c["centre"])) for c in clusters
              if not 0.002 < float(mp.re(c["centre"])) < 0.003]
    case = Case("pair", "quartic", "", "", "", "", {})
    got = np.array(sorted([*others, mid, np.nextafter(mid, 1.0)]))
    assert _poly_record(case, s, coeffs, got, clusters)["status"] == "passed"
    # the same pair reported once is still a dropped simple root
    one = np.array(sorted([*others, mid, np.inf]))
    rec = _poly_record(case, s, coeffs, one, clusters)
    assert rec["status"] == "failed" and "missing" in rec["note"]


def test_signed_scale_control_is_the_tracers_measure_but_for_its_defect():
    # weight 0 must answer bit for bit as the reference on the whole corpus (the control's
    # measure is the tracer's, only the β scale differs), and the tracer is left as it was
    import reference_tracer.roots as tracer_roots

    right = tracer_roots._factor_error
    coeffs, _, _ = R._table("float64")
    same = type("W0", (controls.FactorErrorSignedScale,), {"weight": 0.0})()
    with np.errstate(all="ignore"):
        got = same.solve_quartic(coeffs)
        want = ReferenceAdapter().solve_quartic(coeffs)
        wrong = controls.FactorErrorSignedScale().solve_quartic(coeffs)
    assert np.array_equal(got, want)
    assert not np.array_equal(wrong, want)
    assert tracer_roots._factor_error is right


def test_storing_the_corpus_is_atomic(tmp_path, monkeypatch):
    # write_data and append_data regenerate the stored clusters for minutes: a store that
    # fails at its last step must leave the old file whole and no temporary file beside it
    import os

    target = tmp_path / "quartic_corpus.json"
    target.write_text('{"old": true}', encoding="utf-8")

    def refuse(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OSError, match="disk full"):
        R._store(target, {"new": list(range(1000))})
    assert target.read_text(encoding="utf-8") == '{"old": true}'
    assert [p.name for p in tmp_path.iterdir()] == ["quartic_corpus.json"]
    monkeypatch.undo()
    R._store(target, {"new": [1, 2]})
    assert target.read_text(encoding="utf-8") == '{\n"new": [\n1,\n2\n]\n}'
