"""integrator._sum_points sums a record's light points in order j = 0…k−1 whatever path it
takes (one ``np.add.accumulate`` for a few columns, a loop of in-place adds for many): the
same bits as the plain loop, so images do not depend on the batch's width."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer import integrator


def _loop(x, vis):
    """The oracle: the explicit left-to-right sum."""
    terms = x if vis is None else x * vis
    acc = terms[..., 0, :].copy()
    for j in range(1, x.shape[0]):
        acc += terms[..., j, :]
    return acc


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.integers(1, 70), st.sampled_from([1, 2, 5, 31, 32, 33, 100]),
       st.sampled_from([np.float64, np.float32]), st.booleans(), st.integers(0, 2**32 - 1))
def test_the_same_bits_as_the_loop(k, m, dtype, with_vis, seed):
    rng = np.random.default_rng(seed)
    # magnitudes 1e-30…1e30 and signed zeros: an order change would show in the bits
    x = (rng.normal(size=(k, m)) * 10.0 ** rng.integers(-30, 30, (k, m))).astype(dtype)
    x[rng.random((k, m)) < 0.2] = -0.0
    vis = None
    if with_vis:
        vis = rng.random((3, k, m)).astype(dtype)
        vis[vis < 0.3] = 0.0
    got, want = integrator._sum_points(x, vis), _loop(x, vis)
    assert got.shape == want.shape and got.dtype == want.dtype
    assert got.tobytes() == want.tobytes()


def test_order_shows_in_the_bits_on_both_paths():
    # left to right each 1e-16 is lost against 1; summed first (reversed, or pairwise) they
    # are not: a reordered sum would fail the property above
    x = np.array([[1.0], [1e-16], [1e-16]])
    assert _loop(x[::-1], None)[0] == 1.0000000000000002 and _loop(x, None)[0] == 1.0
    for m in (1, integrator.FEW_COLUMNS, integrator.FEW_COLUMNS + 1):
        assert (integrator._sum_points(np.repeat(x, m, axis=1), None) == 1.0).all()
