"""No output is an input, and no two outputs are one file.

:func:`refuse_clashes` compares files by identity, not by spelling: an existing file by
its device and inode (``os.stat`` follows symbolic links, and hard links share an inode,
as :func:`os.path.samefile` compares them), a file not yet created by its real directory
(symbolic links resolved) and its name. Every command calls it once with all its inputs
and outputs before it does any work.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from .text import show

Named = tuple[str, "str | Path | None"]


class PathClash(ValueError):
    """An output that is an input or another output (one-line message)."""


def identity(path: str | Path) -> tuple:
    """What makes two paths the same file: ``(device, inode)`` when it exists, else
    ``(real directory, name)``."""
    try:
        st = os.stat(path)
        return ("inode", st.st_dev, st.st_ino)
    except (OSError, ValueError):
        p = Path(path)
        return ("path", os.path.realpath(p.parent if str(p.parent) else "."), p.name)


def refuse_clashes(inputs: Iterable[Named], outputs: Iterable[Named],
                   error: type[Exception] = PathClash) -> None:
    """Raise ``error`` naming the first output that is one of the inputs or an earlier
    output.

    Parameters
    ----------
    inputs, outputs : iterables of (name, path)
        ``name`` says where the path came from (``"--output"``, ``"the scene"``); a path
        of None is skipped.
    error : type
        The exception class raised (one line).
    """
    seen: dict[tuple, tuple[str, bool]] = {}
    for name, path in inputs:
        if path is not None:
            seen.setdefault(identity(path), (name, True))
    for name, path in outputs:
        if path is None:
            continue
        key = identity(path)
        if key in seen:
            other, is_input = seen[key]
            shown = show(str(path), 200)
            if is_input:
                raise error(f"{name} {shown} is the input {other}; refusing to overwrite "
                            "an input")
            raise error(f"{name} and {other} name the same file {shown}")
        seen[key] = (name, False)
