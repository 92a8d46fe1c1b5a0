"""``roots_quartic_corpus`` judges the declared-float32 reference (docs/function-checks.md
§2): the corpus's float32 clusters are the oracle's for float32-rounded coefficients, and
the float32 solver must keep float32 throughout.

Row ``4-cluster-417`` was the case: its float32 coefficients have real roots −335.9 and
−322.9 and a complex pair, one cluster of radius 24.5 about −329.4. The factorisation's
Newton step multiplied by a float64 0/1 mask, so the factors came back float64 and the
near-root test used float64's eps on a float32 pair: both real roots were dropped."""

from __future__ import annotations

import numpy as np

from optics_checks import run_checks
from optics_checks.adapters.reference32 import Reference32Adapter
from reference_tracer import roots


def test_the_float32_reference_passes_the_corpus():
    (res,) = run_checks(Reference32Adapter(), ["roots_quartic_corpus"])
    assert res.status == "passed", res.message
    assert any(d["id"] == "4-cluster-417" for d in res.details)


def test_the_factorisation_keeps_float32():
    f32 = np.float32
    a, b, c, d = (np.array([x], f32) for x in (0.6433659, 0.1552199, 0.01664387, 0.00066926))
    phi = roots._largest_resolvent_root(-b, a * c - 4 * d, -(a * a * d - 4 * b * d + c * c))
    (factors, err) = roots._ferrari(a, b, c, d, phi)
    assert phi.dtype == err.dtype == f32
    assert all(x.dtype == f32 for x in factors)
    assert all(x.dtype == f32 for x in roots._newton_factor(a, b, c, d, *factors))
