"""Numerically stable polynomial root finders, vectorised over batches.

The quadratic follows the cancellation-free form (Press et al., *Numerical Recipes*
§5.6; pbrt-v4 ``Quadratic`` in ``util/math.h``): ``q = -(b + sign(b) sqrt(Δ))/2``,
``t0 = q/a``, ``t1 = c/q``, with ``sign(0) = +1`` so that ``b = 0`` still gives two
roots (ArborX PR #461 is the bug a ``sign()`` returning 0 causes).
"""

from __future__ import annotations

import numpy as np


def quadratic_half_b(b_half: np.ndarray, c: np.ndarray, disc: np.ndarray) -> np.ndarray:
    """Roots of ``t² + 2 b_half t + c = 0`` given its reduced discriminant.

    Parameters
    ----------
    b_half, c : ndarray, shape (N,)
        Coefficients of the monic quadratic ``t² + 2·b_half·t + c``.
    disc : ndarray, shape (N,)
        ``b_half² − c``, computed by the caller in whatever cancellation-free way the
        geometry allows (e.g. ``r² − |o⊥|²`` for a sphere).

    Returns
    -------
    ndarray, shape (2, N)
        The two roots sorted ascending; ``+inf`` for both where ``disc < 0``.
    """
    hit = disc >= 0.0
    sq = np.sqrt(np.where(hit, disc, 0.0))
    q = -(b_half + np.where(b_half >= 0.0, sq, -sq))
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = q
        t1 = np.where(q != 0.0, c / q, 0.0)
    lo = np.where(hit, np.minimum(t0, t1), np.inf)
    hi = np.where(hit, np.maximum(t0, t1), np.inf)
    return np.stack((lo, hi))


def quadratic(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Real roots of ``a t² + b t + c = 0`` (a ≠ 0), sorted, ``+inf`` where none.

    The discriminant is formed with a fused-style difference of products
    (Kahan's algorithm via ``math.fma`` is not vectorised in numpy, so the products
    are split with Dekker's method) to keep ``b² − 4ac`` accurate near a double root.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    c = np.asarray(c, dtype=np.float64)
    b_half = 0.5 * b / a
    c_n = c / a
    disc = difference_of_products(b_half, b_half, c_n, np.ones_like(c_n))
    return quadratic_half_b(b_half, c_n, disc)


_SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitter for float64


def _two_product(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact product ``a·b = p + e`` (Dekker 1971), assuming no overflow."""
    p = a * b
    ca = _SPLIT * a
    a_hi = ca - (ca - a)
    a_lo = a - a_hi
    cb = _SPLIT * b
    b_hi = cb - (cb - b)
    b_lo = b - b_hi
    e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, e


def difference_of_products(a, b, c, d) -> np.ndarray:
    """``a·b − c·d`` with error ≤ 1.5 ulp (Kahan's algorithm on Dekker products)."""
    p1, e1 = _two_product(a, b)
    p2, e2 = _two_product(c, d)
    return (p1 - p2) + (e1 - e2)
