"""The all-negative overflowing normalize case: the reference (float64 and float32)
passes it, a rescale by the largest signed component fails exactly ``stability_vectors``
and only on that case."""

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter

CHECKS = ["stability_vectors", "batch_normalize"]


def test_reference_passes_the_negative_overflow_case():
    for impl in (ReferenceAdapter(), Reference32Adapter()):
        assert {r.name: r.status for r in run_checks(impl, CHECKS)} == {
            "stability_vectors": "passed", "batch_normalize": "passed"}


#: Each vector control and the stability_vectors cases it alone fails.
EXACT_CASES = [
    (controls.SignedMaxNormalize, ["normalize-largest-finite-negative"]),
    # an all-negative row whose squared length underflows: the reference's scaled norm
    # takes max |v_i|; a signed max (mutant 834 of the whole-set census) leaves v as it is
    (controls.SignedMaxTinyNormalize, ["normalize-tiny-negative"]),
    # (1, 1, 1)·5e-324 is 1e-323 long as rounded and (1, −1, 0)·5e-324 5e-324 long: the
    # quotients (0.5, 0.5, 0.5) and (1, −1, 0) (the reference before the twelfth stop);
    # (3, 4, 0)·5e-324 is exactly 5·5e-324 long, so that case passes either way
    (controls.SubnormalLengthNormalize,
     ["normalize-subnormal-diagonal", "normalize-subnormal-pair"]),
]


@pytest.mark.parametrize(("control", "cases"), EXACT_CASES,
                         ids=lambda c: getattr(c, "__name__", ""))
def test_vector_control_fails_exactly_its_cases(control, cases):
    res = {r.name: r for r in run_checks(control(), CHECKS)}
    assert res["batch_normalize"].status == "passed"
    vec = res["stability_vectors"]
    assert vec.status == "failed"
    assert [d["id"] for d in vec.details if d["status"] == "failed"] == cases


@pytest.mark.slow  # a control through every stability family
def test_signed_max_control_fails_exactly_its_checks():
    # every function-level group of tests/optics_checks/test_controls.py, and stability
    groups = ["reflection", "snell", "tir", "energy", "sampling", "roots", "intersections",
              "batch", "stability"]
    for control in controls.VECTOR_NEGATIVE_CONTROLS:
        with np.errstate(all="ignore"):
            results = run_checks(control(), groups)
        assert {r.name for r in results if not r.ok} == control.caught_by
