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


def flip_available() -> bool:
    """True when ``flip_evaluator`` imports."""
    try:
        import flip_evaluator  # noqa: F401
    except ImportError:
        return False
    return True


def flip_hdr(reference: np.ndarray, test: np.ndarray) -> tuple[np.ndarray, float]:
    """FLIP in HDR mode with pinned exposures: magma error map (H, W, 3) and mean error."""
    import flip_evaluator as flip

    ref = np.ascontiguousarray(np.clip(np.nan_to_num(reference), 0.0, None), dtype=np.float32)
    tst = np.ascontiguousarray(np.clip(np.nan_to_num(test), 0.0, None), dtype=np.float32)
    err, mean, _ = flip.evaluate(ref, tst, "HDR", parameters=dict(FLIP_HDR_PARAMETERS))
    return np.asarray(err), float(mean)


def write_flip(path: Path, reference: np.ndarray, test: np.ndarray) -> float:
    """Save FLIP's magma error map; return its mean."""
    err, mean = flip_hdr(reference, test)
    _atomic_png(path, np.rint(np.clip(err, 0.0, 1.0) * 255.0).astype(np.uint8))
    return mean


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
