"""Small float64 vector helpers for the checks (rows are vectors, shape (N, 3))."""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np

from .. import cases, oracle
from ..protocol import round_to
from ..results import Outcome, worst_case


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def norm(a: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a, axis=1)


def unit(a: np.ndarray) -> np.ndarray:
    return a / norm(a)[:, None]


def sin_between(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``sin`` of the angle between rows of ``v`` and ``n`` (any lengths)."""
    return norm(np.cross(v, n)) / (norm(v) * norm(n))


def _refraction_answers(d: np.ndarray, n: np.ndarray, eta: np.ndarray, dt: np.dtype
                        ) -> dict[str, np.ndarray]:
    """Cases rounded to ``dt`` with their exact (mpmath) answers, read-only."""
    d, n, eta = round_to(dt, d), round_to(dt, n), round_to(dt, eta)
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


@functools.lru_cache(maxsize=4)
def refraction_table(dtype_name: str) -> dict[str, np.ndarray]:
    """Refraction cases rounded to ``dtype`` and their exact answers (cached per dtype)."""
    return _refraction_answers(*cases.refraction_cases(), np.dtype(dtype_name))


@functools.lru_cache(maxsize=4)
def near_special_refraction_table(dtype_name: str) -> dict[str, np.ndarray]:
    """:func:`optics_checks.cases.near_special_refraction_cases`, rounded, with answers."""
    return _refraction_answers(*cases.near_special_refraction_cases(), np.dtype(dtype_name))


def tir_band(eta: np.ndarray, u: float) -> np.ndarray:
    """Half-width in ``k = 1 − η² sin²θi`` within which a TIR decision is ambiguous.

    Computing ``k`` rounds a few times on quantities of size ``max(1, η²)``; 8 roundings
    is generous for any straightforward formula.
    """
    return 8.0 * u * (1.0 + eta * eta)


def forward_or_backward(err_f: np.ndarray, bound_f: np.ndarray,
                        backward: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-row acceptance under the bound policy (:mod:`optics_checks.protocol`).

    Rows within their forward bound are accepted as such; for the others
    ``backward(mask)`` returns ``(error, bound)`` against the backward-error box of those
    rows, and each row keeps whichever of the two ratios is smaller.

    Returns
    -------
    err, bound : ndarray
        The error and bound each row is judged by.
    kind : ndarray of str
        ``"forward"`` or ``"backward"`` per row.
    """
    err_f = np.asarray(err_f, dtype=np.float64)
    bound_f = np.broadcast_to(np.asarray(bound_f, dtype=np.float64), err_f.shape).copy()
    err, bound = err_f.copy(), bound_f
    kind = np.full(err_f.shape, "forward", dtype=object)
    with np.errstate(invalid="ignore", divide="ignore"):
        over = ~(err_f <= bound_f)
    if over.any():
        err_b, bound_b = backward(over)
        with np.errstate(invalid="ignore", divide="ignore"):
            better = np.where(np.isnan(err_b), False, err_b / bound_b < np.where(
                np.isnan(err_f[over]), np.inf, err_f[over] / bound_f[over]))
        idx = np.flatnonzero(over)[better]
        err[idx], bound[idx] = err_b[better], bound_b[better]
        kind[idx] = "backward"
    return err, bound, kind


def tagged(out: Outcome, kind: str | np.ndarray, row: int | None = None) -> Outcome:
    """Record whether the bound is a forward or a backward one (``out.bound_kind``; the
    message is left as it is).

    ``kind`` is one word or a per-row array (then the worst row's, found from ``row`` or
    from the counterexample's position, is used).
    """
    if not isinstance(kind, str):
        kind = str(kind[row]) if row is not None else "forward"
    out.bound_kind = kind
    return out


def worst_tagged(err: np.ndarray, bound: np.ndarray, kind: np.ndarray,
                 inputs: dict[str, np.ndarray], what: str) -> Outcome:
    """:func:`optics_checks.results.worst_case` with the worst row's bound kind named."""
    out = worst_case(err, bound, inputs, what)
    with np.errstate(invalid="ignore"):
        n_back = int(np.count_nonzero((np.asarray(kind) == "backward")
                                      & (np.asarray(err) <= np.asarray(bound))))
    if n_back:
        out.message += f" ({n_back} rows accepted by the backward rule)"
    if len(err):
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(np.isnan(err), np.inf, np.asarray(err) / np.asarray(bound))
        return tagged(out, kind, int(np.argmax(ratio)))
    return out


def forward_bound(func: Callable[..., Outcome]) -> Callable[..., Outcome]:
    """Decorator: the check's bounds are forward ones; its message says so."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs) -> Outcome:
        return tagged(func(*args, **kwargs), "forward")
    return wrapper
