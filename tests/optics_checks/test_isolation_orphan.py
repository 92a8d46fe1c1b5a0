"""A child whose parent dies without a word (SIGKILL: no handler runs) ends at EOF on its
channel instead of living on: it must not hold the parent's end of the pipe itself. It
did (the fork's copy), and under load an orphan kept a test's stderr pipe open for ever."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys

import psutil
import pytest


@pytest.mark.slow  # a real optics-checks run
def test_the_child_of_a_killed_run_ends(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "optics_checks", "run", "--impl", "reference", "--only",
         "reflection,sampling_deterministic"], cwd=tmp_path, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        for line in proc.stderr:  # the first check's line: the child is loaded and working
            if "[1/" in line:
                break
        children = psutil.Process(proc.pid).children()
        assert children, "no child process"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
        _, alive = psutil.wait_procs(children, timeout=60)
        assert not alive, alive
    finally:  # nothing outlives the test, whatever it found
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.stderr.close()
