"""Image comparison: error statistics, tolerance classes and a heat map.

Errors are per pixel, the largest absolute channel difference ``|Δ|`` of two linear
images. The exact-subset tolerance (issue #5, docs/povray-semantics.md §8, §10): ``|Δ| ≤ 2/65535``
on at least 99.9 % of the compared pixels and ``|Δ| ≤ 1e-3`` on every one of them —
the only known exceptions to 16-bit agreement are POV-Ray's shadow-cache pixels at
grazing terminators (docs/povray-semantics.md §10.1), which stay below 1e-3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Per-pixel bound met by "nearly all" pixels of an exact-subset case.
LSB2 = 2.0 / 65535.0
#: Fraction of pixels that must be within :data:`LSB2`.
MIN_FRACTION = 0.999
#: Bound on every compared pixel.
MAX_ERROR = 1.0e-3


@dataclass
class Comparison:
    """Statistics of ``|Δ|`` over the compared pixels."""

    pixels: int
    compared: int
    max: float
    mean: float
    p50: float
    p99: float
    p999: float
    psnr: float
    beyond: int  # compared pixels with |Δ| > LSB2
    beyond_max: int  # compared pixels with |Δ| > MAX_ERROR
    worst_pixel: tuple[int, int]  # (row, column)

    @property
    def fraction_within(self) -> float:
        return 1.0 - self.beyond / self.compared if self.compared else 1.0

    @property
    def passed(self) -> bool:
        """The exact-subset criterion on the compared pixels (none compared: a failure)."""
        return self.compared > 0 and self.fraction_within >= MIN_FRACTION and self.beyond_max == 0

    def report(self) -> str:
        lsb = self.max * 65535.0
        lines = [
            f"pixels compared   {self.compared} of {self.pixels}",
            f"max |d|           {self.max:.3e}  ({lsb:.2f} LSB16) at row {self.worst_pixel[0]},"
            f" column {self.worst_pixel[1]}",
            f"mean |d|          {self.mean:.3e}",
            f"percentiles       50%: {self.p50:.3e}  99%: {self.p99:.3e}  99.9%: {self.p999:.3e}",
            f"PSNR              {self.psnr:.2f} dB" if math.isfinite(self.psnr)
            else "PSNR              inf (identical)",
            f"beyond 2/65535    {self.beyond} pixels ({100 * (1 - self.fraction_within):.3f} %)",
            f"beyond 1e-3       {self.beyond_max} pixels",
            f"exact-subset tolerance: {'PASS' if self.passed else 'FAIL'}",
        ]
        return "\n".join(lines)


def pixel_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``max_c |a − b|`` per pixel, shape (H, W)."""
    if a.shape != b.shape:
        raise ValueError(f"image sizes differ: {a.shape[1]}x{a.shape[0]} vs "
                         f"{b.shape[1]}x{b.shape[0]}")
    return np.abs(a - b).max(axis=2)


def compare(a: np.ndarray, b: np.ndarray, mask: np.ndarray | None = None) -> Comparison:
    """Statistics of ``|a − b|`` over the pixels where ``mask`` (default: all).

    Parameters
    ----------
    a, b : ndarray
        Linear images (H, W, 3).
    mask : ndarray of bool, optional
        (H, W): the pixels to compare.
    """
    err = pixel_error(a, b)
    sel = np.ones(err.shape, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    e = err[sel]
    if e.size == 0:
        return Comparison(err.size, 0, 0.0, 0.0, 0.0, 0.0, 0.0, math.inf, 0, 0, (0, 0))
    mse = float(np.mean((a - b)[sel] ** 2))
    masked = np.where(sel, err, -1.0)
    r, c = np.unravel_index(int(np.argmax(masked)), err.shape)
    return Comparison(
        pixels=err.size, compared=int(e.size), max=float(e.max()), mean=float(e.mean()),
        p50=float(np.percentile(e, 50)), p99=float(np.percentile(e, 99)),
        p999=float(np.percentile(e, 99.9)),
        psnr=10.0 * math.log10(1.0 / mse) if mse > 0 else math.inf,
        beyond=int(np.count_nonzero(e > LSB2 + 1e-12)),
        beyond_max=int(np.count_nonzero(e > MAX_ERROR)),
        worst_pixel=(int(r), int(c)),
    )


@dataclass
class Thresholds:
    """An image-diff gate in the manner of OpenImageIO's ``idiff``: a pixel fails when its
    ``|Δ|`` exceeds ``fail``; the comparison fails when more than ``failpercent`` % of
    the pixels fail; pixels beyond ``warn`` (but within the gate) are reported, not
    failed."""

    fail: float = MAX_ERROR
    failpercent: float = 0.0
    warn: float | None = None

    def judge(self, a: np.ndarray, b: np.ndarray) -> tuple[bool, list[str]]:
        """``(passed, report lines)`` of ``a`` against ``b``."""
        err = pixel_error(a, b)
        n = err.size
        failing = int(np.count_nonzero(err > self.fail))
        share = 100.0 * failing / n if n else 0.0
        passed = n > 0 and share <= self.failpercent
        lines = [f"beyond --fail {self.fail:g}  {failing} pixels ({share:.3f} %, allowed "
                 f"{self.failpercent:g} %)"]
        if self.warn is not None:
            warned = int(np.count_nonzero(err > self.warn))
            lines.append(f"beyond --warn {self.warn:g}  {warned} pixels"
                         + ("  WARNING" if warned and passed else ""))
        lines.append(f"thresholds: {'PASS' if passed else 'FAIL'}")
        return passed, lines


def heatmap(a: np.ndarray, b: np.ndarray, mask: np.ndarray | None = None,
            scale: float | None = None) -> np.ndarray:
    """An 8-bit-ready RGB heat map (H, W, 3) in [0, 1] of ``|a − b|``.

    Black: equal; blue → red → yellow → white with growing error, on a log scale from
    0.5 LSB16 to ``scale`` (default: the maximum error, at least 16 LSB16). Pixels
    outside ``mask`` are dark grey.
    """
    err = pixel_error(a, b)
    lo = 0.5 / 65535.0
    hi = max(scale or float(err.max()), 16.0 / 65535.0)
    t = np.clip(np.log(np.maximum(err, lo) / lo) / math.log(hi / lo), 0.0, 1.0)
    stops = np.array([[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 1, 0], [1, 1, 1]], dtype=float)
    x = t * (len(stops) - 1)
    k = np.minimum(x.astype(int), len(stops) - 2)
    frac = (x - k)[..., None]
    rgb = stops[k] * (1 - frac) + stops[k + 1] * frac
    rgb[err <= lo] = 0.0
    if mask is not None:
        rgb[~np.asarray(mask, dtype=bool)] = 0.2
    return rgb


def write_heatmap(path, a, b, mask=None) -> None:
    """Write :func:`heatmap` as an 8-bit PNG (values written as they are, no sRGB curve)."""
    from .image import write_png8

    write_png8(path, heatmap(a, b, mask))
