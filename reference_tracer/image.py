"""Image output: 16-bit linear PNG (exact), 8-bit sRGB preview, and 16-bit PNG reading.

Quantisation is POV-Ray's (docs/povray-semantics.md §2): each channel clipped to [0, 1] on its own,
then ``floor(x·65535 + ½)``. pypng is used because Pillow reads 16-bit RGB as 8-bit.
Files are written to a temporary name and renamed, so a failed write never leaves a
partial image behind.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import png


def quantize(img: np.ndarray, bits: int = 16) -> np.ndarray:
    """Linear floats (H, W, 3) to unsigned integers of ``bits`` bits (clip, round half up)."""
    top = (1 << bits) - 1
    q = np.floor(np.clip(img, 0.0, 1.0) * top + 0.5)
    return q.astype(np.uint16 if bits > 8 else np.uint8)


def srgb_encode(img: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB transfer function of linear values clipped to [0, 1]."""
    x = np.clip(img, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: str | Path, write, mode: str = "wb") -> None:
    """Write ``path`` through ``write(file)`` on a temporary file in the same directory,
    then :func:`os.replace`: the target is either the old file or the complete new one.

    The file gets the permissions an ordinary ``open`` would give (0666 less the umask),
    not the private 0600 of the temporary file.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as f:
            write(f)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_png16(path: str | Path, img: np.ndarray) -> None:
    """Write a linear image (H, W, 3) as a 16-bit RGB PNG with gAMA 1.0."""
    q = quantize(img, 16)
    h, w, _ = q.shape
    writer = png.Writer(w, h, bitdepth=16, greyscale=False, gamma=1.0)
    atomic_write(Path(path), lambda f: writer.write_array(f, q.reshape(-1)))


def write_png8_srgb(path: str | Path, img: np.ndarray) -> None:
    """Write an 8-bit sRGB-encoded preview PNG."""
    q = quantize(srgb_encode(img), 8)
    h, w, _ = q.shape
    writer = png.Writer(w, h, bitdepth=8, greyscale=False)
    atomic_write(Path(path), lambda f: writer.write_array(f, q.reshape(-1)))


def read_png(path: str | Path) -> np.ndarray:
    """Read an 8- or 16-bit RGB(A) PNG as linear floats (H, W, 3) in [0, 1] (no decoding)."""
    with open(path, "rb") as f:
        width, height, rows, info = png.Reader(file=f).asDirect()
        a = np.vstack([np.asarray(r, dtype=np.float64) for r in rows])
    planes = info["planes"]
    a = a.reshape(height, width, planes)
    if planes in (1, 2):
        a = np.repeat(a[:, :, :1], 3, axis=2)
    top = float((1 << info["bitdepth"]) - 1)
    return a[:, :, :3] / top
