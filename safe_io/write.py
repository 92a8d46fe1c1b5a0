"""Safe writing of outputs: a short temporary name beside the target, renamed over it
only when complete; several outputs renamed only once all are written; a target that
exists and is not a regular file (a symbolic link, a FIFO, a device, a socket) refused,
never replaced (``-o /dev/null`` run as root must not replace the device with a file).

Both packages write through here (reference_tracer.image, optics_checks.files), so an
interrupted command (Ctrl-C, SIGTERM raised as an exception) leaves every output either
as it was or complete, and no temporary file.
"""

from __future__ import annotations

import os
import signal
import stat
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from .signals import raise_if_terminated
from .text import one_line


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
        # The renames run with SIGINT and SIGTERM held back: a signal between two of them
        # would leave some outputs new and some old. It is delivered right after.
        held = {signal.SIGINT, signal.SIGTERM}
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        try:
            raise_if_terminated()  # a SIGTERM that a library swallowed still counts
            for i, (tmp, path) in enumerate(staged):
                _commit(tmp, path)
                staged[i] = ("", path)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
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
