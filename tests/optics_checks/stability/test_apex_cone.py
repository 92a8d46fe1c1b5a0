"""The apex cases of ``stability_self_intersection`` (twelfth stop, apex24): rays from a
cone's exact apex, their closed-form answers, and the control that fails exactly them."""

import numpy as np
import pytest
from mpmath import mp, mpf

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.protocol import Subject
from optics_checks.stability import by_family, checks, spawned
from optics_checks.stability import oracle as O

APEX = ("apex-cone-capped", "apex-cone-open")
DTYPES = ("float64", "float32")
#: The function-level groups of tests/optics_checks/test_controls.py (intersect_spawned's
#: check is not among them: it is added by name).
FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "sampling", "roots",
                  "stability_quadratic", "stability_quartic", "intersections", "batch"]


def _frame(shape):
    apex, base = O.vec(shape["apex"]), O.vec(shape["base"])
    h = O.vnorm(O.vsub(base, apex))
    return apex, O.vmul(1 / h, O.vsub(base, apex)), h, mp.atan(mpf(shape["radius"]) / h)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("kind", APEX)
def test_apex_rays_start_at_the_exact_apex_with_closed_form_answers(kind, dtype):
    batches = spawned.rays(kind, dtype)
    assert len(batches) == len(spawned.SCALES)
    sizes = set()
    for b in batches:
        (shape,) = b["shapes"]
        assert shape["capped"] is (kind == "apex-cone-capped")
        # the point is the rounded shape's own apex, bit for bit: exact
        assert all(np.array_equal(p, np.array(shape["apex"], dtype=np.float64))
                   for p in b["points"])
        with mp.workdps(O.DIGITS):
            apex, u, h, alpha = _frame(shape)
            sizes.add(float(h))
            for d, t in zip(b["directions"], b["t"], strict=True):
                dh = O.vunit(O.vec(d))
                c = O.vdot(dh, u)
                # within 0.9α of ±û after rounding (clear of the generators)
                assert abs(c) >= mp.cos(spawned.APEX_CONE * alpha) * (1 - mpf(2) ** -20)
                if c > 0 and kind == "apex-cone-capped":
                    # into the solid: the base plane at H/(d̂·û), nothing nearer
                    assert abs(mpf(t) - h / c) <= mpf(2) ** -50 * h / c
                else:
                    assert t == np.inf  # outward, or out through the open base
    assert max(sizes) / min(sizes) > 1e15  # scales 1e-8..1e8


@pytest.mark.parametrize("adapter", [ReferenceAdapter, pytest.param(  # float64 stays quick
    Reference32Adapter, marks=pytest.mark.slow)], ids=lambda a: a.__name__)
def test_the_reference_passes_the_apex_cases_in_both_dtypes(adapter):
    with np.errstate(all="ignore"):
        res = checks.stability_self_intersection(Subject(adapter()))
    rec = {d["id"]: d for d in res.details}
    for cid in APEX:
        assert rec[cid]["status"] == "passed", rec[cid]
        assert rec[cid]["failing_rays"] == 0


@pytest.mark.slow  # a control through the function-level groups
def test_refinement_nan_at_the_apex_fails_exactly_the_apex_cases():
    with np.errstate(all="ignore"):
        (res,) = run_checks(controls.ConeApexRefineNaN(), ["stability_self_intersection"])
    assert res.status == "failed"
    failed = {d["id"]: d for d in res.details if d["status"] == "failed"}
    assert set(failed) == set(APEX)
    # every ray answers NaN; on the open cone every exact answer is a miss, so only the
    # NaN rule fails it
    assert all(d["failing_rays"] == d["rays"] and d["what"] == "NaN" for d in failed.values())


def test_a_nan_answer_to_an_expected_miss_fails():
    class NaNMiss(ReferenceAdapter):
        def intersect_spawned(self, shapes, surface, points, directions):
            t = super().intersect_spawned(shapes, surface, points, directions)
            return np.where(np.isinf(t), np.nan, t)

    with np.errstate(all="ignore"):
        res = checks.stability_self_intersection(Subject(NaNMiss()))
    rec = {d["id"]: d for d in res.details}
    assert rec["apex-cone-open"]["status"] == "failed"
    assert rec["acne-plane-grazing"]["status"] == "failed"  # every answer there is a miss


@pytest.mark.slow  # every function-level check on the control
def test_apex_control_fails_exactly_stability_self_intersection():
    control = controls.ConeApexRefineNaN
    with np.errstate(all="ignore"):
        results = run_checks(control(), [*FUNCTION_LEVEL, "stability_self_intersection"])
    assert {r.name for r in results if not r.ok} == control.caught_by
    assert all(r.status == "failed" for r in results if not r.ok)  # not "error"


def test_the_apex_cases_are_in_the_family():
    assert set(APEX) <= {c.id for c in by_family("self_intersection")}
