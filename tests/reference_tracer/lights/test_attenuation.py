"""Distance attenuation A = 1/(C_const + C_lin d + C_quad d²) (docs/chapter-formulas.md §6)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from reference_tracer.lights.attenuation import attenuation


def test_attenuation_values():
    d = np.array([0.0, 10.0])
    np.testing.assert_allclose(attenuation((1.0, 0.0, 0.01), d), [1.0, 0.5])
    np.testing.assert_allclose(attenuation((0.0, 0.0, 0.01), d[1:]), [1.0])
    np.testing.assert_allclose(attenuation((2.0, 0.0, 0.0), d), [0.5, 0.5])


@given(st.floats(1.0, 10.0), st.floats(0.0, 5.0), st.floats(0.0, 5.0),
       st.floats(0.0, 1e6))
def test_attenuation_never_exceeds_one_when_c_const_at_least_one(c, lin, q, d):
    a = attenuation((c, lin, q), np.array([d]))[0]
    assert 0.0 < a <= 1.0
