"""Fit the refractive index of a semicircular block to measured Snell angle pairs.

Model (Snell's law, docs/chapter-formulas.md §11, ``n₁ sin θ₁ = n₂ sin θ₂`` with air ``n = 1``):

* ``in`` row, air → block: ``θr = asin(sin θi / n)``;
* ``out`` row, block → air: ``θr = asin(n sin θi)``, and total internal reflection (no
  refracted ray) when ``n sin θi > 1``.

Method: weighted least squares with errors in both variables by the iterated
effective variance ``σ_eff² = σ_r² + (∂θr/∂θi)² σ_i²`` (:mod:`.fitting`), solved with
:func:`scipy.optimize.least_squares` on the rows that show a refracted ray. ``σ(n)``
comes from the Jacobian; it is **not** scaled by ``sqrt(χ²_red)`` when the file gives
uncertainties (a missing one of the two columns counts as 0). With neither column the
two readings are assumed equally uncertain, that common σ is estimated from the scatter
(``σ = 1° · sqrt(χ²/dof)`` from a 1° nominal fit), which is the same as scaling
``σ(n)`` by ``sqrt(χ²_red)``; ``χ²_red`` is then 1 by construction and reported as
None.

Constraints: an ``out`` row with a refracted ray needs ``n sin θi ≤ 1``, so it bounds
``n ≤ 1/sin θi`` (the fit is confined there); a TIR row (``out``, ``refraction_deg``
empty) says ``n ≥ 1/sin θi``. TIR rows carry no angle to fit: they give the lower bound
reported as ``tir_lower_bound`` and each is checked against the fit, flagged
``tir-inconsistent`` when ``θi < θc(n) − 3 sqrt(σ_i² + σ_θc²)``. A refracted row is an
``outlier`` when ``|residual| > 3 σ_eff``.

Critical angle: ``θc = asin(1/n)`` (docs/chapter-formulas.md §11),
``σ_θc = σ_n / (n sqrt(n² − 1))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .data import SNELL_COLUMNS, LabDataError, Table, read_table
from .fitting import wls_fit

#: Pull above which a row is flagged (|residual| > OUTLIER_PULL · σ_eff).
OUTLIER_PULL = 3.0

#: Nominal reading error (degrees) used when the file gives no uncertainties.
NOMINAL_SIGMA_DEG = 1.0


@dataclass(frozen=True)
class SnellRow:
    """One measurement in radians; ``theta_r`` is None for "no refracted ray"."""

    row: int  # 1-based data row
    line: int
    direction: str
    theta_i: float
    theta_r: float | None
    sigma_i: float
    sigma_r: float


@dataclass
class SnellResult:
    """The fit and the per-row comparison (angles in degrees)."""

    path: str
    n: float
    n_sigma: float | None
    fitted: bool
    chi2: float
    dof: int
    chi2_reduced: float | None
    sigma_scaled: bool
    reading_sigma_deg: float | None
    critical_deg: float | None
    critical_sigma_deg: float | None
    tir_lower_bound: float | None
    out_upper_bound: float | None
    at_bound: bool
    rows: list[dict] = field(default_factory=list)

    @property
    def outliers(self) -> list[int]:
        return [r["row"] for r in self.rows if r["flag"] != "ok" and r["flag"] != "tir"]


# The model --------------------------------------------------------------------------------

def refraction_angle(theta_i, n, direction):
    """Snell's law (docs/chapter-formulas.md §11): refraction angle(s) in radians, NaN under TIR.

    ``direction`` is ``"in"`` (air → block, ``asin(sin θi / n)``) or ``"out"``
    (block → air, ``asin(n sin θi)``); arrays broadcast, ``direction`` may be an array
    of strings.
    """
    theta_i = np.asarray(theta_i, dtype=np.float64)
    out = np.asarray(direction) == "out"
    s = np.where(out, n * np.sin(theta_i), np.sin(theta_i) / n)
    with np.errstate(invalid="ignore"):
        return np.where(s <= 1.0, np.arcsin(np.minimum(s, 1.0)), np.nan)


def _derivatives(theta_i: np.ndarray, n: float, out: np.ndarray):
    """``θr``, ``∂θr/∂θi`` and ``∂θr/∂n`` of the Snell model (docs/chapter-formulas.md §11)."""
    si, ci = np.sin(theta_i), np.cos(theta_i)
    s = np.where(out, n * si, si / n)
    cr = np.sqrt(np.maximum((1.0 - s) * (1.0 + s), 0.0))
    f = np.arcsin(np.clip(s, -1.0, 1.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        d_i = np.where(out, n * ci, ci / n) / cr
        d_n = np.where(out, si, -si / (n * n)) / cr
    return f, d_i, d_n


def critical_angle(n: float, n_sigma: float | None) -> tuple[float | None, float | None]:
    """``θc = asin(1/n)`` and its propagated σ in radians (docs/chapter-formulas.md §11)."""
    if not n > 1.0:
        return None, None
    theta_c = math.asin(1.0 / n)
    if n_sigma is None:
        return theta_c, None
    return theta_c, n_sigma / (n * math.sqrt((n - 1.0) * (n + 1.0)))


# Reading ------------------------------------------------------------------------------------

def rows_from_table(table: Table) -> tuple[list[SnellRow], bool]:
    """Measurements in radians, and whether the file gave any uncertainty column."""
    have_i = "incidence_err_deg" in table.columns
    have_r = "refraction_err_deg" in table.columns
    given = have_i or have_r
    rows = []
    for k, r in enumerate(table.rows):
        theta_r = r["refraction_deg"]
        if theta_r is None and r["direction"] != "out":
            raise LabDataError(f"{table.where(k)}: refraction_deg is empty; only an 'out' row "
                               f"(light leaving the block) may have no refracted ray")
        if given:
            s_i = math.radians(r["incidence_err_deg"]) if have_i else 0.0
            s_r = math.radians(r["refraction_err_deg"]) if have_r else 0.0
        else:
            s_i = s_r = math.radians(NOMINAL_SIGMA_DEG)
        rows.append(SnellRow(k + 1, table.lines[k], r["direction"],
                             math.radians(r["incidence_deg"]),
                             None if theta_r is None else math.radians(theta_r), s_i, s_r))
    return rows, given


def read_snell(path) -> tuple[list[SnellRow], bool]:
    """Read and validate a Snell CSV file (see :mod:`.data`)."""
    return rows_from_table(read_table(path, SNELL_COLUMNS, min_rows=1))


# Fitting ----------------------------------------------------------------------------------

def _initial_n(refr: list[SnellRow]) -> float:
    guesses = []
    for r in refr:
        if r.theta_i > 0.02 and r.theta_r > 0.02:
            a, b = math.sin(r.theta_i), math.sin(r.theta_r)
            guesses.append(a / b if r.direction == "in" else b / a)
    return float(np.median(guesses)) if guesses else 1.5


def fit_snell(rows: list[SnellRow], uncertainties_given: bool, n_given: float | None = None,
              path: str = "<data>") -> SnellResult:
    """Fit ``n`` (or use ``n_given``) and compare every row with Snell's law.

    Parameters
    ----------
    rows : list of SnellRow
        Measurements (radians).
    uncertainties_given : bool
        Whether the σ's are the file's (True) or the nominal ones to be rescaled.
    n_given : float, optional
        Use this index instead of fitting.
    path : str
        Name of the data file, for messages.

    Returns
    -------
    SnellResult

    Raises
    ------
    LabDataError
        Fewer rows with a refracted ray than fitted parameters (1, or 2 when the scatter
        must also be estimated), or rows whose uncertainties are all zero.
    """
    refr = [r for r in rows if r.theta_r is not None]
    tir_rows = [r for r in rows if r.theta_r is None]
    n_params = (0 if n_given is not None else 1) + (0 if uncertainties_given else 1)
    if len(refr) < max(n_params, 1 if n_given is None else 0):
        need = max(n_params, 1)
        what = "fit n" if uncertainties_given else "fit n and estimate the scatter"
        raise LabDataError(f"{path}: {len(refr)} row{'s' if len(refr) != 1 else ''} with a "
                           f"refracted ray, need at least {need} to {what}"
                           + ("" if uncertainties_given else " (no uncertainty columns)"))
    ti = np.array([r.theta_i for r in refr])
    y = np.array([r.theta_r for r in refr])
    out = np.array([r.direction == "out" for r in refr], dtype=bool)
    s_i = np.array([r.sigma_i for r in refr])
    s_r = np.array([r.sigma_r for r in refr])

    def model(n):
        return _derivatives(ti, n, out)[0]

    def d_n(n):
        return _derivatives(ti, n, out)[2]

    def sig(n):
        d_i = _derivatives(ti, n, out)[1]
        return np.sqrt(s_r * s_r + d_i * d_i * s_i * s_i)

    # domain of the model: sin θi / n ≤ 1 for 'in' rows, n sin θi ≤ 1 for refracted 'out'
    sin_in = np.sin(ti[~out])
    lo = float(sin_in.max()) if sin_in.size else 0.0
    lo = max(lo, 1e-6)
    sin_out = np.sin(ti[out])
    sin_out = sin_out[sin_out > 0.0]
    hi = float(1.0 / sin_out.max()) if sin_out.size else np.inf
    out_upper = None if not np.isfinite(hi) else hi
    tir_sin = [math.sin(r.theta_i) for r in tir_rows if r.theta_i > 0.0]
    tir_lower = 1.0 / max(tir_sin) if tir_sin else None
    if tir_rows and not tir_sin:
        r0 = tir_rows[0]
        raise LabDataError(f"{path} row {r0.row} (line {r0.line}): no refracted ray at "
                           f"incidence 0 is impossible (light at normal incidence always exits)")

    # a row without any uncertainty cannot be weighted (σ_r = 0 and ∂θr/∂θi = 0 at 90°)
    n_start = n_given if n_given is not None else _initial_n(refr)
    n_start = min(max(n_start, lo * 1.01), hi * 0.99)
    for r, s in zip(refr, sig(n_start), strict=True):
        if not s > 1e-9:
            raise LabDataError(f"{path} row {r.row} (line {r.line}): the uncertainty of this "
                               f"row is zero (give refraction_err_deg)")

    if n_given is not None:
        n, n_sigma, at_bound = float(n_given), None, False
        w = sig(n)
        with np.errstate(invalid="ignore"):
            chi2 = float(np.nansum(((y - refraction_angle(ti, n, np.where(out, "out", "in")))
                                    / w) ** 2))
        dof = len(refr)
    else:
        # keep cos θr away from 0 at the domain's ends (derivatives finite)
        lo_b = lo * (1.0 + 1e-9)
        hi_b = hi * (1.0 - 1e-9) if np.isfinite(hi) else np.inf
        if not lo_b < hi_b:
            raise LabDataError(f"{path}: the rows are inconsistent with any n (an 'in' row at "
                               f"90 degrees needs n >= 1, an 'out' row refracted at 90 "
                               f"degrees n <= 1)")
        fit = wls_fit(y, model, d_n, sig, _initial_n(refr), lo_b, hi_b)
        n, n_sigma, chi2, at_bound = fit.n, fit.sigma, fit.chi2, fit.at_bound
        dof = len(refr) - 1

    scale = 1.0
    if uncertainties_given:
        chi2_red = chi2 / dof if dof > 0 else None
        reading = None
    else:
        scale = math.sqrt(chi2 / dof) if dof > 0 and chi2 > 0 else 1.0
        chi2_red = None
        reading = NOMINAL_SIGMA_DEG * scale
    if n_sigma is not None:
        n_sigma *= scale
    theta_c, theta_c_sigma = critical_angle(n, n_sigma)

    results = []
    by_row = {r.row: i for i, r in enumerate(refr)}
    pred_all = refraction_angle([r.theta_i for r in rows], n, [r.direction for r in rows])
    w_all = sig(n) * scale
    for r, pred in zip(rows, pred_all, strict=True):
        entry = {"row": r.row, "line": r.line, "direction": r.direction,
                 "incidence_deg": math.degrees(r.theta_i),
                 "refraction_deg": None if r.theta_r is None else math.degrees(r.theta_r),
                 "predicted_deg": None if math.isnan(pred) else math.degrees(pred),
                 "incidence_err_deg": math.degrees(r.sigma_i * scale),
                 "refraction_err_deg": math.degrees(r.sigma_r * scale),
                 "residual_deg": None, "sigma_eff_deg": None, "pull": None, "flag": "ok"}
        if r.theta_r is not None:
            w = float(w_all[by_row[r.row]])
            if math.isnan(pred):  # only with --n: a refracted ray where n predicts TIR
                entry["flag"] = "refracted-beyond-critical"
            else:
                res = r.theta_r - float(pred)
                pull = res / w
                entry.update(residual_deg=math.degrees(res), sigma_eff_deg=math.degrees(w),
                             pull=pull)
                if abs(pull) > OUTLIER_PULL:
                    entry["flag"] = "outlier"
        else:
            entry["flag"] = "tir"
            if theta_c is not None:
                s_m = math.hypot(r.sigma_i * scale, theta_c_sigma or 0.0)
                margin = r.theta_i - theta_c
                entry["pull"] = margin / s_m if s_m > 0 else None
                entry["sigma_eff_deg"] = math.degrees(s_m)
                if margin < -OUTLIER_PULL * s_m:
                    entry["flag"] = "tir-inconsistent"
            else:
                entry["flag"] = "tir-inconsistent"
        results.append(entry)

    return SnellResult(
        path=path, n=n, n_sigma=n_sigma, fitted=n_given is None, chi2=chi2, dof=dof,
        chi2_reduced=chi2_red, sigma_scaled=not uncertainties_given, reading_sigma_deg=reading,
        critical_deg=None if theta_c is None else math.degrees(theta_c),
        critical_sigma_deg=None if theta_c_sigma is None else math.degrees(theta_c_sigma),
        tir_lower_bound=tir_lower, out_upper_bound=out_upper, at_bound=at_bound, rows=results)
