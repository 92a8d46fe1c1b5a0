"""Pictures of a report: display PNGs, |Δ| maps, FLIP error maps and sampling plots.

* Images are written as 8-bit sRGB PNGs with pypng (linear values clipped to [0, 1]).
* |Δ| maps show ``max over channels |a − b|`` on a log scale from 10⁻⁷ to the largest
  difference (black: equal), with the scale written under the picture.
* FLIP (NVIDIA's perceptual difference, PyPI ``flip-evaluator``, the ``[report]`` extra)
  runs in HDR mode on the linear images with the exposure range **pinned** to
  :data:`FLIP_HDR_PARAMETERS`: left automatic, FLIP derives it from the reference's
  luminance and on a mostly black image picks ranges such as 1.4 → 24 stops.
* Sampling plots (matplotlib, the ``[plots]`` extra) are histograms of ``cos θ`` and ``φ``
  of the implementation's sphere samples against the uniform expectation.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import write_atomic

#: FLIP HDR exposures: one per stop from 1/4 to 64 times the linear value (a render's white
#: at 1 is seen from 2 stops under to 6 stops over; dark shadows at 1/64 are seen too).
FLIP_HDR_PARAMETERS = {"startExposure": -2.0, "stopExposure": 6.0, "numExposures": 9}

FLIP_MISSING = ("FLIP maps need the report extra: pip install 'reference-tracer[report]' "
                "(PyPI flip-evaluator)")
PLOTS_MISSING = "plots need matplotlib: pip install 'reference-tracer[plots]'"


def _atomic_png(path: Path, rows: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 array as a PNG, atomically."""
    import png

    h, w, _ = rows.shape
    buf = io.BytesIO()
    png.Writer(w, h, bitdepth=8, greyscale=False).write_array(buf, rows.reshape(-1))
    write_atomic(path, buf.getvalue())


def srgb8(img: np.ndarray) -> np.ndarray:
    """Linear (H, W, 3) → 8-bit sRGB (IEC 61966-2-1), clipped to [0, 1]."""
    x = np.clip(np.nan_to_num(np.asarray(img, dtype=np.float64)), 0.0, 1.0)
    s = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)
    return np.rint(s * 255.0).astype(np.uint8)


def write_image(path: Path, img: np.ndarray) -> None:
    """Save a linear image for display (sRGB, 8 bits)."""
    _atomic_png(path, srgb8(img))


#: Colour ramp of the |Δ| map: black, blue, red, yellow, white.
_RAMP = np.array([[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 1, 0], [1, 1, 1]], dtype=np.float64)


def diff_map(a: np.ndarray, b: np.ndarray, floor: float = 1e-7) -> tuple[np.ndarray, float]:
    """RGB (H, W, 3) in [0, 1] of ``max_c |a − b|`` on a log scale from ``floor`` up; and
    the largest difference. Equal pixels are black."""
    err = np.nan_to_num(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)),
                        nan=np.inf).max(axis=2)
    err = np.where(np.isfinite(err), err, 1e300)
    top = float(err.max())
    hi = max(top, floor * 10.0)
    t = np.clip(np.log(np.maximum(err, floor) / floor) / np.log(hi / floor), 0.0, 1.0)
    x = t * (len(_RAMP) - 1)
    k = np.minimum(x.astype(int), len(_RAMP) - 2)
    frac = (x - k)[..., None]
    rgb = _RAMP[k] * (1 - frac) + _RAMP[k + 1] * frac
    rgb[err <= floor] = 0.0
    return rgb, top


def write_diff(path: Path, a: np.ndarray, b: np.ndarray) -> float:
    """Save :func:`diff_map` (values written as they are); return the largest |Δ|."""
    rgb, top = diff_map(a, b)
    _atomic_png(path, np.rint(rgb * 255.0).astype(np.uint8))
    return top


def write_colour_bar(path: Path, width: int = 240, height: int = 10) -> None:
    """The |Δ| colour ramp, left (10⁻⁷, black) to right (the map's largest |Δ|, white)."""
    t = np.linspace(0.0, 1.0, width) * (len(_RAMP) - 1)
    k = np.minimum(t.astype(int), len(_RAMP) - 2)
    frac = (t - k)[:, None]
    row = _RAMP[k] * (1 - frac) + _RAMP[k + 1] * frac
    _atomic_png(path, np.rint(np.broadcast_to(row, (height, width, 3)) * 255.0).astype(np.uint8))


