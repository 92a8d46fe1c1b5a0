"""Campaigns that outlive their cluster: a worker killed mid-task, Ctrl-C, ``--retry``, and
the documented example, on real Dask processes."""

from __future__ import annotations

import csv
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
from terminal import terminal_sigint

from optics_checks.campaign.config import load_campaign
from optics_checks.campaign.runner import read_results, run_campaign
from optics_checks.campaign.task import build_tasks

from .conftest import HERE, dask_cluster

pytestmark = pytest.mark.slow

ROOT = HERE.parents[2]

#: The slow adapter waits 4 s in its first reflect: a task to kill a worker under.
KILLABLE = """
[campaign]
name = "killable"
only = ["reflection", "energy"]
timeout = 120

[[implementation]]
name = "reference"
impl = "reference"

[[adapters]]
directory = "killable"
object = "Adapter"
"""


def _campaign_dir(tmp_path: Path) -> Path:
    shutil.copytree(HERE / "killable", tmp_path / "killable")
    (tmp_path / "c.toml").write_text(KILLABLE, encoding="utf-8")
    return tmp_path / "c.toml"


def _cli(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "optics_checks", "campaign", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=ROOT, **kw)


def _started(folder: Path, proc: subprocess.Popen, seconds: float = 120.0) -> int:
    """The pid of the worker process running the slow adapter, once it is mid-task (on
    failure the campaign process is ended, so it cannot outlive the test)."""
    end = time.monotonic() + seconds
    try:
        while time.monotonic() < end:
            found = sorted(folder.glob("started-*"))
            if found:
                return int(found[0].read_text())
            if proc.poll() is not None:
                raise AssertionError(f"the campaign ended first: {proc.communicate()}")
            time.sleep(0.05)
        raise TimeoutError("the slow adapter never started")
    except BaseException:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
        raise


def _rows(out: Path) -> dict:
    return {(r["implementation"], r["group"]): r
            for r in read_results(out / "results.jsonl").values()}


def test_a_worker_killed_mid_task_is_not_the_implementations_crash(tmp_path):
    c = _campaign_dir(tmp_path)
    out = tmp_path / "out"
    with dask_cluster(tmp_path, workers=2) as (address, procs):
        run = _cli(str(c), "--out", str(out), "--scheduler", address)
        pid = _started(tmp_path / "killable", run)
        # the cluster's doing: SIGKILL to that worker's whole `dask worker` (nanny included)
        os.killpg(os.getpgid(pid), signal.SIGKILL)
        stdout, stderr = run.communicate(timeout=300)
        assert run.returncode == 0, stderr
        assert "lost its worker" in stdout and "running it once more elsewhere" in stdout
        rows = _rows(out)
        assert {r["status"] for r in rows.values()} == {"done"}  # no crash, nothing lost
        slow = rows[("slow", "reflection")]
        assert slow["record"]["counts"]["failed"] == 0 and len(slow["lost_workers"]) == 1
        assert not any(r.get("lost_workers") for k, r in rows.items()
                       if k != ("slow", "reflection"))
        summary = list(csv.DictReader(io.StringIO((out / "summary.csv").read_text())))
        assert all(int(e["crash"]) == 0 and int(e["lost"]) == 0 and int(e["passed"]) > 0
                   for e in summary)
        # a resume finds everything done, on what is left of the cluster
        again = _cli(str(c), "--out", str(out), "--scheduler", address)
        stdout, _ = again.communicate(timeout=120)
        n = len(build_tasks(load_campaign(c)))
        assert again.returncode == 0 and f"{n} tasks, {n} already done" in stdout


def test_ctrl_c_ends_the_client_and_its_workers_within_a_second_and_resume_completes(tmp_path):
    c = _campaign_dir(tmp_path)
    out = tmp_path / "out"
    run = _cli(str(c), "--out", str(out), "--workers", "1", start_new_session=True,
               preexec_fn=terminal_sigint)
    pid = _started(tmp_path / "killable", run)
    worker = psutil.Process(pid)
    t0 = time.monotonic()
    os.killpg(run.pid, signal.SIGINT)  # what a terminal's Ctrl-C sends: the whole group
    _, stderr = run.communicate(timeout=60)
    gone = time.monotonic() - t0
    assert run.returncode == 130 and "interrupted" in stderr
    assert "the same command resumes" in stderr or "the same command resumes" in _
    # 0.25-0.35 s at load 10 (2 cores); 1.0-1.7 s before the process skipped its shutdown
    assert gone < 1.0, f"the command took {gone:.2f} s to go"
    worker.wait(timeout=2.0)  # its LocalCluster worker is gone too
    for line in (out / "results.jsonl").read_text().splitlines() if (
            out / "results.jsonl").exists() else []:
        json.loads(line)  # whole lines only
    for marker in (tmp_path / "killable").glob("started-*"):
        marker.unlink()
    again = _cli(str(c), "--out", str(out), "--workers", "1")
    stdout, stderr = again.communicate(timeout=300)
    assert again.returncode == 0, stderr
    n = len(build_tasks(load_campaign(c)))
    done = int(re.search(rf"{n} tasks, (\d+) already done", stdout).group(1))
    assert done < n  # the interrupted run left work, which the resume did
    assert {r["status"] for r in _rows(out).values()} == {"done"} and len(_rows(out)) == n


