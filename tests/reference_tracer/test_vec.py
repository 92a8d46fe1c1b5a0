"""reference_tracer.vec: unit vectors of every magnitude the precision represents."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optics_checks.stability.oracle import unit as _exact_unit
from reference_tracer import vec

_FLOATS = st.floats(allow_nan=False, allow_infinity=False)


@pytest.mark.parametrize("v", [
    (5e-324, 5e-324, 5e-324),      # 1e-323 long as rounded: (0.5, 0.5, 0.5) before
    (5e-324, -5e-324, 0.0),        # 5e-324 long as rounded: (1, -1, 0) before
    (1e-320, 3e-321, -7e-322),
    (2.2e-308, 1e-310, 5e-324),    # a normal component beside subnormal ones
])
def test_subnormal_vectors_normalise_to_the_exact_unit(v):
    got = vec.normalize(np.array(v, dtype=np.float64).reshape(3, 1)).ravel()
    assert np.max(np.abs(got - _exact_unit(v))) <= 4 * np.finfo(np.float64).eps


@settings(max_examples=300, deadline=None)
@given(st.tuples(_FLOATS, _FLOATS, _FLOATS).filter(lambda v: any(x != 0 for x in v)))
def test_any_finite_nonzero_vector_normalises_within_4u(v):
    a = np.array(v, dtype=np.float64).reshape(3, 1)
    with np.errstate(all="ignore"):
        got = vec.normalize(a).ravel()
    assert np.max(np.abs(got - _exact_unit(v))) <= 4 * np.finfo(np.float64).eps


def test_a_subnormal_row_in_a_batch_is_its_row_alone():
    rows = np.array([[5e-324, 5e-324, 5e-324], [1.0, 2.0, 2.0], [1e300, -1e300, 1e300],
                     [5e-324, -5e-324, 0.0]]).T
    with np.errstate(over="ignore"):  # the 1e300 row's squares overflow before the rescale
        batched = vec.normalize(rows)
        for k in range(rows.shape[1]):
            assert np.array_equal(batched[:, k:k + 1], vec.normalize(rows[:, k:k + 1]))
