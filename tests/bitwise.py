"""Bit-for-bit equality of arrays, shared by the mutation-equivalence tests."""

from __future__ import annotations

import numpy as np


def same_bits(a, b) -> bool:
    """Bit for bit (NaN payloads and zero signs included), shape and dtype too."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return a.tobytes() == b.tobytes()
    return np.array_equal(a, b)
