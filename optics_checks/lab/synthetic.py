"""Synthetic lab measurements with known truth and documented noise.

The shipped example files (``data/*.csv``, written by ``data/make_examples.py``) and
the tests' fit-back checks are made here. The noise model is the classical one: the
true angles are on a nominal grid, and each recorded angle is the true one plus an
independent Gaussian reading error, ``N(0, σ²)``, optionally rounded to a protractor
resolution. Under total internal reflection (decided on the *true* angle) the refracted
angle is left empty.

Bare § numbers in this module refer to docs/chapter-formulas.md.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from .snell import refraction_angle


def _round(x: float, step: float | None) -> float:
    return x if not step else round(round(x / step) * step, 10)


def snell_rows(n: float, incidences_deg: Iterable[float], rng: np.random.Generator,
               sigma_i_deg: float = 0.5, sigma_r_deg: float = 0.5, direction: str = "in",
               resolution_deg: float | None = None) -> list[dict]:
    """Rows ``{incidence_deg, refraction_deg, incidence_err_deg, refraction_err_deg,
    direction}`` for a block of index ``n``.

    Parameters
    ----------
    n : float
        True refractive index.
    incidences_deg : iterable of float
        True incidence angles (degrees).
    rng : numpy.random.Generator
        Source of the reading errors.
    sigma_i_deg, sigma_r_deg : float
        Standard deviations of the Gaussian reading errors (degrees), also written to
        the uncertainty columns.
    direction : {"in", "out"}
        Air → block or block → air.
    resolution_deg : float, optional
        Round recorded angles to this step (a protractor's graduation).

    Returns
    -------
    list of dict
        ``refraction_deg`` is None for a TIR row (only ``out``). Recorded angles are
        clipped into [0, 90].
    """
    rows = []
    for a in incidences_deg:
        true_r = float(refraction_angle(math.radians(a), n, direction))  # Snell, §11
        inc = a + sigma_i_deg * rng.standard_normal()
        ref = None
        if not math.isnan(true_r):
            ref = math.degrees(true_r) + sigma_r_deg * rng.standard_normal()
            ref = _round(min(max(ref, 0.0), 90.0), resolution_deg)
        rows.append({"incidence_deg": _round(min(max(inc, 0.0), 90.0), resolution_deg),
                     "refraction_deg": ref, "incidence_err_deg": sigma_i_deg,
                     "refraction_err_deg": sigma_r_deg, "direction": direction})
    return rows


def critical_rows(n: float, count: int, rng: np.random.Generator, sigma_deg: float = 0.5,
                  resolution_deg: float | None = None) -> list[dict]:
    """``count`` noisy readings of the critical angle ``asin(1/n)``.

    docs/chapter-formulas.md §11.
    """
    theta_c = math.degrees(math.asin(1.0 / n))
    return [{"critical_deg": _round(theta_c + sigma_deg * rng.standard_normal(), resolution_deg),
             "critical_err_deg": sigma_deg} for _ in range(count)]


def csv_text(columns: Sequence[str], rows: Iterable[dict]) -> str:
    """CSV text with a header; None is written as an empty cell, floats with ``%g``."""
    def cell(v):
        if v is None:
            return ""
        if isinstance(v, float):
            return f"{v:.10g}"
        return str(v)

    lines = [",".join(columns)]
    lines += [",".join(cell(r.get(c)) for c in columns) for r in rows]
    return "\n".join(lines) + "\n"
