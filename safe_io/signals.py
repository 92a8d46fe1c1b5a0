"""SIGTERM unwinds like Ctrl-C, so every command leaves all its outputs or none.

Outputs are staged to temporary files and renamed only when complete
(:mod:`safe_io.write`); that clean-up runs in ``except BaseException`` blocks, which a
signal's default action (death) would skip. Inside :func:`sigterm_raises`, SIGTERM raises
:class:`Terminated` in the main thread instead, and the clean-up runs.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator


class Terminated(BaseException):
    """SIGTERM received (a :class:`BaseException`, like :class:`KeyboardInterrupt`)."""


def _raise(signum, frame):
    raise Terminated()


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` (main thread only; elsewhere
    the handler is left alone); the previous handler is restored after."""
    try:
        previous = signal.signal(signal.SIGTERM, _raise)
    except ValueError:  # not the main thread
        previous = None
    try:
        yield
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
