"""Real SIGINT and SIGTERM during a lab command leave all its outputs or none
(docs/hostile-input.md): the plot and the JSON file are staged and renamed together, and
the signal unwinds through the clean-up. Sent at several moments of the run, from the
reading of the CSV to the writing of the outputs."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from terminal import terminal_sigint

from .test_cli_hostile import _wait_for_sigterm_handler

ROWS = 60_000


@pytest.fixture(scope="module")
def big_csv(tmp_path_factory) -> bytes:
    lines = ["critical_deg,critical_err_deg"]
    lines += [f"{41.0 + (k % 97) / 50:.3f},0.5" for k in range(ROWS)]
    return ("\n".join(lines) + "\n").encode()


@pytest.mark.parametrize("sig,code,word", [(signal.SIGINT, 130, "interrupted"),
                                          (signal.SIGTERM, 143, "terminated")])
@pytest.mark.parametrize("delay", [0.5, 2.0, 4.0, 6.0])
@pytest.mark.slow
def test_lab_outputs_are_all_or_none(tmp_path, big_csv, sig, code, word, delay):
    (tmp_path / "big.csv").write_bytes(big_csv)
    (tmp_path / "p.png").write_bytes(b"old plot")
    (tmp_path / "j.json").write_bytes(b"old json")
    exe = Path(sys.executable).with_name("optics-checks")
    p = subprocess.Popen([str(exe), "lab", "critical", "big.csv", "--plot", "p.png",
                          "--json-file", "j.json"], cwd=tmp_path, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True,
                         preexec_fn=terminal_sigint)
    try:
        _wait_for_sigterm_handler(p.pid)
        time.sleep(delay)
        if p.poll() is None:
            os.killpg(p.pid, sig)
        out, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
    names = sorted(os.listdir(tmp_path))
    assert names == ["big.csv", "j.json", "p.png"], names  # no temporary file left
    old = [(tmp_path / n).read_bytes().startswith(b"old") for n in ("p.png", "j.json")]
    if p.returncode == 0:  # finished before the signal: both new
        assert old == [False, False]
    else:
        assert p.returncode == code, err
        assert err.startswith(f"optics-checks lab critical: {word}") and err.count("\n") == 1
        assert old[0] == old[1]  # both replaced or neither (a signal held past the renames)
