"""All outputs of a command or none: staged beside their targets, renamed into place together.

``optics-checks run --json F --junit G --report D`` writes each output to a hidden
sibling of its target (same directory, so a rename is atomic). :meth:`Outputs.commit`
renames them all with SIGINT and SIGTERM blocked, so a signal either arrives before
(and :meth:`Outputs.discard` removes every staged file: no output) or after (every
output is in place); a signal that arrives during the commit is delivered right after
it. A report folder that exists already keeps its other files: the staged entries
replace theirs one by one, ``index.html`` last.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import signal
import tempfile
from collections.abc import Iterator
from pathlib import Path

#: Signals held back while the outputs are renamed into place.
HELD = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Block :data:`HELD` for the length of the block (delivered when it ends)."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class Outputs:
    """Outputs staged for one command (see the module)."""

    def __init__(self) -> None:
        self.staged: list[tuple[Path, Path]] = []  # (staged, final)

    def file(self, final: str | Path) -> Path:
        """A staged path for the file ``final``."""
        final = Path(final)
        tmp = final.parent / f".{final.name}.{secrets.token_hex(4)}.partial"
        self.staged.append((tmp, final))
        return tmp

    def folder(self, final: str | Path) -> Path:
        """A staged (created, empty) folder for the folder ``final``."""
        final = Path(final)
        tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".partial",
                                    dir=final.parent))
        umask = os.umask(0)
        os.umask(umask)
        tmp.chmod(0o777 & ~umask)  # a folder as mkdir would make it, not mkdtemp's 0700
        self.staged.append((tmp, final))
        return tmp

    def commit(self) -> None:
        """Rename every staged output into place, signals held."""
        trash: list[Path] = []
        with signals_held():
            for tmp, final in self.staged:
                if tmp.is_dir() and final.is_dir():
                    trash += _merge(tmp, final)
                else:
                    os.replace(tmp, final)
            self.staged = []
        for t in trash:
            shutil.rmtree(t, ignore_errors=True)

    def discard(self) -> None:
        """Remove every staged output (nothing reaches its target)."""
        with signals_held():
            for tmp, _ in self.staged:
                if tmp.is_dir():
                    shutil.rmtree(tmp, ignore_errors=True)
                else:
                    with contextlib.suppress(FileNotFoundError):
                        tmp.unlink()
            self.staged = []


def _merge(tmp: Path, final: Path) -> list[Path]:
    """Move the entries of ``tmp`` into the existing folder ``final`` (``index.html``
    last); return the replaced sub-folders, to delete."""
    trash = []
    entries = sorted(tmp.iterdir(), key=lambda p: p.name == "index.html")
    for entry in entries:
        target = final / entry.name
        if target.is_dir() and not target.is_symlink():
            old = final / f".{entry.name}.{secrets.token_hex(4)}.old"
            os.replace(target, old)
            trash.append(old)
        os.replace(entry, target)
    tmp.rmdir()
    return trash
