"""Sub-pixel estimators for rendered images (docs/render-checks.md, "Estimators").

Every estimator here is *convention-independent*: it returns the same position for a
renderer that samples each pixel once at its centre (the reference, POV-Ray without
antialiasing) and for one that averages over the pixel's area (Mitsuba's box filter),
and it does not depend on the absolute level of the image (Fresnel losses, emitter
radiance).

* :func:`edge_per_row`: the location of a straight, slanted edge in each row, from the
  *area* the dark side occupies in a window around the predicted edge (slanted-edge
  method, ISO 12233 in spirit). With point sampling the per-row error is the rounding of
  the edge to a pixel centre, uniform in (−½, ½]; a slanted edge sweeps its phase
  through all values, so the mean over many rows converges to the true position. With
  area sampling each row is exact. Levels are straight lines fitted to each side of the
  window away from the edge, so a constant or drifting level (a ghost image, a Fresnel
  loss changing with the angle) cancels.
* :func:`predicted_crossing`: where a closed-form margin (positive on the lit side),
  evaluated at the pixel centres of a row, changes sign (linear interpolation).
* :func:`offset_estimate`: mean residual over rows and its standard error.
* :func:`quadratic_peak`: the stationary point of a quadratic fitted to a 5×5 window
  (of the log of a highlight), with its uncertainty propagated from per-pixel errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..results import Outcome, worst_case
from ._imaging import PREDICTED, save_failure

#: Half-width of the window (pixels) in which an edge is measured; pixels at least
#: :data:`GAP` from the predicted edge give the dark and lit levels (a straight line fitted
#: on each side, so a level that drifts across the window, e.g. a Fresnel transmittance
#: changing with the angle, does not move the edge).
WINDOW = 6
GAP = 2.0


def _level(x: np.ndarray, w: np.ndarray, use: np.ndarray) -> np.ndarray:
    """A straight line fitted to ``w[use]`` against ``x[use]``, evaluated at every ``x``
    (a constant when fewer than 3 points)."""
    if use.sum() < 3:
        return np.full_like(x, w[use].mean() if use.any() else np.nan)
    a, b = np.polyfit(x[use], w[use], 1)
    return a * x + b

#: Pass bound on a mean offset, in standard errors (a two-sided 4σ rule: false-alarm
#: probability 6e-5 per check for Gaussian noise), plus an absolute modelling floor.
K_SIGMA = 4.0
FLOOR_PX = 2e-3

#: Fewest lines, as a fraction of those predicted, in which an edge must be found (a dark
#: and a lit side where predicted); otherwise the edge is reported missing.
MIN_FOUND = 0.9


def predicted_crossing(margin_row: np.ndarray) -> float:
    """Fractional column (pixel-centre coordinates) where ``margin_row`` changes sign.

    NaN unless the finite margin changes sign exactly once.
    """
    m = np.asarray(margin_row, dtype=np.float64)
    ok = np.isfinite(m)
    idx = np.flatnonzero(ok[:-1] & ok[1:] & (np.sign(m[:-1]) != np.sign(m[1:])))
    if idx.size != 1:
        return math.nan
    a = int(idx[0])
    return a + m[a] / (m[a] - m[a + 1])


def edge_per_row(values: np.ndarray, predicted: np.ndarray, lit_right: np.ndarray
                 ) -> np.ndarray:
    """Measured edge column of each row, in pixel-centre coordinates.

    Parameters
    ----------
    values : ndarray (R, W)
        One channel of the rows analysed.
    predicted : ndarray (R,)
        Predicted edge columns (where the window is centred); NaN rows are skipped.
    lit_right : ndarray (R,) of bool
        Whether the lit side is to the right (larger columns) of the edge.

    Returns
    -------
    ndarray (R,)
        The edge: ``start − ½ + Σ (1 − f_i)`` over the window (lit on the right), with
        ``f = (v − dark)/(lit − dark)`` and the levels fitted to the pixels at least
        :data:`GAP` from the edge on each side. NaN where the window leaves the image or
        the levels do not differ.
    """
    values = np.asarray(values, dtype=np.float64)
    rows, width = values.shape
    out = np.full(rows, np.nan)
    for r in range(rows):
        c = predicted[r]
        if not math.isfinite(c):
            continue
        start = int(round(c)) - WINDOW
        stop = int(round(c)) + WINDOW + 1
        if start < 0 or stop > width:
            continue
        w = values[r, start:stop]
        x = np.arange(start, stop, dtype=np.float64)
        far = np.abs(x - c) >= GAP
        lit_side = (x > c) if lit_right[r] else (x < c)
        lit = _level(x, w, far & lit_side)
        dark = _level(x, w, far & ~lit_side)
        span = lit - dark
        if not np.all(span > 0.0):
            continue
        f = (w - dark) / span
        if lit_right[r]:
            out[r] = start - 0.5 + float(np.sum(1.0 - f))
        else:
            out[r] = start - 0.5 + float(np.sum(f))
    return out


@dataclass(frozen=True)
class Offset:
    """Mean of ``measured − predicted`` over rows, its standard error and the row count."""

    mean: float
    sigma: float
    rows: int

    @property
    def bound(self) -> float:
        """The pass bound on ``|mean|``: :data:`K_SIGMA` standard errors + :data:`FLOOR_PX`."""
        return K_SIGMA * self.sigma + FLOOR_PX


def offset_estimate(measured: np.ndarray, predicted: np.ndarray) -> Offset:
    """Mean residual over the rows where both are finite, and its standard error.

    NaN when the edge was found in fewer than :data:`MIN_FOUND` of the predicted lines.
    The standard error ``std/√N`` treats the per-row errors as independent: for a
    point-sampled (deterministic) renderer they are the roundings of a slanted edge to
    pixel centres, whose mean is much closer to zero than that, so the bound is
    conservative there; for a Monte Carlo renderer it is the statistical error.
    """
    d = np.asarray(measured, dtype=np.float64) - np.asarray(predicted, dtype=np.float64)
    expected = int(np.isfinite(np.asarray(predicted, dtype=np.float64)).sum())
    d = d[np.isfinite(d)]
    if d.size < max(8, MIN_FOUND * expected):  # the edge is not where it should be
        return Offset(math.nan, math.nan, int(d.size))
    return Offset(float(d.mean()), float(d.std(ddof=1) / math.sqrt(d.size)), int(d.size))


def rows_edge(values: np.ndarray, margin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Predicted and measured edge column per row of an image channel (H, W).

    ``margin`` (H, W) is the closed-form signed distance to the edge at each pixel centre,
    positive where the emitter is seen; NaN where the prediction does not apply.
    """
    pred = np.array([predicted_crossing(m) for m in margin])
    lit_right = np.array([np.nanmean(np.sign(np.diff(m))) > 0 if np.isfinite(m).sum() > 1
                          else True for m in margin])
    return pred, edge_per_row(values, pred, lit_right)


