"""Files the checks write or read: atomic replacement, and PNG images through pypng.

The checks' one helper for image files (failure artefacts, lab plots, POV-Ray's output):
it depends on nothing of the code under test. Every write goes to a temporary file in the
target directory and is then renamed over the target (:func:`os.replace`), so a failed or
interrupted write leaves either the old file or the complete new one, never a partial one.
PNGs use pypng, which (unlike Pillow) keeps the low byte of 16-bit RGB.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import png

from safe_io.write import OutputError, atomic_write, write_together  # noqa: E402, F401
from safe_io.write import check_output as check_target  # noqa: E402, F401


def write_png(path: str | Path, rgb: np.ndarray) -> None:
    """Write integer RGB ``rgb`` (H, W, 3), uint8 or uint16, as an 8- or 16-bit PNG.

    A 16-bit image is tagged linear (gAMA 1.0); an 8-bit one carries no gamma chunk.
    """
    a = np.asarray(rgb)
    if a.ndim != 3 or a.shape[2] != 3 or a.dtype not in (np.uint8, np.uint16):
        raise ValueError(f"expected uint8 or uint16 of shape (H, W, 3), got {a.dtype} {a.shape}")
    bits = 8 * a.dtype.itemsize
    writer = png.Writer(a.shape[1], a.shape[0], bitdepth=bits, greyscale=False,
                        gamma=1.0 if bits == 16 else None)
    atomic_write(path, lambda f: writer.write_array(f, a.reshape(-1)))


def to_integers(linear: np.ndarray, bits: int) -> np.ndarray:
    """Linear values clipped to [0, 1] per channel and rounded to ``bits``-bit integers.

    The rounding is POV-Ray's output rule, ``floor(x·(2^bits − 1) + ½)``
    (docs/povray-semantics.md §2).
    """
    top = (1 << bits) - 1
    q = np.floor(np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0) * top + 0.5)
    return q.astype(np.uint8 if bits == 8 else np.uint16)


def srgb(linear: np.ndarray) -> np.ndarray:
    """The sRGB transfer curve (IEC 61966-2-1) of linear values clipped to [0, 1]."""
    x = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, x * 12.92, 1.055 * x ** (1.0 / 2.4) - 0.055)


def write_linear_png16(path: str | Path, linear: np.ndarray) -> None:
    """A linear float image (H, W, 3) as a 16-bit linear PNG (exact to 1/65535)."""
    write_png(path, to_integers(linear, 16))


def write_preview_png8(path: str | Path, linear: np.ndarray) -> None:
    """A linear float image (H, W, 3) as an 8-bit sRGB-encoded PNG for viewing."""
    write_png(path, to_integers(srgb(linear), 8))


def read_png(path: str | Path) -> np.ndarray:
    """Read an 8- or 16-bit RGB(A) PNG as linear floats (H, W, 3) in [0, 1] (no decoding),
    under the reading standard (:func:`safe_io.images.read_png`: a regular file, size and
    pixel caps, one-line :class:`safe_io.ReadError`)."""
    from safe_io.images import read_png as read

    return read(path)
