"""batch_normalize's zero rows (vecs24, twelfth stop): a zero row beside a row whose length
overflows must get the answer it gets alone. Mutant 875 (``_divide``'s ``huge = inf |
finite`` for ``&``: the overflow rescale applied to every finite row) answers it 0/0."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter

CHECKS = ["batch", "stability_vectors"]


def _failed(impl) -> set[str]:
    with np.errstate(all="ignore"):
        return {r.name for r in run_checks(impl, CHECKS) if not r.ok}


@pytest.mark.parametrize("control", controls.ZERO_ROW_NEGATIVE_CONTROLS[:1] + tuple(
    pytest.param(c, marks=pytest.mark.slow)  # the first control stays quick
    for c in controls.ZERO_ROW_NEGATIVE_CONTROLS[1:]), ids=lambda c: c.__name__)
def test_zero_row_controls_fail_exactly_batch_normalize(control):
    assert _failed(control()) == control.caught_by == {"batch_normalize"}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_the_reference_passes_with_the_zero_rows(dtype):
    (r,) = run_checks(ReferenceAdapter(dtype), ["batch_normalize"])
    assert r.status == "passed", r.message


def test_the_rescale_of_every_finite_row_fails_batch_normalize():
    m = {m.id: m for m in M.enumerate_mutants()}[875]
    impl = ReferenceAdapter()
    impl._vec = S._module(m, "vec_r18_875", "reference_tracer")
    with np.errstate(all="ignore"):
        (r,) = run_checks(impl, ["batch_normalize"])
    assert r.status == "failed" and "depend on the other rows" in r.message, r.message
    assert not np.any(r.counterexample["v"])  # a zero row


def test_the_smallest_detected_zero_row_answer():
    """A finite answer of a zero row is measured against the smallest normal: 1e-323
    (4u of it in float64) passes, 1.5e-323 (the control's) fails."""
    below = type("Below", (controls.ZeroRowNaNBesideOverflow,), {"value": 1e-323})
    (r,) = run_checks(below(), ["batch_normalize"])
    assert r.status == "passed", r.message
