"""What a terminal gives a command it starts, for tests that send it real signals."""

from __future__ import annotations

import signal


def terminal_sigint() -> None:
    """``preexec_fn`` of a child that must see Ctrl-C: SIGINT at its default and unblocked.

    A process started with SIGINT ignored keeps ignoring it (POSIX, and Python keeps it
    so): a shell starting a job in the background without job control (CI runners may)
    leaves it ignored, and the test process passes that on. A campaign started so ran to
    its end with status 0 under a Ctrl-C test.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
