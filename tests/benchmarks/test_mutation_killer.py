"""A killer that runs out of time is ended with everything it started: its per-check
children must not outlive it (three did in the fourth round, at 100 % of a core)."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation  # noqa: E402


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.slow  # waits out a killer's timeout
def test_a_timed_out_killer_leaves_no_child_running(tmp_path):
    pid_file = tmp_path / "grandchild.pid"
    # the killer starts a child that would run for a minute, then waits on it
    script = tmp_path / "killer.py"
    script.write_text(
        "import subprocess, sys\n"
        "c = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
        f"open({str(pid_file)!r}, 'w').write(str(c.pid))\n"
        "c.wait()\n", encoding="utf-8")
    status, seconds, failing = mutation.run_killer(tmp_path, 2.0, [str(script)])
    assert (status, failing) == ("timeout", [])
    grandchild = int(pid_file.read_text())
    deadline = time.monotonic() + 10
    while _alive(grandchild) and time.monotonic() < deadline:
        time.sleep(0.05)  # reaped by init once killed; poll rather than assume
    assert not _alive(grandchild), "the killer's child outlived the timeout"


def test_a_killer_that_ends_in_time_is_judged_by_its_output(tmp_path):
    script = tmp_path / "killer.py"
    script.write_text("print('reflection_angle FAILED worst 2.0 x bound')\n"
                      "raise SystemExit(1)\n", encoding="utf-8")
    status, _, failing = mutation.run_killer(tmp_path, 60.0, [str(script)])
    assert (status, failing) == ("killed", ["reflection_angle"])
    script.write_text("print('reflection_angle passed')\n", encoding="utf-8")
    assert mutation.run_killer(tmp_path, 60.0, [str(script)])[0] == "survived"
