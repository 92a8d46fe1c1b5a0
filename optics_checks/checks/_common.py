"""Small float64 vector helpers for the checks (rows are vectors, shape (N, 3))."""

from __future__ import annotations

import functools

import numpy as np

from .. import cases, oracle


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def norm(a: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a, axis=1)


def unit(a: np.ndarray) -> np.ndarray:
    return a / norm(a)[:, None]


def sin_between(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``sin`` of the angle between rows of ``v`` and ``n`` (any lengths)."""
    return norm(np.cross(v, n)) / (norm(v) * norm(n))


@functools.lru_cache(maxsize=4)
def refraction_table(dtype_name: str) -> dict[str, np.ndarray]:
    """Refraction cases rounded to ``dtype`` and their exact answers (cached per dtype)."""
    dt = np.dtype(dtype_name)
    d, n, eta = cases.refraction_cases()
    rnd = lambda a: np.asarray(np.asarray(a).astype(dt), dtype=np.float64)  # noqa: E731
    d, n, eta = rnd(d), rnd(n), rnd(eta)
    t, cos_t, k, cos_i = oracle.refract_exact(d, n, eta)
    # Rounding to float32 can carry a grazing d (cos θi ~ 1e-9) across the surface, out of
    # the protocol's domain d·n <= 0; an implementation may then rightly treat the ray as
    # arriving from the other side and swap the indices (Mitsuba and pbrt do). Drop those
    # rows (the oracle's exact cos θi decides); float64 rounding never moves a case.
    keep = cos_i >= 0
    out = {"d": d, "n": n, "eta": eta, "t": t, "cos_t": cos_t, "k": k, "cos_i": cos_i}
    out = {name: v[keep] for name, v in out.items()}
    for v in out.values():
        v.setflags(write=False)
    return out


def tir_band(eta: np.ndarray, u: float) -> np.ndarray:
    """Half-width in ``k = 1 − η² sin²θi`` within which a TIR decision is ambiguous.

    Computing ``k`` rounds a few times on quantities of size ``max(1, η²)``; 8 roundings
    is generous for any straightforward formula.
    """
    return 8.0 * u * (1.0 + eta * eta)
