"""The suite accepts the reference and a correct float32 implementation, and rejects each
negative control by exactly the checks written for it."""

import numpy as np
import pytest

from optics_checks import controls, run_checks

NON_RENDER = ["reflection", "snell", "tir", "energy", "sampling"]
#: Function-level checks a control may be caught by (the cheap stability families too).
FUNCTION_LEVEL = [*NON_RENDER, "roots", "stability_quadratic", "stability_quartic",
                  "intersections", "batch"]


def test_reference_passes_everything_applicable(reference_results):
    bad = {n: r.message for n, r in reference_results.items() if not r.ok}
    assert not bad
    assert all(r.status == "passed" for r in reference_results.values()
               if "render" not in r.name and r.name != "mirrors_image_count")


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.NEGATIVE_CONTROLS + controls.RANGE_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_negative_control_fails_exactly_its_checks(control):
    with np.errstate(all="ignore"):
        results = run_checks(control(), FUNCTION_LEVEL)
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)  # not "error"


def test_correct_float32_implementation_passes_at_float32_precision():
    results = run_checks(controls.Float32Implementation(), NON_RENDER)
    assert {r.name: r.message for r in results if not r.ok} == {}


def test_float32_code_declared_float64_is_held_to_float64_accuracy():
    results = run_checks(controls.Float32ClaimingFloat64(),
                         ["reflection", "snell_oracle", "fresnel_energy"])
    assert all(r.status == "failed" for r in results)


@pytest.mark.parametrize("threshold", [5e-10, 1e-6, 0.05])
@pytest.mark.parametrize("defect", [controls.GrazingRetro, controls.GrazingPassThrough,
                                    controls.GrazingNaN], ids=lambda c: c.__name__)
def test_grazing_only_defects_are_caught_at_every_threshold(defect, threshold):
    # Sensitivity sweep: a reflect that is wrong only below |d·n| = threshold, from 5e-10
    # (only the dedicated grazing cases reach it) to 0.05, fails the exact-mirror check.
    impl = type("Defect", (defect,), {"threshold": threshold})()
    with np.errstate(all="ignore"):
        (res,) = run_checks(impl, ["reflection_oracle"])
    assert res.status == "failed"
    assert abs(res.counterexample["cos_i"]) < threshold


def test_nan_answer_is_a_failure_with_that_case_as_counterexample():
    with np.errstate(all="ignore"):
        (res,) = run_checks(controls.GrazingNaN(), ["reflection_oracle"])
    assert res.worst_error == float("inf") and abs(res.counterexample["cos_i"]) < 5e-10
