"""Image output: 16-bit linear PNG (exact), 8-bit sRGB preview, 16-bit PNG reading, and
safe writing of output files.

Quantisation is POV-Ray's (docs/povray-semantics.md §2): each channel clipped to [0, 1]
on its own, then ``floor(x·65535 + ½)``. pypng is used because Pillow reads 16-bit RGB
as 8-bit; images are encoded a block of rows at a time, so encoding needs memory for a
block, not for a second copy of the image.

Every output goes to a short temporary name in the target's directory and is renamed
over the target only when complete (:func:`atomic_write`); :func:`write_together`
renames several outputs only once all of them are written, so a failure leaves none.
A target that exists and is not a regular file (a symbolic link, a FIFO, a device, a
socket) is refused, never replaced: ``-o /dev/null`` run as root must not replace the
device with a file.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import png

#: Rows quantised and encoded at a time.
ROW_BLOCK = 64

#: zlib level of the PNGs written: 1 encodes a 640×480 16-bit image in 0.023 s instead
#: of 0.052 s (level 6, zlib's default) for a file 9 % larger; the pixels are the same.
PNG_COMPRESSION = 1


from safe_io.write import (  # noqa: E402, F401  (the writing layer, re-exported)
    OutputError,
    atomic_write,
    check_output,
    write_together,
)


def quantize(img: np.ndarray, bits: int = 16) -> np.ndarray:
    """Linear floats (H, W, 3) to unsigned integers of ``bits`` bits (clip, round half up)."""
    top = (1 << bits) - 1
    q = np.floor(np.clip(img, 0.0, 1.0) * top + 0.5)
    return q.astype(np.uint16 if bits > 8 else np.uint8)


def srgb_encode(img: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB transfer function of linear values clipped to [0, 1]."""
    x = np.clip(img, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def _packed_rows(img: np.ndarray, encode: Callable[[np.ndarray], np.ndarray]) -> Iterator:
    """Scanlines of ``encode(img)`` as big-endian bytes, a block of rows at a time
    (pypng's ``write_packed`` input: it adds the filter byte and compresses)."""
    for a in range(0, img.shape[0], ROW_BLOCK):
        block = encode(img[a : a + ROW_BLOCK])
        data = block.astype(block.dtype.newbyteorder(">"), copy=False)
        yield from (row.tobytes() for row in data.reshape(-1, img.shape[1] * 3))


def png16_writer(img: np.ndarray) -> Callable:
    """``write(file)`` encoding a linear image (H, W, 3) as a 16-bit RGB PNG, gAMA 1.0."""
    h, w, _ = img.shape
    writer = png.Writer(w, h, bitdepth=16, greyscale=False, gamma=1.0,
                        compression=PNG_COMPRESSION)
    return lambda f: writer.write_packed(f, _packed_rows(img, lambda b: quantize(b, 16)))


def png8_writer(img: np.ndarray, encode: Callable[[np.ndarray], np.ndarray] | None = None
                ) -> Callable:
    """``write(file)`` encoding ``encode(img)`` (default: the values as they are, in [0, 1])
    as an 8-bit RGB PNG, a block of rows at a time."""
    h, w, _ = img.shape
    writer = png.Writer(w, h, bitdepth=8, greyscale=False, compression=PNG_COMPRESSION)
    enc = encode or (lambda b: b)
    return lambda f: writer.write_packed(f, _packed_rows(img, lambda b: quantize(enc(b), 8)))


def png8_srgb_writer(img: np.ndarray) -> Callable:
    """``write(file)`` encoding an 8-bit sRGB preview PNG of a linear image."""
    return png8_writer(img, srgb_encode)


def write_png8(path: str | Path, img: np.ndarray) -> None:
    """Write display values in [0, 1] (H, W, 3) as an 8-bit PNG, with no transfer curve."""
    atomic_write(Path(path), png8_writer(img))


def write_png16(path: str | Path, img: np.ndarray) -> None:
    """Write a linear image (H, W, 3) as a 16-bit RGB PNG with gAMA 1.0."""
    atomic_write(Path(path), png16_writer(img))


def write_png8_srgb(path: str | Path, img: np.ndarray) -> None:
    """Write an 8-bit sRGB-encoded preview PNG."""
    atomic_write(Path(path), png8_srgb_writer(img))


def read_png(path: str | Path) -> np.ndarray:
    """Read an 8- or 16-bit RGB(A) PNG as linear floats (H, W, 3) in [0, 1] (no decoding),
    under the reading standard (:func:`safe_io.images.read_png`: a regular file, size and
    pixel caps, one-line :class:`safe_io.ReadError`)."""
    from safe_io.images import read_png as read

    return read(path)
