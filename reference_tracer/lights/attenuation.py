"""Distance attenuation ``A = 1/(C_const + C_lin·d + C_quad·d²)`` (docs/chapter-formulas.md §6)."""

from __future__ import annotations

import numpy as np

from ..fields import SceneError, Table


def read_attenuation(t: Table) -> tuple[float, float, float]:
    """``attenuation = [C_const, C_lin, C_quad]``, each ≥ 0, not all 0; default none."""
    v = t.vector("attenuation", [1.0, 0.0, 0.0], nonnegative=True)
    if not np.any(v):
        raise SceneError(f"{t.name('attenuation')} must not be all zero")
    return float(v[0]), float(v[1]), float(v[2])


def attenuation(coeffs: tuple[float, float, float], d: np.ndarray) -> np.ndarray:
    """``1/(C_const + C_lin·d + C_quad·d²)`` for distances ``d`` (docs/chapter-formulas.md §6)."""
    c, lin, q = coeffs
    if lin == 0.0 and q == 0.0:
        return np.full_like(d, 1.0 / c)
    return 1.0 / (c + d * (lin + q * d))