def diff_ticks(top: float, floor: float = 1e-7) -> list[tuple[float, str]]:
    """(position in [0, 1], label) of the colour bar's ticks for a map whose largest |Δ|
    is ``top``: the ends and the decades between (log scale, as :func:`diff_map`)."""
    hi = max(top, floor * 10.0)
    span = np.log(hi / floor)
    ticks = [(0.0, f"{floor:.0e}")]
    for e in range(int(np.floor(np.log10(floor))) + 1, int(np.floor(np.log10(hi))) + 1):
        pos = float(np.log(10.0 ** e / floor) / span)
        if pos - ticks[-1][0] >= 0.2 and pos <= 0.85:  # labels ~40 px apart on 240 px
            ticks.append((pos, f"1e{e}"))
    ticks.append((1.0, f"{hi:.2g}"))
    return ticks


#: OpenMP threads of FLIP's own (vendored) libgomp, unless ``OMP_NUM_THREADS`` is set:
#: one, because on the shared 2-vCPU machine its spinning pool made each call ~7x slower
#: (2.3–3.7 s against 0.39–0.83 s per 96×72 pair; 3 alternating runs of 3 calls, load ~26).
FLIP_THREADS = "1"


def _flip():
    """``flip_evaluator``, its OpenMP pool sized at load time (libgomp reads
    ``OMP_NUM_THREADS`` once, when the library loads); the environment is restored."""
    import sys

    if "flip_evaluator" in sys.modules:
        return sys.modules["flip_evaluator"]
    import os

    unset = "OMP_NUM_THREADS" not in os.environ
    if unset:
        os.environ["OMP_NUM_THREADS"] = FLIP_THREADS
    try:
        import flip_evaluator
    finally:
        if unset:
            os.environ.pop("OMP_NUM_THREADS", None)
    return flip_evaluator


def flip_available() -> bool:
    """True when ``flip_evaluator`` imports."""
    try:
        _flip()
    except ImportError:
        return False
    return True


def flip_hdr(reference: np.ndarray, test: np.ndarray) -> tuple[np.ndarray, float]:
    """FLIP in HDR mode with pinned exposures: magma error map (H, W, 3) and mean error."""
    flip = _flip()
    ref = np.ascontiguousarray(np.clip(np.nan_to_num(reference), 0.0, None), dtype=np.float32)
    tst = np.ascontiguousarray(np.clip(np.nan_to_num(test), 0.0, None), dtype=np.float32)
    err, mean, _ = flip.evaluate(ref, tst, "HDR", parameters=dict(FLIP_HDR_PARAMETERS))
    return np.asarray(err), float(mean)


def write_flip(path: Path, reference: np.ndarray, test: np.ndarray) -> float:
    """Save FLIP's magma error map; return its mean. Equal images have FLIP error 0 at
    every pixel (colour and feature differences both vanish): FLIP is not run for them."""
    if np.array_equal(np.nan_to_num(reference), np.nan_to_num(test)):
        h, w = np.shape(reference)[:2]
        _atomic_png(path, np.zeros((h, w, 3), dtype=np.uint8))
        return 0.0
    err, mean = flip_hdr(reference, test)
    _atomic_png(path, np.rint(np.clip(err, 0.0, 1.0) * 255.0).astype(np.uint8))
    return mean


