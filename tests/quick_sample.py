"""The cases of a parametrised test that the quick loop (``pytest -m "not slow"``) keeps.

A test whose cases are many and alike keeps a representative case quick; the others are
marked slow, and the full suite runs every case, unchanged (README, docs/test-time.md).
"""

from __future__ import annotations

from collections.abc import Iterable

import pytest


def slow_but(values: Iterable, quick: Iterable) -> list:
    """``values`` as parametrize arguments, each marked slow unless it is in ``quick``.

    Parameters
    ----------
    values
        The test's cases, in order (their ids are unchanged: no id is set here).
    quick
        The cases the quick loop keeps.

    Returns
    -------
    list
        The cases, those not in ``quick`` as ``pytest.param(v, marks=pytest.mark.slow)``.
    """
    keep = set(quick)
    return [v if v in keep else pytest.param(v, marks=pytest.mark.slow) for v in values]