# Peaks --------------------------------------------------------------------------------

#: Half-size of the window of a quadratic peak fit (5×5 pixels).
PEAK_HALF = 2


def _design(half: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dy, dx = np.mgrid[-half:half + 1, -half:half + 1]
    x, y = dx.ravel().astype(float), dy.ravel().astype(float)
    return np.stack([np.ones_like(x), x, y, x * x, x * y, y * y], axis=1), x, y


def _stationary(c: np.ndarray) -> np.ndarray:
    # f = c0 + c1 x + c2 y + c3 x² + c4 xy + c5 y²: gradient zero
    a = np.array([[2 * c[3], c[4]], [c[4], 2 * c[5]]])
    return np.linalg.solve(a, -c[1:3])


def quadratic_peak(field: np.ndarray, centre: tuple[int, int],
                   sigma: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Sub-pixel maximum ``(col, row)`` of ``field`` (H, W) near ``centre = (row, col)``.

    A quadratic in (x, y) is fitted by least squares to the 5×5 window about ``centre``;
    its stationary point is returned with the standard deviations ``(σ_col, σ_row)``
    propagated linearly from per-pixel errors ``sigma`` (scalar or (H, W)).
    """
    h = PEAK_HALF
    r0, c0 = centre
    win = np.asarray(field[r0 - h:r0 + h + 1, c0 - h:c0 + h + 1], dtype=np.float64).ravel()
    s = np.broadcast_to(np.asarray(sigma, dtype=np.float64), np.shape(field))
    s = s[r0 - h:r0 + h + 1, c0 - h:c0 + h + 1].ravel()
    a, _, _ = _design(h)
    pinv = np.linalg.pinv(a)
    coef = pinv @ win
    pos = _stationary(coef)
    # d pos / d coef by central differences (the map is smooth), then through pinv
    jac = np.zeros((2, 6))
    for k in range(6):
        step = 1e-6 * max(1.0, abs(coef[k]))
        e = np.zeros(6)
        e[k] = step
        jac[:, k] = (_stationary(coef + e) - _stationary(coef - e)) / (2 * step)
    g = jac @ pinv  # (2, 25)
    sd = np.sqrt((g * g) @ (s * s))
    return np.array([c0 + pos[0], r0 + pos[1]]), sd


def edge_mask(predicted: np.ndarray, shape: tuple[int, int], transposed: bool = False
              ) -> np.ndarray:
    """Boolean image (H, W) marking the predicted edge pixel of each analysed line, for a
    failure diagnostic (``transposed``: the lines are columns)."""
    h, w = shape
    mask = np.zeros((w, h) if transposed else (h, w), dtype=bool)
    for r, c in enumerate(predicted):
        if math.isfinite(c):
            mask[r, int(np.clip(round(c), 0, mask.shape[1] - 1))] = True
    return mask.T if transposed else mask


def judged(s, stem: str, image: np.ndarray, predicted: np.ndarray, error: float,
           bound: float, fields: dict, what: str, missing: str,
           transposed: bool = False) -> Outcome:
    """The outcome of one measured edge: ``missing`` when ``error`` is NaN (no edge where
    predicted), else ``|error| ≤ bound``; a failure saves ``image`` and a diagnostic with
    the predicted edge (``predicted`` per line; lines are columns when ``transposed``)."""
    marks = [(edge_mask(predicted, image.shape[:2], transposed), PREDICTED)]
    if not math.isfinite(error):
        return Outcome(False, message=f"{missing}; " + save_failure(s, stem, image, marks))
    out = worst_case(np.array([abs(error)]), bound,
                     {k: np.array([v]) for k, v in fields.items()}, what)
    if not out.passed:
        out.message += "; " + save_failure(s, stem, image, marks)
    return out
