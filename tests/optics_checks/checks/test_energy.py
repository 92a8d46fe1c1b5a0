import math

import numpy as np
import pytest

from optics_checks import oracle
from optics_checks.checks.energy import GOLDEN


@pytest.mark.parametrize("label, deg, eta, value, quantum", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_oracle_reproduces_the_golden_values(label, deg, eta, value, quantum):
    c = 0.0 if deg == 90 else math.cos(math.radians(deg))
    R, T, _, _ = oracle.fresnel_exact(np.array([c]), np.array([eta]))
    assert abs(R[0] - value) <= quantum + 1e-15
    assert R[0] + T[0] == pytest.approx(1.0, abs=1e-15)


def test_oracle_transmitted_angles_match_the_cited_values():
    d = np.array([[math.sin(math.radians(45)), 0.0, -math.cos(math.radians(45))],
                  [math.sin(math.radians(80)), 0.0, -math.cos(math.radians(80))]])
    n = np.tile([0.0, 0.0, 1.0], (2, 1))
    _, cos_t, _, _ = oracle.refract_exact(d, n, np.full(2, 1 / 1.5))
    theta_t = np.degrees(np.arccos(cos_t))
    assert theta_t == pytest.approx([28.1255057020557, 41.03641052520335], abs=1e-9)


def test_oracle_flags_tir_beyond_the_critical_angle():
    tc = math.asin(1 / 1.5)
    d = np.array([[math.sin(a), 0.0, -math.cos(a)] for a in (tc - 1e-9, tc + 1e-9)])
    _, _, k, _ = oracle.refract_exact(d, np.tile([0.0, 0.0, 1.0], (2, 1)), np.full(2, 1.5))
    assert k[0] > 0 > k[1]
