"""``light_points_random``: the reference passes; a warped axis and a one-column array
fail it, and only it among the light checks."""

from __future__ import annotations

import numpy as np

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter

LIGHTS = ["light_points_fibonacci", "light_points_stratified", "light_points_random"]


def test_reference_passes():
    (res,) = run_checks(ReferenceAdapter(), ["light_points_random"])
    assert res.status == "passed", res.message


def test_a_warped_axis_fails_exactly_light_points_random():
    results = run_checks(controls.RandomLightPointsSquared(), LIGHTS)
    assert {r.name for r in results if not r.ok} == controls.RandomLightPointsSquared.caught_by
    (res,) = [r for r in results if r.name == "light_points_random"]
    assert res.status == "failed" and "x uniform" in res.message


class _OneColumn(ReferenceAdapter):
    def light_points(self, n, strategy, seed):
        pts = np.asarray(super().light_points(n, strategy, seed))
        return pts[:, :1] if strategy == "random" else pts


def test_one_column_breaks_the_protocol():
    (res,) = run_checks(_OneColumn(), ["light_points_random"])
    assert not res.ok and "shape" in res.message
