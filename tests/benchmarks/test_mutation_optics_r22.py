"""The TIR tie of ``refract`` and ``cos_transmitted`` (mutants 17 and 39, ``k < 0`` →
``k <= 0``; docs/function-checks.md §4, sixteenth stop): accuracy-only, declared in
benchmarks/mutation.py's VERDICTS.

Each mutant changes a row only where the computed ``k = 1 − η² sin²θi`` is exactly 0: the
TIR flag flips (and ``refract``'s ``t``, which the protocol leaves free under TIR), ``cos θt``
is 0 either way. Every such row lies within rounding of the critical angle, where the
protocol's backward box (K ulps of each input, optics_checks/protocol.py) holds inputs of
both answers: ``oracle.snell_box`` gives ``k_lo ≤ 0 < k_hi`` there, so the TIR decision is
free (``refraction``'s checks accept either). The inputs are aimed at the tie: for each η a
scan of ±400 ulps of ``cos θi`` around the critical cosine keeps every ``k == 0`` row.
"""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks import oracle
from reference_tracer import optics

IDS = (17, 39)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _ties(dtype, rng) -> tuple[np.ndarray, np.ndarray]:
    """(cos θi, η) rows around the critical angle of many η: every computed k == 0 row of
    a ±400-ulp scan, beside the scan's other rows (k of both signs)."""
    etas = np.concatenate([[1.0, 1.5, 2.0, 1.3333, 4.0, 1.0 + 2.0**-20, 1.0 + 1e-3],
                           1.0 + 10.0 ** rng.uniform(-6, 0.5, 20)]).astype(dtype)
    cs, es = [], []
    for eta in etas:
        c0 = np.sqrt(max(0.0, 1.0 - 1.0 / (float(eta) * float(eta))))
        steps = np.arange(-400, 401)
        c = np.clip(np.asarray(c0, dtype) + steps * np.spacing(np.asarray(max(c0, 1e-30), dtype)),
                    0.0, 1.0).astype(dtype)
        cs.append(c)
        es.append(np.full(c.shape, eta, dtype))
    return np.concatenate(cs), np.concatenate(es)


def _k(c, eta):
    sin2 = np.maximum(0.0, (1.0 - c) * (1.0 + c))
    return 1.0 - eta * eta * sin2


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("mid", IDS)
def test_the_tie_mutant_changes_only_rows_with_k_exactly_zero_where_tir_is_free(mid, dtype,
                                                                                 by_id):
    m = by_id[mid]
    mod = S._module(m, f"optics_r22_{mid}", "reference_tracer")
    c, eta = _ties(dtype, np.random.default_rng(mid))
    if mid == 39:
        want, got = optics.cos_transmitted(c, eta), mod.cos_transmitted(c, eta)
    else:  # d at cos θi from the normal +z: −d·n is c exactly (the other terms are 0)
        s = np.sqrt(np.maximum(0.0, (1.0 - c) * (1.0 + c))).astype(dtype)
        d = np.stack([s, np.zeros_like(s), -c])
        n = np.broadcast_to(np.array([[0.0], [0.0], [1.0]], dtype), d.shape)
        want, got = optics.refract(d, n, eta), mod.refract(d, n, eta)
    tie = _k(c, eta) == 0.0
    assert tie.sum() >= 20 and (~tie).sum() > 0  # the scan reaches the tie, and beyond it
    (v0, f0), (v1, f1) = want, got
    changed = (f0 != f1) | ~np.all(v0 == v1, axis=0)
    assert np.array_equal(changed, tie)  # every tie row flips, nothing else moves
    assert not f0[tie].any() and f1[tie].all()
    if mid == 39:
        assert same_bits(v0, v1)  # cos θt is √0 = 0 either way
    # the protocol's box holds inputs of both answers at the changed rows (200 of them,
    # evenly spread over the scan's η: the box's mpmath costs ~1 ms a row)
    at = np.flatnonzero(tie)[np.linspace(0, tie.sum() - 1, 200).astype(int)]
    e64, c64 = eta[at].astype(np.float64), c[at].astype(np.float64)
    dc = oracle.scalar_box(c64, np.dtype(dtype))  # |Δ cos θi| within K ulps of cos θi
    if mid == 17:  # the box of d and n, as refraction's checks take it
        dc = oracle.cos_i_box(d[:, at].T.astype(np.float64), n[:, at].T.astype(np.float64),
                              np.dtype(dtype))
    k_lo, k_hi, _, _ = oracle.snell_box(c64, e64, dc, oracle.scalar_box(e64, np.dtype(dtype)))
    assert np.all(k_lo <= 0.0) and np.all(k_hi > 0.0)


def test_both_are_declared_accuracy_only(by_id):
    for mid in IDS:
        verdict, reason = M.VERDICTS[by_id[mid].key()]
        assert verdict == "accuracy" and "test_mutation_optics_r22.py" in reason
