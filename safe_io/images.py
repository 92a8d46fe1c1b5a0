"""PNG images under the reading standard: a regular file, a size cap, a pixel cap
checked from the header before any row is decoded (a small file can declare a huge
image), and every decoder error as one line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import png

from .read import ReadError, read_bytes
from .text import one_line, show

#: Largest PNG file read, and most pixels decoded (the tracer's own image limit).
MAX_PNG_BYTES = 256 << 20
MAX_PNG_PIXELS = 1 << 24


def read_png(path: str | Path, what: str | None = None, *, max_bytes: int = MAX_PNG_BYTES,
             max_pixels: int = MAX_PNG_PIXELS, error: type[Exception] = ReadError
             ) -> np.ndarray:
    """An 8- or 16-bit PNG as floats (H, W, 3) in [0, 1], values as stored (no decoding
    of a transfer curve); grey is repeated to three channels, alpha dropped."""
    what = what or f"image {show(str(path), 200)}"
    data = read_bytes(path, what, max_bytes=max_bytes, error=error)
    try:
        width, height, rows, info = png.Reader(bytes=data).asDirect()
        if width * height > max_pixels:
            raise error(one_line(f"{what}: {width}x{height} pixels, over the limit of "
                                 f"{max_pixels:,}"))
        a = np.vstack([np.asarray(r, dtype=np.float64) for r in rows])
        a = a.reshape(height, width, info["planes"])
    except error:
        raise
    except Exception as e:  # pypng's FormatError family, zlib errors, truncations
        raise error(one_line(f"{what}: not a readable PNG ({type(e).__name__}: {e})")) \
            from None
    if info["planes"] < 3:  # grey or grey + alpha
        a = np.repeat(a[:, :, :1], 3, axis=2)
    return a[:, :, :3] / float((1 << info["bitdepth"]) - 1)