def sampling_maps(v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Observed and expected counts and the residual ``(obs − exp)/√exp`` of samples ``v``
    (N, 3) on the χ² check's equal-area (φ, cos θ) grid, each (PHI_BINS, Z_BINS): a uniform
    sampler's residuals are about standard normal; Mitsuba's sampler tests show the same."""
    from ..checks.sampling import PHI_BINS, Z_BINS, sphere_statistics

    observed = sphere_statistics(np.asarray(v, dtype=np.float64))["counts"].reshape(
        PHI_BINS, Z_BINS).astype(np.float64)
    expected = np.full_like(observed, observed.sum() / observed.size)
    return observed, expected, (observed - expected) / np.sqrt(expected)


#: Colour ramps of the sampling maps: counts from 0 (black) up; residuals from −5σ (blue)
#: through 0 (white) to +5σ (red).
_COUNT_RAMP = np.array([[0, 0, 0], [0.23, 0.06, 0.44], [0.74, 0.21, 0.33], [0.99, 0.65, 0.04],
                        [0.99, 1, 0.64]], dtype=np.float64)
_RESIDUAL_RAMP = np.array([[0.02, 0.19, 0.38], [0.57, 0.77, 0.87], [1, 1, 1],
                           [0.96, 0.65, 0.51], [0.4, 0.0, 0.12]], dtype=np.float64)
#: Residual of the ends of the residual ramp, in σ.
RESIDUAL_SPAN = 5.0
#: Display pixels per grid cell of the sampling maps (φ up, cos θ across).
MAP_SCALE = (4, 3)


def _ramp(t: np.ndarray, ramp: np.ndarray) -> np.ndarray:
    x = np.clip(np.nan_to_num(t), 0.0, 1.0) * (len(ramp) - 1)
    k = np.minimum(x.astype(int), len(ramp) - 2)
    frac = (x - k)[..., None]
    return ramp[k] * (1 - frac) + ramp[k + 1] * frac


def write_sampling_maps(folder: Path, v: np.ndarray) -> dict[str, Any]:
    """PNGs of :func:`sampling_maps` in ``folder``: ``sampling-observed.png``,
    ``sampling-expected.png`` (one count scale, 0 to twice the expected count or the
    largest count) and ``sampling-residual.png`` (±:data:`RESIDUAL_SPAN` σ), φ from −π at
    the bottom to π at the top, cos θ from −1 at the left to 1 at the right; plus their
    colour bars. Returns the count scale, the residual span and the fraction of cells
    beyond ±4σ (about 6e-5 for a uniform sampler)."""
    observed, expected, residual = sampling_maps(v)
    top = max(float(observed.max()), 2.0 * float(expected.max()))
    sy, sx = MAP_SCALE

    def save(name: str, rgb: np.ndarray) -> None:
        big = np.repeat(np.repeat(rgb[::-1], sy, axis=0), sx, axis=1)  # φ up
        _atomic_png(folder / name, np.rint(big * 255.0).astype(np.uint8))

    save("sampling-observed.png", _ramp(observed / top, _COUNT_RAMP))
    save("sampling-expected.png", _ramp(expected / top, _COUNT_RAMP))
    save("sampling-residual.png", _ramp((residual / RESIDUAL_SPAN + 1.0) / 2.0, _RESIDUAL_RAMP))
    line = np.linspace(0.0, 1.0, 240)
    for name, ramp in (("sampling-counts-bar.png", _COUNT_RAMP),
                       ("sampling-residual-bar.png", _RESIDUAL_RAMP)):
        _atomic_png(folder / name, np.rint(np.broadcast_to(_ramp(line, ramp), (10, 240, 3))
                                           * 255.0).astype(np.uint8))
    return {"top": top, "span": RESIDUAL_SPAN, "n": int(observed.sum()),
            "cells": observed.shape, "beyond_4_sigma": float(np.mean(np.abs(residual) > 4.0))}


def write_sampling_plot(path: Path, v: np.ndarray) -> None:
    """Histograms of ``cos θ`` and ``φ`` of unit vectors ``v`` (N, 3) against uniform, with
    the ±2σ binomial band of a uniform sampler. Raises ImportError without matplotlib."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    v = np.asarray(v, dtype=np.float64)
    w = v / np.linalg.norm(v, axis=1, keepdims=True)
    z, phi = w[:, 2], np.arctan2(w[:, 1], w[:, 0])
    bins = 50
    fig = Figure(figsize=(8.0, 2.8), layout="constrained")
    FigureCanvasAgg(fig)
    n = len(w)
    expected = n / bins
    band = 2.0 * np.sqrt(expected * (1 - 1 / bins))
    for ax, data, lo, hi, label in zip(fig.subplots(1, 2), (z, phi), (-1.0, -np.pi),
                                       (1.0, np.pi), ("cos θ", "φ (rad)"), strict=True):
        counts, edges = np.histogram(data, bins=bins, range=(lo, hi))
        ax.stairs(counts, edges, color="#1f5fa8", label="samples", baseline=None)
        ax.axhspan(expected - band, expected + band, color="#999999", alpha=0.3,
                   label="uniform ± 2σ")
        ax.axhline(expected, color="#333333", lw=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("count per bin")
        # zoomed on the band: a uniform sampler's bars stay inside it
        ax.set_ylim(min(counts.min(), expected - 4 * band) * 0.98,
                    max(counts.max(), expected + 4 * band) * 1.02)
    fig.axes[0].legend(loc="lower center", fontsize=8)
    fig.suptitle(f"sphere samples ({n} from seed 1) against the uniform density", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    write_atomic(path, buf.getvalue())
