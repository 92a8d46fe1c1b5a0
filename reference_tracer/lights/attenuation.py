"""Distance attenuation ``A = 1/(C_const + C_lin·d + C_quad·d²)`` (docs/chapter-formulas.md §6)."""

from __future__ import annotations

import numpy as np

from ..fields import SceneError, Table, show
from ..limits import MAX_ATTENUATION, MIN_ATTENUATION


def read_attenuation(t: Table) -> tuple[float, float, float]:
    """``attenuation = [C_const, C_lin, C_quad]``, each ≥ 0, not all 0; default none."""
    v = t.vector("attenuation", [1.0, 0.0, 0.0], nonnegative=True, magnitudes=False)
    if not np.any(v):
        raise SceneError(f"{t.name('attenuation')} must not be all zero")
    # Each coefficient 0 or in [MIN_ATTENUATION, MAX_ATTENUATION]: A stays finite.
    bad = (v != 0) & ((v < MIN_ATTENUATION) | (v > MAX_ATTENUATION))
    if np.any(bad):
        raise SceneError(f"{t.name('attenuation')} coefficients must each be 0 or in "
                         f"[{MIN_ATTENUATION:g}, {MAX_ATTENUATION:g}] "
                         f"(got {show(v.tolist())})")
    return float(v[0]), float(v[1]), float(v[2])


def attenuation(coeffs: tuple[float, float, float], d: np.ndarray) -> np.ndarray:
    """``1/(C_const + C_lin·d + C_quad·d²)`` for distances ``d`` (docs/chapter-formulas.md §6)."""
    c, lin, q = coeffs
    if lin == 0.0 and q == 0.0:
        return np.full_like(d, 1.0 / c)
    if lin == 0.0:  # d·(0 + q·d) = d·(q·d) exactly (q·d ≥ 0): one pass fewer
        return 1.0 / (c + d * (q * d))
    return 1.0 / (c + d * (lin + q * d))
