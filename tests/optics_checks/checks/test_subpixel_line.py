"""The edge estimator's straight-line fit is ``np.polyfit(x, y, 1)`` to the bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from optics_checks.checks import _subpixel as sp

finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6)


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(start=st.integers(-10, 4000), keep=st.lists(st.booleans(), min_size=13, max_size=13),
       values=st.lists(finite, min_size=13, max_size=13))
def test_line_is_polyfit_bit_for_bit(start, keep, values):
    """As edge_per_row calls it: the columns of a 13-pixel window, a subset of them."""
    x = np.arange(start, start + 13, dtype=np.float64)[np.array(keep)]
    y = np.array(values)[np.array(keep)]
    if x.size < 2:
        return
    assert sp._line(x, y).tobytes() == np.polyfit(x, y, 1).tobytes()


def test_level_of_a_rendered_edge_is_polyfit_bit_for_bit():
    """Windows shaped like a slanted edge's: dark, then lit, noisy; a random subset fitted."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        start = int(rng.integers(0, 300))
        x = np.arange(start, start + 13, dtype=np.float64)
        w = np.clip(rng.normal(0.5, 0.3, 13), 0, None) * (x > start + 6)
        use = rng.random(13) < 0.6
        if use.sum() < 3:
            continue
        a, b = np.polyfit(x[use], w[use], 1)
        assert sp._level(x, w, use).tobytes() == (a * x + b).tobytes()
