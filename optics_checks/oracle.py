"""High-precision oracles (mpmath, 50 significant digits) computed from the exact float inputs.

The inputs handed to an implementation are rounded to its working precision first
(:func:`optics_checks.protocol.round_to`); the oracle evaluates the physics on those
very numbers, so the comparison measures only the implementation's own error. This is
the one optics oracle of the package: the stability catalogue calls it too.

Besides exact answers it computes *backward-error boxes* (see the bound policy in
:mod:`optics_checks.protocol`): the range of an exact answer over every input within
``K`` units in the last place of the given one.
"""

from __future__ import annotations

import numpy as np
from mpmath import mp, mpf

#: Working precision of the oracle, in decimal digits.
DIGITS = 50
#: Half-width of the backward-error box, in units in the last place of each input.
K_ULPS = 8


def refract_exact(d: np.ndarray, n: np.ndarray, eta: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact refraction of unit-normalised ``d`` through ``n`` with relative index ``eta``.

    Parameters
    ----------
    d, n : ndarray, shape (N, 3)
        Incident direction (toward the surface) and normal on the incident side; they are
        normalised in high precision first.
    eta : ndarray, shape (N,)
        ``n_incident / n_transmitted``.

    Returns
    -------
    t : ndarray, shape (N, 3)
        Transmitted unit direction rounded to float64 (the mirror direction where TIR).
    cos_t : ndarray, shape (N,)
        ``cos θt`` (0 where TIR).
    k : ndarray, shape (N,)
        ``1 − η² sin²θi``; TIR exactly when ``k < 0``.
    cos_i : ndarray, shape (N,)
        ``cos θi = −d·n``.

    Notes
    -----
    ``t = η d + (η cos θi − cos θt) n`` with ``cos θt = sqrt(1 − η²(1 − cos²θi))``
    (Hecht, *Optics*, §4.4; pbrt-v4 ``Refract`` with its ``eta`` inverted).
    """
    N = len(d)
    t = np.empty((N, 3))
    cos_t = np.empty(N)
    k_out = np.empty(N)
    cos_i = np.empty(N)
    # (each sum written out in sum()'s own order, 0 + a being a exactly; the factors the
    # three components share computed once: the same roundings as term by term)
    with mp.workdps(DIGITS):
        for i, (dr, nr, er) in enumerate(zip(np.asarray(d, dtype=np.float64).tolist(),
                                              np.asarray(n, dtype=np.float64).tolist(),
                                              np.asarray(eta, dtype=np.float64).tolist(),
                                              strict=True)):
            d0, d1, d2 = mpf(dr[0]), mpf(dr[1]), mpf(dr[2])
            n0, n1, n2 = mpf(nr[0]), mpf(nr[1]), mpf(nr[2])
            dl = mp.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            nl = mp.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
            d0, d1, d2 = d0 / dl, d1 / dl, d2 / dl
            n0, n1, n2 = n0 / nl, n1 / nl, n2 / nl
            e = mpf(er)
            c = -(d0 * n0 + d1 * n1 + d2 * n2)
            k = 1 - e * e * (1 - c * c)
            if k < 0:
                m = 2 * (-c)
                tv = (d0 - m * n0, d1 - m * n1, d2 - m * n2)
                ct = mpf(0)
            else:
                ct = mp.sqrt(k)
                m = e * c - ct
                tv = (e * d0 + m * n0, e * d1 + m * n1, e * d2 + m * n2)
            t[i] = [float(x) for x in tv]
            cos_t[i] = float(ct)
            k_out[i] = float(k)
            cos_i[i] = float(c)
    return t, cos_t, k_out, cos_i


def reflect_exact(d: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Exact mirror direction ``d − 2(d·n̂)n̂`` of the given ``d`` (N, 3), ``n̂ = n/|n|``.

    ``d`` is used as given (its length is kept), ``n`` is normalised in high precision;
    the result is rounded to float64 once.
    """
    out = np.empty((len(d), 3))
    with mp.workdps(DIGITS):  # (sums in sum()'s order, 2c once: as refract_exact)
        for i, (dr, nr) in enumerate(zip(np.asarray(d, dtype=np.float64).tolist(),
                                         np.asarray(n, dtype=np.float64).tolist(),
                                         strict=True)):
            d0, d1, d2 = mpf(dr[0]), mpf(dr[1]), mpf(dr[2])
            n0, n1, n2 = mpf(nr[0]), mpf(nr[1]), mpf(nr[2])
            nl2 = n0 * n0 + n1 * n1 + n2 * n2
            c2 = 2 * ((d0 * n0 + d1 * n1 + d2 * n2) / nl2)
            out[i] = [float(d0 - c2 * n0), float(d1 - c2 * n1), float(d2 - c2 * n2)]
    return out


def _k_exact(c, e):
    return 1 - e * e * (1 - c * c)


def cos_i_box(d: np.ndarray, n: np.ndarray, dtype: np.dtype, k_ulps: int = K_ULPS
              ) -> np.ndarray:
    """Half-width of ``cos θi = −d·n`` over inputs within ``k_ulps`` ulps of ``d`` and ``n``.

    ``Σ_i (k·ulp(d_i)|n_i| + k·ulp(n_i)|d_i|)`` (float64, rounded up by a factor
    ``1 + 1e-9``), ``ulp`` of the working ``dtype``.
    """
    sp = lambda a: np.spacing(np.abs(a).astype(dtype)).astype(np.float64)  # noqa: E731
    return k_ulps * np.sum(sp(d) * np.abs(n) + sp(n) * np.abs(d), axis=1) * (1 + 1e-9)


def scalar_box(x: np.ndarray, dtype: np.dtype, k_ulps: int = K_ULPS) -> np.ndarray:
    """Half-width ``k·ulp(x)`` of the box around scalar inputs ``x`` in ``dtype``."""
    x = np.asarray(x, dtype=np.float64)
    return k_ulps * np.spacing(np.abs(x).astype(dtype)).astype(np.float64)


def snell_box(cos_i: np.ndarray, eta: np.ndarray, dc: np.ndarray, de: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Range of ``k = 1 − η² sin²θi`` and of ``cos θt = √k`` over the backward box.

    ``k`` increases with ``cos θi ≥ 0`` and decreases with ``η > 0``, so its extremes are
    at two corners of the box ``[c ± dc] × [η ± de]`` (``c`` clipped to [0, 1]).

    Returns
    -------
    k_lo, k_hi, ct_lo, ct_hi : ndarray, shape (N,)
        ``ct`` is 0 where ``k <= 0`` (total internal reflection is then an exact answer).
    """
    N = len(cos_i)
    k_lo, k_hi, ct_lo, ct_hi = (np.empty(N) for _ in range(4))
    with mp.workdps(DIGITS):
        for i in range(N):
            c, e = mpf(float(cos_i[i])), mpf(float(eta[i]))
            d_c, d_e = mpf(float(dc[i])), mpf(float(de[i]))
            lo = _k_exact(max(c - d_c, mpf(0)), e + d_e)
            hi = _k_exact(min(c + d_c, mpf(1)), max(e - d_e, mpf(0)))
            k_lo[i], k_hi[i] = float(lo), float(hi)
            ct_lo[i] = float(mp.sqrt(lo)) if lo > 0 else 0.0
            ct_hi[i] = float(mp.sqrt(hi)) if hi > 0 else 0.0
    return k_lo, k_hi, ct_lo, ct_hi


def _fresnel_mp(c, e):
    """Exact reflectance at exact (mp) inputs; the grazing limit 1, 0 at η = 1."""
    if e == 1:
        return mpf(0)
    k = _k_exact(c, e)
    if k < 0 or c == 0:
        return mpf(1)
    ct = mp.sqrt(k)
    rs = (e * c - ct) / (e * c + ct)
    rp = (c - e * ct) / (c + e * ct)
    return (rs * rs + rp * rp) / 2


#: Offsets (in box half-widths) of the grid on which the range of ``R`` is taken.
_GRID = (-1, -0.5, 0, 0.5, 1)


def fresnel_box(cos_i: np.ndarray, eta: np.ndarray, dc: np.ndarray, de: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Range ``[R_lo, R_hi]`` of the exact reflectance over the box ``[c ± dc] × [η ± de]``.

    ``R`` is continuous on the box (so its image is an interval) and, the box being a few
    ulps wide, monotone in each variable except where a partial derivative vanishes;
    the range is taken over a 5 × 5 grid plus ``η = 1`` when the box contains it (the
    minimum ``R = 0`` of an index-matched interface).
    """
    N = len(cos_i)
    lo, hi = np.empty(N), np.empty(N)
    with mp.workdps(DIGITS):
        for i in range(N):
            c, e = mpf(float(cos_i[i])), mpf(float(eta[i]))
            d_c, d_e = mpf(float(dc[i])), mpf(float(de[i]))
            cs = [min(max(c + g * d_c, mpf(0)), mpf(1)) for g in _GRID]
            es = [e + g * d_e for g in _GRID]
            if es[0] <= 1 <= es[-1]:
                es.append(mpf(1))
            vals = [_fresnel_mp(a, b) for a in cs for b in es if b > 0]
            lo[i], hi[i] = float(min(vals)), float(max(vals))
    return lo, hi


def fresnel_exact(cos_i: np.ndarray, eta: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact unpolarised reflectance and transmittance of a dielectric interface.

    Parameters
    ----------
    cos_i : ndarray, shape (N,)
        ``cos θi`` in [0, 1].
    eta : ndarray, shape (N,)
        ``n_incident / n_transmitted``.

    Returns
    -------
    R : ndarray, shape (N,)
        ``(r_s² + r_p²)/2``; 1 where TIR; 0 where ``eta == 1``.
    T : ndarray, shape (N,)
        ``(n_t cos θt)/(n_i cos θi) · (t_s² + t_p²)/2``, from the transmission amplitudes
        (independent of ``R``); 0 where TIR.
    cos_t : ndarray, shape (N,)
        ``cos θt`` (0 where TIR).
    k : ndarray, shape (N,)
        ``1 − η² sin²θi``.

    Notes
    -----
    Amplitudes with ``η = n_i/n_t`` (Hecht, *Optics*, §4.6.2, divided by ``n_t``):
    ``r_s = (η c_i − c_t)/(η c_i + c_t)``, ``r_p = (c_i − η c_t)/(c_i + η c_t)``,
    ``t_s = 2η c_i/(η c_i + c_t)``, ``t_p = 2η c_i/(c_i + η c_t)``, and the flux factor
    is ``c_t/(η c_i)``.
    """
    N = len(cos_i)
    R = np.empty(N)
    T = np.empty(N)
    cos_t = np.empty(N)
    k_out = np.empty(N)
    with mp.workdps(DIGITS):
        for i in range(N):
            c = mpf(float(cos_i[i]))
            e = mpf(float(eta[i]))
            k = 1 - e * e * (1 - c * c)
            k_out[i] = float(k)
            if e == 1:
                R[i], T[i], cos_t[i] = 0.0, 1.0, float(c)
                continue
            if k < 0:
                R[i], T[i], cos_t[i] = 1.0, 0.0, 0.0
                continue
            ct = mp.sqrt(k)
            cos_t[i] = float(ct)
            if c == 0:
                R[i], T[i] = 1.0, 0.0
                continue
            rs = (e * c - ct) / (e * c + ct)
            rp = (c - e * ct) / (c + e * ct)
            ts = 2 * e * c / (e * c + ct)
            tp = 2 * e * c / (c + e * ct)
            R[i] = float((rs * rs + rp * rp) / 2)
            T[i] = float(ct / (e * c) * (ts * ts + tp * tp) / 2)
    return R, T, cos_t, k_out


def fresnel_ct_sensitivity(cos_i: np.ndarray, cos_t: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """``|∂R/∂cos θt|`` at fixed ``cos θi`` (float64; used to scale error bounds).

    Notes
    -----
    ``∂r_s/∂c_t = −2η c_i/(η c_i + c_t)²`` and ``∂r_p/∂c_t = −2η c_i/(c_i + η c_t)²``, so
    ``∂R/∂c_t = r_s ∂r_s/∂c_t + r_p ∂r_p/∂c_t``.
    """
    c, ct, e = (np.asarray(x, dtype=np.float64) for x in (cos_i, cos_t, eta))
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = e * c + ct, c + e * ct
        rs, rp = (e * c - ct) / a, (c - e * ct) / b
        s = np.abs(rs * (-2 * e * c / a**2) + rp * (-2 * e * c / b**2))
    return np.where(np.isfinite(s), s, 0.0)
