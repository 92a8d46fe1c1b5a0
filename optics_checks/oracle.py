"""High-precision oracles (mpmath, 40 significant digits) computed from the exact float inputs.

The inputs handed to an implementation are rounded to its working precision first
(:meth:`optics_checks.protocol.Subject.exact`); the oracle evaluates the physics on those
very numbers, so the comparison measures only the implementation's own error.
"""

from __future__ import annotations

import numpy as np
from mpmath import mp, mpf

#: Working precision of the oracle, in decimal digits.
DIGITS = 40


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
    with mp.workdps(DIGITS):
        for i in range(N):
            dv = [mpf(float(x)) for x in d[i]]
            nv = [mpf(float(x)) for x in n[i]]
            dl = mp.sqrt(sum(x * x for x in dv))
            nl = mp.sqrt(sum(x * x for x in nv))
            dv = [x / dl for x in dv]
            nv = [x / nl for x in nv]
            e = mpf(float(eta[i]))
            c = -sum(a * b for a, b in zip(dv, nv, strict=True))
            k = 1 - e * e * (1 - c * c)
            if k < 0:
                tv = [a - 2 * (-c) * b for a, b in zip(dv, nv, strict=True)]
                ct = mpf(0)
            else:
                ct = mp.sqrt(k)
                tv = [e * a + (e * c - ct) * b for a, b in zip(dv, nv, strict=True)]
            t[i] = [float(x) for x in tv]
            cos_t[i] = float(ct)
            k_out[i] = float(k)
            cos_i[i] = float(c)
    return t, cos_t, k_out, cos_i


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
