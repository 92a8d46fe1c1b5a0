"""Messages a person reads: they say what was counted, not a garbled generic sentence."""

from __future__ import annotations

import numpy as np

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.registry import run_checks


class TirFromTheLessDenseSide(ReferenceAdapter):
    """Reports TIR near grazing incidence for η < 1 too (there is none there)."""

    def refract(self, d, n, eta):
        t, tir = super().refract(d, n, eta)
        cos = -np.sum(np.asarray(d) * np.asarray(n), axis=1)
        return t, tir | ((np.broadcast_to(np.asarray(eta, float), tir.shape) < 1) & (cos < 1e-3))


def test_tir_for_eta_below_one_is_counted_in_plain_words():
    bad = run_checks(TirFromTheLessDenseSide(), ["tir_critical_angle"])[0]
    assert bad.status == "failed"
    assert bad.message.startswith("TIR reported for η < 1 in 27 of 27 cases up to grazing")
    assert " 1 = " not in bad.message and "x forward bound" not in bad.message
    good = run_checks(ReferenceAdapter(), ["tir_critical_angle"])[0]
    assert good.status == "passed" and "TIR reported" not in good.message
