"""``optics-checks run --jobs N``: checks over N child processes at once give the results of
one child, in the registry's order; a hostile implementation ends one check as an error and
the run goes on; --fail-fast sends no check after a failure; a bad N is one line, exit 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from optics_checks.cli import main

#: Cheap checks, some failing for a control (its reflection is the incoming direction).
CHECKS = "reflection_angle,reflection_unit,reflection_involution,snell_law,tir_condition"

WRONG = textwrap.dedent("""
    import numpy as np
    from optics_checks.adapters.reference import ReferenceAdapter

    class NoMirror(ReferenceAdapter):
        name = "no mirror"

        def reflect(self, d, n):
            return np.asarray(d, dtype=np.float64)

    IMPL = NoMirror()
""")

#: Kills its own process at the first call of either child (exactly one: O_EXCL).
KILLS_ONCE = textwrap.dedent("""
    import os, signal
    import numpy as np
    MARK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "struck")

    def reflect(d, n):
        try:
            os.close(os.open(MARK, os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            pass
        else:
            os.kill(os.getpid(), signal.SIGKILL)
        d, n = np.asarray(d), np.asarray(n)
        return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n
""")


def _run(tmp_path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    return subprocess.run([sys.executable, "-m", "optics_checks", "run", *args], cwd=tmp_path,
                          capture_output=True, text=True, env=env, timeout=240, check=False)


def _without_times(rec: dict) -> dict:
    drop = {"seconds", "check_seconds", "report_seconds", "started"}
    return {k: ([{f: v for f, v in r.items() if f not in drop} for r in rec["results"]]
                if k == "results" else v) for k, v in rec.items() if k not in drop}


@pytest.mark.slow  # three real optics-checks processes
def test_jobs_give_the_results_of_one_child_in_the_same_order(tmp_path):
    (tmp_path / "no_mirror.py").write_text(WRONG, encoding="utf-8")
    recs = []
    for jobs in ("1", "2", "3"):
        proc = _run(tmp_path, "--impl", "no_mirror:IMPL", "--only", CHECKS, "--jobs", jobs,
                    "--json", f"out{jobs}.json", "--artifacts", "art")
        assert proc.returncode == 1, (proc.stdout, proc.stderr)
        assert "Traceback" not in proc.stderr
        progress = [line for line in proc.stderr.splitlines() if line.startswith("[")]
        assert len(progress) == 5  # one line per check as it finishes, in any order
        recs.append(json.loads((tmp_path / f"out{jobs}.json").read_text()))
    assert [r["name"] for r in recs[0]["results"]] == CHECKS.split(",")
    assert {r["status"] for r in recs[0]["results"]} == {"passed", "failed"}
    assert _without_times(recs[1]) == _without_times(recs[0])
    assert _without_times(recs[2]) == _without_times(recs[0])


@pytest.mark.slow  # two real optics-checks processes with renders
def test_a_parallel_report_holds_the_same_files(tmp_path):
    files = {}
    for jobs in ("1", "2"):
        proc = _run(tmp_path, "--impl", "optics_checks.controls:SchlickFresnel", "--only",
                    "fresnel_golden,render_plane_medium,render_cylinder_caps", "--jobs", jobs,
                    "--report", f"rep{jobs}")
        assert proc.returncode == 1, (proc.stdout, proc.stderr)
        root = tmp_path / f"rep{jobs}"
        files[jobs] = {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*")
                       if p.is_file() and p.name != "index.html"}  # the page holds times
    assert files["2"] == files["1"] and any(k.endswith(".png") for k in files["1"])


@pytest.mark.slow
def test_a_child_killed_in_a_parallel_run_ends_one_check_and_the_run_goes_on(tmp_path):
    (tmp_path / "kills_once.py").write_text(KILLS_ONCE, encoding="utf-8")
    proc = _run(tmp_path, "--impl", "kills_once", "--only", "reflection_angle,reflection_unit",
                "--jobs", "2", "--json", "out.json")
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    results = json.loads((tmp_path / "out.json").read_text())["results"]
    assert [r["name"] for r in results] == ["reflection_angle", "reflection_unit"]
    assert sorted(r["status"] for r in results) == ["error", "passed"]
    (err,) = [r for r in results if r["status"] == "error"]
    assert "killed by SIGKILL" in err["message"]


@pytest.mark.slow
def test_fail_fast_sends_no_check_after_a_failure(tmp_path):
    (tmp_path / "no_mirror.py").write_text(WRONG, encoding="utf-8")
    got = {}
    for jobs in ("1", "2"):
        proc = _run(tmp_path, "--impl", "no_mirror:IMPL", "--only", "reflection,snell,tir",
                    "--jobs", jobs, "--fail-fast", "--json", f"out{jobs}.json")
        assert proc.returncode == 1
        assert "--fail-fast: stopped after" in proc.stderr
        got[jobs] = json.loads((tmp_path / f"out{jobs}.json").read_text())["results"]
    (first,) = got["1"]  # the registry's first reflection check fails: the run stops there
    assert first["status"] == "failed"
    # two children: that check and at most the one sent beside it, then nothing more
    assert got["2"][0]["name"] == first["name"] and got["2"][0]["status"] == "failed"
    assert len(got["2"]) <= 2


@pytest.mark.parametrize("bad", ["0", "-1", "65", "two", "1.5"])
def test_a_bad_jobs_value_is_one_line_and_exit_2(bad, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "--impl", "reference", "--only", "reflection_unit", "--jobs", bad])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--jobs" in err
