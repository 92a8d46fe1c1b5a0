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

import os
import stat
import tempfile
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np
import png

#: Rows quantised and encoded at a time.
ROW_BLOCK = 64

#: zlib level of the PNGs written: 1 encodes a 640×480 16-bit image in 0.023 s instead
#: of 0.052 s (level 6, zlib's default) for a file 9 % larger; the pixels are the same.
PNG_COMPRESSION = 1


class OutputError(OSError):
    """An output path that cannot be written safely; the message is one line (an
    :class:`OSError`, so callers that report failed writes report this too)."""


def _kind(mode: int) -> str | None:
    """What a non-regular file is, for a message (None for a regular file)."""
    for test, name in ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a directory"),
                       (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def check_output(path: str | Path, option: str = "output") -> Path:
    """``path`` as a safe output: its directory exists and is writable, and it is
    either absent or a regular file (never followed through a symbolic link).

    Raises
    ------
    OutputError
        Naming ``option`` and the reason.
    """
    from .fields import one_line

    path = Path(path)
    shown = one_line(repr(str(path)), 200)
    parent = path.parent
    if not parent.is_dir():
        raise OutputError(f"{option}: directory {one_line(repr(str(parent)), 200)} "
                          "does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{option}: directory {one_line(repr(str(parent)), 200)} "
                          "is not writable")
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return path
    except OSError as e:
        raise OutputError(f"{option}: cannot use {shown}: {e.strerror}") from None
    kind = _kind(st.st_mode)
    if kind is not None:
        raise OutputError(f"{option}: {shown} is {kind}; refusing to replace it")
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _stage(path: Path, write: Callable, mode: str) -> str:
    """Write through ``write(file)`` to a new temporary file beside ``path``; its name.

    The name is short (``.XXXXXXXX.tmp``), so a target name of the longest legal length
    still works. The file gets the permissions of the file it replaces, or those an
    ordinary ``open`` would give (0666 less the umask).
    """
    fd, tmp = tempfile.mkstemp(prefix=".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as f:
            write(f)
        try:
            perms = stat.S_IMODE(os.stat(path).st_mode)
        except FileNotFoundError:
            perms = 0o666 & ~_umask()
        os.chmod(tmp, perms)
    except BaseException:
        _unlink(tmp)
        raise
    return tmp


def _unlink(tmp: str) -> None:
    try:
        os.unlink(tmp)
    except FileNotFoundError:
        pass


def _commit(tmp: str, path: Path) -> None:
    """Rename ``tmp`` over ``path`` after checking again that ``path`` is not a
    non-regular file (it may have been replaced since it was checked)."""
    try:
        kind = _kind(os.lstat(path).st_mode)
    except FileNotFoundError:
        kind = None
    if kind is not None:
        raise OutputError(f"{path}: is {kind}; refusing to replace it")
    os.replace(tmp, path)


def write_together(outputs: Sequence[tuple[str | Path, Callable, str]]) -> None:
    """Write several files so that either all are replaced or none is.

    ``outputs`` holds ``(path, write, mode)``: each is written to its temporary file
    first; only when every one is complete are they renamed over their targets. On any
    failure, or an interruption (Ctrl-C, SIGTERM raised as an exception), every
    temporary file is removed and no target is touched.
    """
    staged: list[tuple[str, Path]] = []
    try:
        for path, write, mode in outputs:
            path = check_output(path)
            staged.append((_stage(path, write, mode), path))
        for i, (tmp, path) in enumerate(staged):
            _commit(tmp, path)
            staged[i] = ("", path)
    except BaseException:
        for tmp, _ in staged:
            if tmp:
                _unlink(tmp)
        raise


def atomic_write(path: str | Path, write, mode: str = "wb") -> None:
    """Write ``path`` through ``write(file)`` on a temporary file in the same directory,
    then :func:`os.replace`: the target is either the old file or the complete new one.

    A target that exists and is not a regular file is refused (:class:`OutputError`).
    """
    write_together([(path, write, mode)])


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
