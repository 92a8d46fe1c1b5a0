"""The reference passes every case in float64; the float32 run fails the known float32-hard
cases (a negative control); naive implementations fail the cases written against them."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter


def _details(results):
    return {d["id"]: d for r in results for d in (r.details or [])}


@pytest.fixture(scope="module")
def ref32_results():
    from optics_checks.adapters.reference32 import Reference32Adapter

    return run_checks(Reference32Adapter(), ["stability"])


def test_reference_passes_every_case_in_float64(reference_results):
    stab = [r for r in reference_results.values() if r.group == "stability"]
    assert len(stab) == 9 and all(r.status == "passed" for r in stab), \
        {r.name: r.message for r in stab if r.status != "passed"}
    det = _details(stab)
    assert all(d["status"] == "passed" for d in det.values())
    assert det["refract-critical-minus-1e-9"]["ratio"] < 1


def test_float32_run_fails_the_float32_hard_cases(ref32_results):
    det = _details(ref32_results)
    failed = {i for i, d in det.items() if d["status"] == "failed"}
    # the reference's 256-ulp spawn offset is 3e-5 relative in float32: the 1e-5 shell leaks
    assert {"thin-shell-sphere-1e-5", "thin-shell-plane-1e-5", "quartic-1010-04"} <= failed
    # 1e-9 rad from critical is inside float32's rounding band: either answer is legitimate
    assert det["refract-critical-minus-1e-9"]["status"] == "ambiguous"
    assert det["quartic-1010-03"]["status"] == "n/a"  # coefficients to 1e199 overflow
    assert all(r.status in ("passed", "failed") for r in ref32_results)


class Naive(ReferenceAdapter):
    """Textbook formulas where the catalogue says they break."""

    name = "naive"

    def solve_quadratic(self, coeffs):
        a, b, c = np.asarray(coeffs).T
        sq = np.sqrt(b * b - 4 * a * c)
        return np.stack([(-b - sq) / (2 * a), (-b + sq) / (2 * a)], axis=1)

    def intersect(self, shape, origins, directions):
        if shape["shape"] != "sphere":
            return super().intersect(shape, origins, directions)
        oc = origins - np.asarray(shape["center"])
        b = np.sum(oc * directions, axis=1)
        disc = b * b - (np.sum(oc * oc, axis=1) - shape["radius"] ** 2)
        with np.errstate(invalid="ignore"):
            t0, t1 = -b - np.sqrt(disc), -b + np.sqrt(disc)
        t = np.where(t0 > 0, t0, np.where(t1 > 0, t1, np.inf))
        return np.where(disc >= 0, t, np.inf)

    def normalize(self, v):
        return v / np.linalg.norm(v, axis=1, keepdims=True)

    def intersect_spawned(self, shapes, surface, points, directions):
        t = np.full(len(points), np.inf)
        o = points + 1e-3 * directions  # RTIOW's t_min = 0.001
        for s in shapes:
            t = np.minimum(t, super().intersect(s, o, directions))
        return t + 1e-3


class SignZero(ReferenceAdapter):
    """``q = −(b + sign(b)√Δ)/2`` with numpy's ``sign(0) = 0`` (ArborX PR #461)."""

    def solve_quadratic(self, coeffs):
        a, b, c = np.asarray(coeffs).T
        q = -0.5 * (b + np.sign(b) * np.sqrt(b * b - 4 * a * c))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.sort(np.stack([q / a, c / q], axis=1), axis=1)


@pytest.mark.slow  # every stability case, three naive solvers
def test_naive_formulas_fail_the_cases_written_for_them():
    with np.errstate(all="ignore"):
        det = _details(run_checks(Naive(), ["stability_quadratic", "stability_sphere",
                                           "stability_vectors", "stability_self_intersection"]))
    failed = {i for i, d in det.items() if d["status"] == "failed"}
    assert {"quadratic-small-root-2e4", "quadratic-huge-b-1e10", "sphere-far-small-1e7",
            "normalize-tiny", "normalize-huge",
            "thin-shell-sphere-1e-5", "self-hit-sphere"} <= failed
    assert "quadratic-b-zero" not in failed


def test_sign_zero_quadratic_fails_b_zero():
    with np.errstate(all="ignore"):
        det = _details(run_checks(SignZero(), ["stability_quadratic"]))
    assert det["quadratic-b-zero"]["status"] == "failed"
    assert det["quadratic-small-root-2e4"]["status"] == "passed"


def test_implementations_without_the_capabilities_skip():
    class RefractOnly:
        def refract(self, d, n, eta):
            return ReferenceAdapter().refract(d, n, eta)

    res = {r.name: r.status for r in run_checks(RefractOnly(), ["stability"])}
    assert res.pop("stability_refraction") == "passed"
    assert set(res.values()) == {"skipped"}
