"""SIGTERM unwinds like Ctrl-C, so every command leaves all its outputs or none.

Outputs are staged to temporary files and renamed only when complete
(:mod:`safe_io.write`); that clean-up runs in ``except BaseException`` blocks, which a
signal's default action (death) would skip. Inside :func:`sigterm_raises`, SIGTERM raises
:class:`Terminated` in the main thread instead, and the clean-up runs.

A library may swallow that exception (a bare ``except:``, or C code such as numpy's
``import_array`` that turns any error of an extension's initialisation into an
:class:`ImportError`). So the handler also records that SIGTERM arrived, and
:func:`raise_if_terminated` raises it again where outputs are committed: once SIGTERM
has arrived, no output is replaced and the command does not report success.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator


class Terminated(BaseException):
    """SIGTERM received (a :class:`BaseException`, like :class:`KeyboardInterrupt`)."""


#: Set by the handler when SIGTERM arrives inside :func:`sigterm_raises`, cleared when a
#: block starts and when it ends; a signal handler can only leave its mark in process state.
_arrived = False


def _raise(signum, frame):
    global _arrived
    _arrived = True
    raise Terminated()


def raise_if_terminated() -> None:
    """Raise :class:`Terminated` if SIGTERM arrived inside the current
    :func:`sigterm_raises` block, whatever became of the exception it raised."""
    if _arrived:
        raise Terminated()


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` (main thread only; elsewhere
    the handler is left alone); the previous handler is restored after. A SIGTERM whose
    exception something swallowed is raised again when the block ends."""
    global _arrived
    _arrived = False
    try:
        previous = signal.signal(signal.SIGTERM, _raise)
    except ValueError:  # not the main thread
        previous = None
    try:
        yield
        raise_if_terminated()
    except Terminated:
        raise
    except BaseException as e:  # whatever a swallowed SIGTERM turned into
        if _arrived:
            raise Terminated() from e
        raise
    finally:
        _arrived = False
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
