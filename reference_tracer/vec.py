"""Structure-of-arrays vector helpers.

Every batch of vectors in the tracer is a float array of shape ``(3, N)`` (float64, or
the render's precision, :mod:`reference_tracer.precision`): row 0 holds the x
components, row 1 y and row 2 z, each contiguous in memory. Arithmetic on
rows is what makes the hot loops fast (separate x/y/z rows measured about twice as
fast as ``(N, 3)`` with ``einsum``; docs/performance-anchors.md §3).
"""

from __future__ import annotations

import numpy as np

from . import precision

#: float64 machine epsilon (the render's precision: :func:`reference_tracer.precision.of`).
EPS = precision.FLOAT64.eps


def cols(a: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``a[..., idx]``: the columns ``idx`` (integer indices or a boolean mask) of a batch.

    The same values as fancy indexing, copied by ``np.take`` / ``np.compress``, which
    are 3–5 times faster on a ``(3, N)`` batch than ``a[:, idx]`` (numpy 2.4).
    """
    if idx.dtype == np.bool_:
        return np.compress(idx, a, axis=-1)
    return np.take(a, idx, axis=-1)


def set_cols(a: np.ndarray, idx: np.ndarray, v) -> None:
    """``a[..., idx] = v`` in place, row by row of a C-contiguous ``a`` (3 times faster
    than the fancy assignment on a ``(3, N)`` batch); ``v`` broadcasts as it would there."""
    if idx.dtype == np.bool_:
        idx = np.flatnonzero(idx)
    if a.ndim == 1 or not a.flags.c_contiguous:
        a[..., idx] = v
        return
    rows = a.reshape(-1, a.shape[-1])  # a view: a is contiguous
    vals = np.broadcast_to(v, a.shape[:-1] + idx.shape).reshape(rows.shape[0], -1)
    for r in range(rows.shape[0]):
        rows[r][idx] = vals[r]


def rgb(a: np.ndarray) -> np.ndarray:
    """A one-row batch of values (1, N), equal in every channel, as three rows (3, N);
    a three-row batch as it is."""
    return a if a.shape[0] == 3 else np.repeat(a, 3, axis=0)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of two ``(3, N)`` batches (either may be ``(3, 1)``; rows
    broadcast as numpy does, so ``(3, k, M)`` against ``(3, M)`` gives ``(k, M)``).

    Summed as ``(x·x' + y·y') + z·z'`` in place: the plain expression's bits with two
    temporaries instead of five. Batches only, as every caller and the protocol's adapter
    pass them: a single 3-vector enters as the ``(3, 1)`` column :func:`column` makes
    (a bare ``(3,)`` vector has no in-place row to sum into and raises).
    """
    r = a[0] * b[0]
    t = a[1] * b[1]
    r += t
    np.multiply(a[2], b[2], out=t)
    r += t
    return r


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product, shape ``(3, N)``."""
    return np.stack(
        (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    )


def _scaled_norm(a: np.ndarray) -> np.ndarray:
    scale = np.max(np.abs(a), axis=0)
    safe = np.where(scale > 0, scale, 1.0)
    s = a / safe
    return scale * np.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])


def _length(a: np.ndarray) -> tuple[np.ndarray, bool]:
    """Column lengths, and whether every squared length was inside the safe range (then
    each length is the direct ``sqrt(x² + y² + z²)``, finite and > 0)."""
    s2 = dot(a, a)
    r = np.sqrt(s2)
    # squared lengths within the safe range of the precision are computed directly;
    # outside it (1e-200 or 1e200 long in float64) the components are rescaled first
    prec = precision.of(s2)
    if s2.size and s2.min() > prec.safe_lo and s2.max() < prec.safe_hi:
        return r, True  # the common case, told by two reductions (NaN fails them too)
    bad = ~((s2 > prec.safe_lo) & (s2 < prec.safe_hi))
    if bad.any():
        # batches only (as dot): the out-of-range columns are rescaled in place, the
        # others keep their direct length
        r[bad] = _scaled_norm(a[:, bad])
    return r, False


def norm(a: np.ndarray) -> np.ndarray:
    """Euclidean length of each column, robust to overflow and underflow.

    The direct ``sqrt(x² + y² + z²)`` is used where the squared length is well inside
    the float64 range; elsewhere (tiny or huge vectors, where it would underflow or
    overflow) the components are scaled by their largest magnitude first.
    """
    return _length(a)[0]


def unit_and_length(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`normalize` of ``a`` and :func:`norm` of ``a``, from one length pass."""
    length, safe = _length(a)
    if safe:  # every length finite and > 0: no guard needed (the same quotients)
        return a / length, length
    return _divide(a, length), length


def normalize(a: np.ndarray) -> np.ndarray:
    """Unit vectors along each column (robust for tiny and huge vectors, see :func:`norm`).

    Zero columns stay zero (callers validate zero-length inputs where it matters).
    Columns whose length overflows (components near the largest finite float) are
    divided by their largest component first.
    """
    return unit_and_length(a)[0]


def _divide(a: np.ndarray, length: np.ndarray) -> np.ndarray:
    out = a / np.where(length > 0, length, 1.0)
    # an overflowed length, or a subnormal one (fewer bits than the quotient needs:
    # (1, 1, 1)·5e-324 is 1e-323 long), divides the components scaled by their largest
    inf = np.isinf(length) | ((length > 0) & (length < np.finfo(length.dtype).smallest_normal))
    if not inf.any():
        return out
    huge = inf & np.all(np.isfinite(a), axis=0)
    if np.any(huge):
        scaled = a / np.where(huge, np.max(np.abs(a), axis=0), 1.0)
        out = np.where(huge, scaled / np.where(huge, norm(scaled), 1.0), out)
    return out


def column(v, dtype=np.float64) -> np.ndarray:
    """A single 3-vector as a ``(3, 1)`` column (float64 by default) that broadcasts
    against batches."""
    return np.asarray(v, dtype=dtype).reshape(3, 1)


def orthonormal_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``n`` (unit, ``(3, N)``) to a right-handed frame.

    Uses the branchless construction of Duff et al. (2017), "Building an Orthonormal
    Basis, Revisited", which has no singularity except exactly at ``n_z = -0`` handled by
    ``copysign``.
    """
    sign = np.copysign(1.0, n[2])
    a = -1.0 / (sign + n[2])
    b = n[0] * n[1] * a
    t = np.stack((1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]))
    s = np.stack((b, sign + n[1] * n[1] * a, -n[1]))
    return t, s
