"""Refractive index from measured critical angles.

Model (docs/chapter-formulas.md §11): at the critical angle the refracted ray grazes the face,
``n sin θc = 1``, so ``θc = asin(1/n)`` and each reading alone gives ``n_k = 1/sin θc,k``
with ``σ(n_k) = cos θc / sin² θc · σ_θc``.

Method: ``n`` is fitted to all readings by weighted least squares on the angles
(:func:`.fitting.wls_fit`, model ``asin(1/n)``, ``∂θc/∂n = −1/(n sqrt(n² − 1))``), which
to first order is the inverse-variance weighted mean of the ``n_k``. ``σ(n)`` is from
the Jacobian, not scaled by ``sqrt(χ²_red)`` when ``critical_err_deg`` is given; without
it the readings are taken as equally uncertain, that σ is estimated from the scatter
and ``σ(n)`` scaled accordingly (``χ²_red`` reported as None). A reading is an
``outlier`` when ``|θc,k − θc(n)| > 3σ``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .data import CRITICAL_COLUMNS, LabDataError, read_table
from .fitting import uncertainty_scale, wls_fit
from .snell import NOMINAL_SIGMA_DEG, OUTLIER_PULL


@dataclass
class CriticalResult:
    """The fitted index and the per-reading comparison (angles in degrees)."""

    path: str
    n: float
    n_sigma: float | None
    fitted: bool
    chi2: float
    dof: int
    chi2_reduced: float | None
    sigma_scaled: bool
    reading_sigma_deg: float | None
    critical_deg: float
    critical_sigma_deg: float | None
    rows: list[dict] = field(default_factory=list)

    @property
    def outliers(self) -> list[int]:
        return [r["row"] for r in self.rows if r["flag"] != "ok"]


def read_critical(path):
    """Rows ``(row, line, θc rad, σ rad)`` and whether σ's were given."""
    table = read_table(path, CRITICAL_COLUMNS, min_rows=1)
    given = "critical_err_deg" in table.columns
    rows = []
    for k, r in enumerate(table.rows):
        s = r["critical_err_deg"] if given else NOMINAL_SIGMA_DEG
        rows.append((k + 1, table.lines[k], math.radians(r["critical_deg"]), math.radians(s)))
    return rows, given


def fit_critical(rows, uncertainties_given: bool, n_given: float | None = None,
                 path: str = "<data>") -> CriticalResult:
    """Fit ``n`` to critical-angle readings (or compare them with ``n_given``).

    Parameters
    ----------
    rows : list of tuple
        ``(row, line, theta_c, sigma)`` with angles in radians.
    uncertainties_given : bool
        Whether ``sigma`` is the file's (True) or nominal, to be rescaled.
    n_given : float, optional
        Use this index instead of fitting.
    path : str
        Data file name, for messages.

    Returns
    -------
    CriticalResult

    Raises
    ------
    LabDataError
        Fewer readings than parameters (1, or 2 when the scatter is estimated too).
    """
    need = (0 if n_given is not None else 1) + (0 if uncertainties_given else 1)
    if len(rows) < max(need, 1):
        what = "fit n" if uncertainties_given else "fit n and estimate the scatter"
        raise LabDataError(f"{path}: {len(rows)} row{'s' if len(rows) != 1 else ''}, need at "
                           f"least {need} to {what}")
    y = np.array([r[2] for r in rows])
    s = np.array([r[3] for r in rows])

    def model(n):  # θc = asin(1/n), docs/chapter-formulas.md §11
        return np.full_like(y, math.asin(1.0 / n))

    def d_n(n):
        return np.full_like(y, -1.0 / (n * math.sqrt((n - 1.0) * (n + 1.0))))

    if n_given is not None:
        if not n_given > 1.0:
            raise LabDataError(f"--n {n_given:g}: a critical angle needs n > 1")
        n, n_sigma = float(n_given), None
        chi2 = float(np.sum(((y - model(n)) / s) ** 2))
        dof = len(rows)
    else:
        n0 = float(np.median(1.0 / np.sin(y)))
        fit = wls_fit(y, model, d_n, lambda n: s, max(n0, 1.0 + 1e-6), 1.0 + 1e-9, np.inf)
        n, n_sigma, chi2 = fit.n, fit.sigma, fit.chi2
        dof = len(rows) - 1
    scale, chi2_red, reading = uncertainty_scale(chi2, dof, uncertainties_given, NOMINAL_SIGMA_DEG)
    if n_sigma is not None:
        n_sigma *= scale
    theta_c = math.asin(1.0 / n)
    theta_c_sigma = None if n_sigma is None else n_sigma / (n * math.sqrt((n - 1) * (n + 1)))

    out = []
    for row, line, tc, sig in rows:
        sig_s = sig * scale
        res = tc - theta_c
        n_k = 1.0 / math.sin(tc)  # n = 1/sin θc, docs/chapter-formulas.md §11
        n_k_sigma = math.cos(tc) / math.sin(tc) ** 2 * sig_s
        out.append({"row": row, "line": line, "critical_deg": math.degrees(tc),
                    "predicted_deg": math.degrees(theta_c), "residual_deg": math.degrees(res),
                    "sigma_deg": math.degrees(sig_s), "pull": res / sig_s, "n_row": n_k,
                    "n_row_sigma": n_k_sigma,
                    "flag": "outlier" if abs(res) > OUTLIER_PULL * sig_s else "ok"})
    return CriticalResult(path, n, n_sigma, n_given is None, chi2, dof, chi2_red,
                          not uncertainties_given, reading, math.degrees(theta_c),
                          None if theta_c_sigma is None else math.degrees(theta_c_sigma), out)
