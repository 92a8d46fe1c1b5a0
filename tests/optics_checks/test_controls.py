"""The suite accepts the reference and a correct float32 implementation, and rejects each
negative control by exactly the checks written for it."""

import contextlib

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import sampling
from optics_checks.context import RunContext
from optics_checks.memo import VerdictMemo
from optics_checks.registry import select

NON_RENDER = ["reflection", "snell", "tir", "energy", "sampling"]
#: Function-level checks a control may be caught by (the cheap stability families too).
FUNCTION_LEVEL = [*NON_RENDER, "roots", "stability_quadratic", "stability_quartic",
                  "intersections", "batch"]


def test_reference_passes_everything_applicable(reference_results):
    bad = {n: r.message for n, r in reference_results.items() if not r.ok}
    assert not bad
    assert all(r.status == "passed" for r in reference_results.values()
               if "render" not in r.name and r.name != "mirrors_image_count")


@pytest.fixture(scope="module")
def reference_sampler_statistics():
    """The sampling checks' per-seed statistics of the reference's own ``sample_sphere``.

    A control that keeps the reference's sampler (the same methods, in float64) is given
    the same samples from the same seeds, so their statistics (4 × 10⁶ samples, ~1.3 CPU-s
    a control) are computed once for all such controls, as one run already shares them
    among its five sampling checks. A control with a sampler of its own computes its own.
    """
    return {}


@contextlib.contextmanager
def _sharing_sampler(control, cache):
    if (any(getattr(control, f) is not getattr(ReferenceAdapter, f)
            for f in ("__init__", "sample_sphere", "_in", "_call"))
            or np.dtype(control.dtype) != np.float64):
        yield
        return
    real = sampling._seed_statistics

    def shared(s):
        key = sampling.seeds(s)
        if key not in cache:
            cache[key] = real(s)
        return cache[key]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sampling, "_seed_statistics", shared)
        yield


class _MemoApartFromSampling(VerdictMemo):
    """A :class:`VerdictMemo` for every check but the sampling group's: those take their
    statistics from :func:`_sharing_sampler`'s cache, which no exchange records (a record
    made while it answers would hold no call, and match any sampler)."""

    def run(self, name, subject, ctx, timeout, func):
        if name in SAMPLING:
            return func(subject)
        return super().run(name, subject, ctx, timeout, func)


SAMPLING = frozenset(c.name for c in select(["sampling"]))


@pytest.fixture(scope="module")
def function_memo():
    """Outcomes shared by the controls of this module: a check whose whole exchange with a
    control replays bit-identical to one recorded for an earlier control (every call's
    inputs and output bits) gives that outcome without its analysis (optics_checks/memo.py,
    tests/optics_checks/test_memo.py); most controls change one function."""
    return _MemoApartFromSampling()


@pytest.mark.slow
@pytest.mark.parametrize("control", controls.NEGATIVE_CONTROLS + controls.RANGE_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_negative_control_fails_exactly_its_checks(control, reference_sampler_statistics,
                                                   function_memo):
    with np.errstate(all="ignore"), _sharing_sampler(control, reference_sampler_statistics):
        results = run_checks(control(), FUNCTION_LEVEL, ctx=RunContext(memo=function_memo))
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)  # not "error"


@pytest.mark.slow  # every function-level check on a peer
def test_correct_float32_implementation_passes_at_float32_precision():
    results = run_checks(controls.Float32Implementation(), NON_RENDER)
    assert {r.name: r.message for r in results if not r.ok} == {}


@pytest.mark.slow  # the mpmath oracle on a peer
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


def test_a_shape_attribute_is_set_inside_the_block_and_restored_after_own_or_inherited():
    from optics_checks.controls import _shape_attribute

    ref = ReferenceAdapter()
    cls = ref._shapes.SHAPES["cone"]
    before = dict(vars(cls))
    inherited = next(n for n in ("closed", "convex", "flat", "povray")
                     if n not in vars(cls) and hasattr(cls, n))
    for name in ("bounding_sphere", inherited):
        with _shape_attribute(ref, "cone", name, lambda original: ("mark", original)):
            assert getattr(cls, name)[0] == "mark"
        assert dict(vars(cls)) == before
