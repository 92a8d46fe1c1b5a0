"""One-parameter weighted least squares with effective variances (Orear's method).

Used by the Snell and critical-angle fits. A measurement ``y_i`` of ``f(x_i; n)`` with
uncertainties ``σ_y`` on ``y`` and ``σ_x`` on the abscissa ``x`` has the effective
variance ``σ_eff² = σ_y² + (∂f/∂x)² σ_x²`` (errors in variables to first order; J. Orear,
"Least squares when both variables have uncertainties", Am. J. Phys. 50, 912 (1982)).

Since ``σ_eff`` depends on ``n``, minimising ``Σ (y − f)²/σ_eff(n)²`` directly rewards
an ``n`` that inflates the variances (near a critical angle ``∂f/∂x → ∞``). Instead the
weights are frozen at the current ``n``, the weighted problem is solved with
:func:`scipy.optimize.least_squares`, the weights are re-evaluated at the new ``n``, and
this is repeated until ``n`` is stable (the iterated effective-variance method; Lybanon,
Am. J. Phys. 52, 22 (1984), shows it converges to the errors-in-variables estimate).

The standard deviation is ``σ_n = (JᵀJ)^(-1/2)`` with ``J_i = (∂f_i/∂n)/σ_eff,i`` at the
solution: *not* scaled by ``sqrt(χ²_red)`` when the uncertainties are given (they are
taken as true, and ``χ²_red`` tests them). Callers that have no uncertainties scale it
(``scipy.optimize.curve_fit``'s ``absolute_sigma=False``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

#: Relative change of ``n`` between reweighting passes that ends the iteration.
N_TOL = 1e-12

#: Reweighting passes at most.
MAX_PASSES = 50


@dataclass(frozen=True)
class FitResult:
    """``n``, its unscaled standard deviation, ``χ²`` at the solution, and passes used."""

    n: float
    sigma: float
    chi2: float
    passes: int
    at_bound: bool


def wls_fit(
    y: np.ndarray,
    model: Callable[[float], np.ndarray],
    dmodel_dn: Callable[[float], np.ndarray],
    sigma_eff: Callable[[float], np.ndarray],
    n0: float,
    lo: float,
    hi: float,
) -> FitResult:
    """Fit the scalar ``n`` to ``y ≈ model(n)`` with the iterated effective variance.

    Parameters
    ----------
    y : ndarray, shape (N,)
        Measurements (radians).
    model, dmodel_dn : callable
        ``n -> f(n)`` and ``n -> ∂f/∂n``, arrays of shape (N,).
    sigma_eff : callable
        ``n -> σ_eff(n)``, shape (N,), all > 0.
    n0 : float
        Starting value, strictly inside ``(lo, hi)``.
    lo, hi : float
        Bounds of ``n`` inside which the model and its derivatives are finite
        (``hi`` may be ``inf``).

    Returns
    -------
    FitResult
    """
    lo_in = lo + 1e-9 * (1.0 + abs(lo))
    hi_in = hi - 1e-9 * (1.0 + abs(hi)) if np.isfinite(hi) else np.inf
    n = min(max(float(n0), lo_in), hi_in)
    passes = 0
    while passes < MAX_PASSES:
        passes += 1
        w = sigma_eff(n)

        def res(p, w=w):
            return (y - model(p[0])) / w

        def jac(p, w=w):
            return (-dmodel_dn(p[0]) / w)[:, None]

        sol = least_squares(res, [n], jac=jac, bounds=([lo], [hi]), method="trf",
                            xtol=1e-14, ftol=1e-14, gtol=1e-14)
        n_new = float(sol.x[0])
        done = abs(n_new - n) <= N_TOL * abs(n)
        n = n_new
        if done:
            break
    w = sigma_eff(n)
    j = dmodel_dn(n) / w
    info = float(np.sum(j * j))
    sigma = 1.0 / np.sqrt(info) if info > 0.0 else np.inf
    chi2 = float(np.sum(((y - model(n)) / w) ** 2))
    span = 1e-7 * (1.0 + abs(n))
    at_bound = bool(n - lo < span or (np.isfinite(hi) and hi - n < span))
    return FitResult(n, float(sigma), chi2, passes, at_bound)


def uncertainty_scale(chi2: float, dof: int, given: bool, nominal_deg: float
                      ) -> tuple[float, float | None, float | None]:
    """``(scale of σ, χ²_red, reading σ in degrees)`` under the suite's σ policy.

    With the file's uncertainties (``given``) σ is not scaled and ``χ²_red = χ²/dof`` tests
    them; without, the readings' common σ is estimated from the scatter of a fit at the
    nominal σ: every σ is scaled by ``sqrt(χ²/dof)``, ``χ²_red`` is None (1 by
    construction) and the reading σ is ``nominal_deg`` times that scale.
    """
    if given:
        return 1.0, (chi2 / dof if dof > 0 else None), None
    scale = float(np.sqrt(chi2 / dof)) if dof > 0 and chi2 > 0 else 1.0
    return scale, None, nominal_deg * scale