def test_resume_runs_lost_tasks_and_retry_statuses_again(local_run, campaign_file, tmp_path):
    """A ``lost`` row always runs again; a ``crash`` row only with ``--retry crash``."""
    src, _ = local_run
    lines = [json.loads(ln) for ln in (src / "results.jsonl").read_text().splitlines()]
    for row in lines:
        if (row["implementation"], row["group"]) == ("reference", "reflection"):
            row.update(status="lost", message="lost with its worker 4 times", record=None)
        if (row["implementation"], row["group"]) == ("schlick (negative control)", "energy"):
            row.update(status="crash", message="pretend", record=None)
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    good = load_campaign(campaign_file.with_name("good.toml"))
    logs = []
    run_campaign(good, tmp_path, workers=1, log=logs.append, retry=["crash"])
    n = len(build_tasks(good))  # implementations × primary groups (2 × 2)
    assert logs[0] == (f"campaign test campaign: {n} tasks, {n - 2} already done, 1 crash, "
                       "1 lost to run again")
    rows = _rows(tmp_path)
    assert rows[("reference", "reflection")]["status"] == "done"
    schlick = rows[("schlick (negative control)", "energy")]
    assert schlick["status"] == "done", schlick  # (a 20 s timeout on a machine at load 10)
    assert schlick["record"]["counts"]["failed"] >= 3
    summary = {(r["implementation"], r["group"]): r
               for r in csv.DictReader(io.StringIO((tmp_path / "summary.csv").read_text()))}
    ref = summary[("reference", "reflection")]
    assert int(ref["passed"]) > 0 and int(ref["lost"]) == int(ref["crash"]) == 0
    assert int(summary[("schlick (negative control)", "energy")]["crash"]) == 0


def test_cli_retry_names_a_wrong_status(campaign_file, tmp_path, capsys):
    from optics_checks.cli import main

    assert main(["campaign", str(campaign_file), "--out", str(tmp_path / "o"),
                 "--retry", "crash,oops"]) == 2
    assert "--retry 'oops'" in capsys.readouterr().err


def _documented_campaign() -> str:
    doc = (ROOT / "docs" / "reports.md").read_text(encoding="utf-8")
    section = doc[doc.index("### Campaign file"):]
    return section[section.index("```toml\n") + 8: section.index("```\n", section.index("```toml"))]


def test_the_documented_campaign_file_runs_with_a_cell_per_seed_set(tmp_path):
    (tmp_path / "course.toml").write_text(_documented_campaign(), encoding="utf-8")
    (tmp_path / "submissions").mkdir()
    (tmp_path / "submissions" / "alice.py").write_text(
        "from optics_checks.adapters.reference import ReferenceAdapter as Adapter  # noqa\n")
    c = load_campaign(tmp_path / "course.toml")
    assert c.seeds == ((1, 2, 3, 4), (5, 6, 7, 8))
    out = tmp_path / "out"
    summary = run_campaign(c, out, workers=2, log=lambda s: None)
    cells = {(e["implementation"], e["group"], e["seed_set"]): e for e in summary}
    assert {k[2] for k in cells if k[1] == "sampling"} == {0, 1}
    for impl in ("reference", "alice"):
        assert all(e["failed"] == e["error"] == 0 for k, e in cells.items() if k[0] == impl)
    # the θ-uniform control fails sampling under each seed set, each in its own cell
    assert cells[("theta-uniform", "sampling", 0)]["failed"] >= 1
    assert cells[("theta-uniform", "sampling", 1)]["failed"] >= 1
    grid = (out / "index.html").read_text(encoding="utf-8")
    assert grid.count('data-group="sampling" data-seed-set="0"') == 3
    assert grid.count('data-group="sampling" data-seed-set="1"') == 3
    assert "seeds #1 [5, 6, 7, 8]" in grid
