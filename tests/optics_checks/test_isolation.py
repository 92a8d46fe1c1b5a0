"""``optics-checks run`` keeps the verdict whatever the implementation does to its process.

Each hostile implementation is a small module in a temporary directory, run by a real
``optics-checks`` process. It misbehaves on its first call only (a marker file), so the
test also sees that the run goes on, in a fresh child, and that the next check passes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import pytest

pytestmark = pytest.mark.slow  # each test is a real optics-checks process (7 of them hostile)

CHECKS = "reflection_angle,reflection_unit"

TEMPLATE = textwrap.dedent("""
    import os, signal, sys, time
    import numpy as np
    MARK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "struck")

    def reflect(d, n):
        if not os.path.exists(MARK):
            open(MARK, "w").close()
    {action}
        d, n = np.asarray(d), np.asarray(n)
        return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n
""")

HOSTILE = {
    "exit0": ("os._exit(0)", "it exited with status 0"),
    "exit3": ("os._exit(3)", "it exited with status 3"),
    "exit137": ("os._exit(137)", "it exited with status 137"),
    "segfault": ("os.kill(os.getpid(), signal.SIGSEGV)", "killed by SIGSEGV"),
    "sigkill": ("os.kill(os.getpid(), signal.SIGKILL)", "killed by SIGKILL"),
    # blocks and ignores every signal a timeout could use, then never returns
    "hang": ("signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM, signal.SIGTERM, "
             "signal.SIGINT})\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\n"
             "while True: time.sleep(0.05)", "timed out after 10 s"),
    # closes every descriptor, the result channel included, and returns normally
    "close_all": ("os.closerange(0, 65536)", "ended the check's process"),
}


def _write(tmp_path, name: str, action: str) -> None:
    body = TEMPLATE.format(action=textwrap.indent(action, "        "))
    (tmp_path / f"{name}.py").write_text(body, encoding="utf-8")


def _run(tmp_path, *args: str, timeout: float = 240) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    return subprocess.run([sys.executable, "-m", "optics_checks", "run", *args], cwd=tmp_path,
                          capture_output=True, text=True, env=env, timeout=timeout, check=False)


@pytest.mark.parametrize("kind", sorted(HOSTILE))
@pytest.mark.slow
def test_a_hostile_implementation_ends_one_check_as_an_error_and_the_run_goes_on(tmp_path,
                                                                                kind):
    action, reason = HOSTILE[kind]
    _write(tmp_path, f"hostile_{kind}", action)
    # a run that never ends raises TimeoutExpired (_run's 240 s); that the hang was cut
    # off by the check's own timeout is asserted by its reason below, not by wall time
    proc = _run(tmp_path, "--impl", f"hostile_{kind}", "--only", CHECKS, "--timeout",
                "10" if kind == "hang" else "120", "--json", "out.json")
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    assert "1 passed, 0 failed, 1 errors" in proc.stdout  # the table is the parent's
    rec = json.loads((tmp_path / "out.json").read_text())
    first, second = rec["results"]
    assert first["name"] == "reflection_angle" and first["status"] == "error"
    assert reason in first["message"], first["message"]
    assert second["status"] == "passed"  # in a fresh child
    assert rec["ok"] is False


@pytest.mark.slow
def test_an_implementation_that_closes_its_streams_does_not_end_the_verdict(tmp_path):
    _write(tmp_path, "closes_streams", "sys.stdout.close(); sys.stderr.close()\n"
                                       "os.close(1); os.close(2)")
    proc = _run(tmp_path, "--impl", "closes_streams", "--only", CHECKS, "--json", "out.json")
    assert proc.returncode == 0, (proc.stdout, proc.stderr)
    assert "2 passed, 0 failed, 0 errors" in proc.stdout
    assert json.loads((tmp_path / "out.json").read_text())["ok"] is True


def test_what_the_implementation_prints_stays_out_of_the_table(tmp_path):
    _write(tmp_path, "chatty", "print('NOISE FROM THE IMPLEMENTATION')")
    proc = _run(tmp_path, "--impl", "chatty", "--only", CHECKS)
    assert proc.returncode == 0
    assert "NOISE" not in proc.stdout and "NOISE FROM THE IMPLEMENTATION" in proc.stderr


@pytest.mark.parametrize("action", ["os._exit(0)", "os._exit(3)",
                                    "os.kill(os.getpid(), signal.SIGSEGV)"])
def test_an_implementation_that_ends_its_import_is_a_bad_impl(tmp_path, action):
    (tmp_path / "dies_on_import.py").write_text(f"import os, signal\n{action}\n")
    proc = _run(tmp_path, "--impl", "dies_on_import", "--only", CHECKS, "--json", "out.json")
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("optics-checks: error: bad --impl")
    assert "ended its process while it was imported" in lines[0]
    assert not (tmp_path / "out.json").exists() and not list(tmp_path.glob(".out.json*"))


def test_progress_reproduce_and_plain_counterexamples(tmp_path):
    """One line per check on stderr as it finishes, the reproduce command and a counterexample
    that is a Python literal for every failure."""
    proc = _run(tmp_path, "--impl", "optics_checks.controls:SchlickFresnel", "--only",
                "fresnel_golden,reflection_unit")
    assert proc.returncode == 1
    progress = [line for line in proc.stderr.splitlines() if line.startswith("[")]
    assert [p.split()[1:3] for p in progress] == [["passed", "reflection_unit"],
                                                 ["failed", "fresnel_golden"]]
    assert progress[0].startswith("[1/2]") and progress[1].startswith("[2/2]")
    assert ("    reproduce: optics-checks run --impl optics_checks.controls:SchlickFresnel "
            "--only fresnel_golden") in proc.stdout
    (cex,) = [line for line in proc.stdout.splitlines() if "counterexample:" in line]
    assert "np." not in cex
    literal = eval(cex.split("counterexample: ", 1)[1], {"__builtins__": {"float": float}})
    assert isinstance(literal, dict) and literal
    assert proc.stdout.rstrip().splitlines()[-1].startswith("wall time ")


def test_seeds_reach_the_statistical_checks_and_bad_seeds_are_refused(tmp_path):
    proc = _run(tmp_path, "--impl", "reference", "--only", "sampling_chi2", "--seeds",
                "11,12,13,14", "--json", "out.json")
    assert proc.returncode == 0, proc.stdout
    (r,) = json.loads((tmp_path / "out.json").read_text())["results"]
    assert r["counterexample"]["seed"] in (11, 12, 13, 14)
    assert r["reproduce"].endswith("--only sampling_chi2 --seeds 11,12,13,14")
    for bad in ("1,2,3", "1,two,3,4"):
        proc = _run(tmp_path, "--impl", "reference", "--only", "sampling", "--seeds", bad)
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
        assert proc.stderr.startswith("optics-checks: error: --seeds")


@pytest.mark.parametrize("only", ["", ",", " , "])
def test_an_empty_selection_fails(tmp_path, only):
    proc = _run(tmp_path, "--impl", "reference", "--only", only, "--json", "out.json")
    assert proc.returncode == 2, proc.stdout
    assert proc.stderr.count("\n") == 1 and "names no check or group" in proc.stderr
    assert not (tmp_path / "out.json").exists()


def test_only_a_group_runs_exactly_that_group(tmp_path):
    proc = _run(tmp_path, "--impl", "reference", "--only", "energy", "--json", "out.json")
    assert proc.returncode == 0
    rec = json.loads((tmp_path / "out.json").read_text())
    assert {r["group"] for r in rec["results"]} == {"energy"}
    assert not [r for r in rec["results"] if r["name"].startswith("render")]


# --- signals: all outputs or none ---------------------------------------------------------

OUTPUTS = ("run.json", "junit.xml", "report/index.html")


def _outputs(tmp_path) -> list[bool]:
    return [(tmp_path / name).exists() for name in OUTPUTS]


def _signalled_run(tmp_path, sig: int, when: str | float, group: bool) -> int:
    """Start a run with every output; send ``sig`` when stderr shows ``when`` (or after
    ``when`` seconds); return its exit status once it ended."""
    import psutil

    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "optics_checks", "run", "--impl", "reference", "--only",
         "reflection,sampling_deterministic", "--json", "run.json", "--junit", "junit.xml",
         "--report", "report"], cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True, start_new_session=True)
    children: list = []
    if isinstance(when, str):
        for line in proc.stderr:
            children = children or psutil.Process(proc.pid).children()
            if when in line:
                break
    else:
        time.sleep(when)
        children = psutil.Process(proc.pid).children() if proc.poll() is None else []
    if proc.poll() is None:
        os.killpg(proc.pid, sig) if group else proc.send_signal(sig)
    proc.stderr.read()
    proc.stderr.close()
    code = proc.wait(timeout=120)
    for c in children:  # the child that ran the checks did not outlive the run
        assert not c.is_running() or c.status() == psutil.STATUS_ZOMBIE, c
    return code


@pytest.mark.parametrize(("sig", "when", "group"), [
    (15, "[1/", False),                # during the checks
    (15, "report: writing", False),    # at the start of the report
    (2, "report: writing", True),      # Ctrl-C (the whole process group) in the report
    (15, "report: written", False),    # while the JSON and JUnit files are written
    (2, "report: written", True),
    (15, 1.0, False),                  # while the checks are imported
])
def test_a_signal_leaves_all_outputs_or_none(tmp_path, sig, when, group):
    code = _signalled_run(tmp_path, sig, when, group)
    present = _outputs(tmp_path)
    assert present in ([True] * 3, [False] * 3), (code, present)
    if present[0]:
        assert json.loads((tmp_path / "run.json").read_text())["results"]
    else:
        assert code in (130 if sig == 2 else 143, -sig)  # -sig: before main() ran
        assert not (tmp_path / "report").exists()
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging


def test_an_existing_report_folder_keeps_its_other_files(tmp_path):
    (tmp_path / "report").mkdir()
    (tmp_path / "report" / "notes.txt").write_text("mine")
    (tmp_path / "report" / "img").mkdir()
    (tmp_path / "report" / "img" / "stale.png").write_text("old")
    proc = _run(tmp_path, "--impl", "reference", "--only", "reflection_unit", "--report",
                "report")
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "report" / "notes.txt").read_text() == "mine"
    assert (tmp_path / "report" / "index.html").is_file()
    assert not (tmp_path / "report" / "img" / "stale.png").exists()  # img/ is the report's
    assert not [p.name for p in (tmp_path / "report").iterdir() if p.name.startswith(".")]


def test_a_new_report_folder_has_the_usual_permissions(tmp_path):
    umask = os.umask(0o022)
    os.umask(umask)
    proc = _run(tmp_path, "--impl", "reference", "--only", "reflection_unit", "--report", "r")
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "r").stat().st_mode & 0o777 == 0o777 & ~umask  # not mkdtemp's 0700


def test_the_wall_time_covers_the_whole_command_report_included(tmp_path):
    import re

    start = time.monotonic()
    proc = _run(tmp_path, "--impl", "reference", "--only", "reflection_unit,render_light_total",
                "--report", "rep", "--json", "run.json")
    elapsed = time.monotonic() - start
    assert proc.returncode == 0, proc.stderr
    assert "report: writing rep" in proc.stderr and "report: written in" in proc.stderr
    wall, checks, report = map(float, re.search(
        r"wall time ([\d.]+) s \(checks ([\d.]+) s, report ([\d.]+) s\)", proc.stdout).groups())
    rec = json.loads((tmp_path / "run.json").read_text())
    assert rec["report_seconds"] == pytest.approx(report, abs=0.01)
    assert rec["check_seconds"] == pytest.approx(checks, abs=0.01)
    half = 0.005  # the printed seconds are rounded to 2 decimals; the JSON's are not
    assert checks + report - 2 * half <= rec["seconds"] <= wall + half
    assert wall - half <= elapsed
    assert wall > 0.5 * elapsed  # from the process's start, not from the first check


def test_an_implementation_may_start_processes_of_its_own(tmp_path):
    """The child is not a daemon: a renderer with a process pool works as it does alone."""
    (tmp_path / "pooled.py").write_text(textwrap.dedent("""
        import multiprocessing
        import numpy as np

        def _one(args):
            d, n = args
            return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n

        def reflect(d, n):
            with multiprocessing.get_context("fork").Pool(2) as pool:
                return pool.map(_one, [(np.asarray(d), np.asarray(n))])[0]
    """), encoding="utf-8")
    proc = _run(tmp_path, "--impl", "pooled", "--only", "reflection_unit")
    assert proc.returncode == 0, (proc.stdout, proc.stderr)
    assert "1 passed, 0 failed, 0 errors" in proc.stdout
