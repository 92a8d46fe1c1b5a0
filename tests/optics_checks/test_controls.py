"""The suite accepts the reference and a correct float32 implementation, and rejects each
negative control by exactly the checks written for it."""

import pytest

from optics_checks import controls, run_checks

NON_RENDER = ["reflection", "snell", "tir", "energy", "sampling"]


def test_reference_passes_everything_applicable(reference_results):
    bad = {n: r.message for n, r in reference_results.items() if not r.ok}
    assert not bad
    assert all(r.status == "passed" for r in reference_results.values()
               if "render" not in r.name and r.name != "mirrors_image_count")


@pytest.mark.parametrize("control", controls.NEGATIVE_CONTROLS, ids=lambda c: c.__name__)
def test_negative_control_fails_exactly_its_checks(control):
    results = run_checks(control(), NON_RENDER)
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
