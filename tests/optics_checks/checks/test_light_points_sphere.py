"""``light_points_sphere`` (the protocol's ``sphere_light_points``): the reference and its
float32 run pass; mutants 694 (φ = 2π/u₂) and 768 (one column of u for seed-naive), a
warped azimuth, an area-uniform seed-naive light and a seed-naive random light fail it,
and only it among the light and sampling checks; peers without the function skip."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, peers, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.registry import select

NAME = "light_points_sphere"
#: The light checks and the sampler checks that do not draw 10^6 samples.
NEIGHBOURS = [c.name for c in select(["lights"])] + ["sampling_deterministic",
                                                     "sampling_sensitive"]


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    (res,) = run_checks(impl(), [NAME])
    assert res.status == "passed", res.message


def test_peers_without_the_function_skip():
    (res,) = run_checks(peers.Textbook(), [NAME])
    assert res.status == "skipped"


class _Mutant694(ReferenceAdapter):
    """The reference's recipe with φ = 2π/u₂ (mutant 694 of the function profile)."""

    def sphere_light_points(self, n, strategy, seed):
        if strategy != "seed-naive":
            return super().sphere_light_points(n, strategy, seed)
        u = np.random.default_rng(seed).random((n, 2))
        theta, phi = np.pi * u[:, 0], 2.0 * np.pi / u[:, 1]
        return np.stack((np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                         np.cos(theta)), axis=1)


def test_mutant_694_fails_on_phi():
    (res,) = run_checks(_Mutant694(), [NAME])
    assert res.status == "failed" and "φ uniform" in res.message


@pytest.mark.parametrize("control", controls.SPHERE_LIGHT_NEGATIVE_CONTROLS,
                         ids=lambda c: c.__name__)
def test_control_fails_exactly_its_check(control):
    assert NAME in NEIGHBOURS
    results = run_checks(control(), NEIGHBOURS)
    assert {r.name for r in results if not r.ok} == control.caught_by == {NAME}


class _NotUnit(ReferenceAdapter):
    def sphere_light_points(self, n, strategy, seed):
        return 1.001 * super().sphere_light_points(n, strategy, seed)


def test_unit_length_is_asserted_as_written():
    (res,) = run_checks(_NotUnit(), [NAME])
    assert res.status == "failed" and "not unit vectors" in res.message
