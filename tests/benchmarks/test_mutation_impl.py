"""``benchmarks/mutation.py --impl NAME``: the killer checks another implementation (POV-Ray
judges the shapes' SDL exporters, which only its adapter calls), built as stated, recorded
in every row and in the run, named by ``--merge`` for the mutants it kills; refused with
``--select coverage`` (the map is measured on the reference) and when the unmutated copy
passes no check of it."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402


def test_the_killer_checks_the_named_implementation_and_keeps_everything_else():
    assert M.impl_of(M.FUNCTIONS.killer) == M.DEFAULT_IMPL == "reference"
    k = M.with_impl(M.FUNCTIONS.killer, "povray")
    assert k == ("-m", "optics_checks", "run", "--impl", "povray", "--fail-fast")
    assert M.impl_of(k) == "povray"
    assert M.with_impl((*M.KILLER, "--only", "render"), "povray")[-2:] == ("--only", "render")
    assert M.impl_of(("-m", "pytest", "-x")) is None
    with pytest.raises(ValueError, match="no --impl"):
        M.with_impl(("-m", "pytest", "-x"), "povray")


def _fake_killer(calls: list, passed: int = 3, kill: str = "render_cylinder_caps"):
    """A stand-in for the killer process: the baseline (the first call) survives with
    ``passed`` checks passed, every later call is killed by ``kill``."""
    def run(pythonpath, timeout, killer):
        calls.append(tuple(killer))
        if len(calls) == 1:
            return "survived", 0.1, [], passed
        return "killed", 0.2, [kill], 0
    return run


def test_a_run_with_impl_builds_that_killer_and_records_it(tmp_path, monkeypatch):
    calls: list = []
    monkeypatch.setattr(M, "_run_killer", _fake_killer(calls))
    out = tmp_path / "r.json"
    assert M.main(["--impl", "povray", "--ids", "1242", "--json", str(out)]) == 0
    baseline, mutant = calls
    assert baseline == ("-m", "optics_checks", "run", "--impl", "povray", "--fail-fast")
    assert mutant[:len(baseline)] == baseline  # then --first, as for the default killer
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["impl"] == "povray" and doc["killer"] == list(baseline)
    (row,) = doc["results"]
    assert (row["id"], row["status"], row["impl"], row["killed_by"]) == (
        1242, "killed", "povray", ["render_cylinder_caps"])
    (line,) = (tmp_path / "r.jsonl").read_text(encoding="utf-8").splitlines()
    assert json.loads(line)["impl"] == "povray"


def test_the_default_run_records_the_reference(tmp_path, monkeypatch):
    calls: list = []
    monkeypatch.setattr(M, "_run_killer", _fake_killer(calls, kill="intersections"))
    out = tmp_path / "r.json"
    assert M.main(["--ids", "1242", "--json", str(out)]) == 0
    assert calls[0] == M.FAST_KILLER
    assert json.loads(out.read_text(encoding="utf-8"))["results"][0]["impl"] == "reference"


def test_a_killer_whose_baseline_passes_no_check_is_refused(tmp_path, monkeypatch, capsys):
    calls: list = []
    monkeypatch.setattr(M, "_run_killer", _fake_killer(calls, passed=0))
    assert M.main(["--impl", "povray", "--ids", "1242"]) == 2
    assert len(calls) == 1  # no mutant run
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "passes no check of --impl povray" in err[0]


def test_impl_with_coverage_selection_is_one_line_and_exit_2(capsys):
    assert M.main(["--impl", "povray", "--ids", "1242", "--select", "coverage"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "measured on --impl reference" in err[0]


def _row(mid: int, key: str, status: str, **extra) -> dict:
    return {"id": mid, "file": "shapes/box.py", "function": "povray", "line": 33,
            "kind": "binop", "before": "Mult", "after": "Div", "key": key, "status": status,
            "seconds": 1.0, "killed_by": ["render_x"] if status == "killed" else [],
            "verdict": "", "reason": "", **extra}


def test_merge_names_other_implementations_kills_and_reads_old_rows(tmp_path, capsys):
    old, new = tmp_path / "old.jsonl", tmp_path / "new.jsonl"
    # rows written before --impl existed carry no "impl": the default killer's
    old.write_text("\n".join(json.dumps(r) for r in (
        _row(1, "k1", "survived"), _row(2, "k2", "killed"), _row(3, "k3", "not covered")))
        + "\n")
    new.write_text("\n".join(json.dumps(r) for r in (
        _row(1, "k1", "killed", impl="povray"), _row(3, "k3", "survived", impl="povray")))
        + "\n")
    out = tmp_path / "m.json"
    assert M.main(["--merge", f"{old},{new}", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "merged 2 runs: 2/3 killed" in text
    named = [ln for ln in text.splitlines() if ln.startswith("  killed ")]
    assert named == ["  killed 1 by --impl povray: shapes/box.py:33 povray binop Mult -> Div"
                     "  render_x"]
    doc = json.loads(out.read_text(encoding="utf-8"))
    rows = {r["id"]: r for r in doc["results"]}
    assert rows[1]["impl"] == "povray" and "impl" not in rows[2]
    # not covered by the default killer's map, run (and survived) by POV-Ray's: covered
    assert rows[3]["status"] == "survived" and rows[3]["seconds"] == 2.0
    assert (doc["score"]["live"], doc["score"]["not_covered"]) == (1, 0)


@pytest.mark.slow  # runs POV-Ray on one render check
@pytest.mark.skipif(shutil.which("povray") is None, reason="POV-Ray is not installed")
def test_the_povray_killer_passes_a_render_check_on_the_unmutated_tracer(tmp_path):
    work = M._workdir(M.FUNCTIONS, tmp_path / "w")
    killer = M.with_impl((*M.KILLER, "--only", "render_cylinder_caps,snell_law"), "povray")
    status, _, failing, passed = M.run_baseline(work, 300.0, killer)
    # the render check passes, the function-level one is skipped (POV-Ray only renders)
    assert (status, failing, passed) == ("survived", [], 1)


def test_resume_keeps_only_the_rows_of_the_same_implementation(tmp_path, monkeypatch, capsys):
    from benchmarks import mutation_ids

    (m,) = [m for m in M.enumerate_mutants() if m.id == 1242]
    row = {**M.dataclasses.asdict(m), "key": m.key(), "status": "survived", "seconds": 1.0,
           "cpu_seconds": 0.5, "killed_by": [], "verdict": "live", "reason": ""}
    assert mutation_ids.split_rows([[row]], M.FUNCTIONS)[1] == {}  # a current row
    old = tmp_path / "old.jsonl"  # a row of the default killer (no "impl": before --impl)
    old.write_text(json.dumps(row) + "\n", encoding="utf-8")
    calls: list = []
    monkeypatch.setattr(M, "_run_killer", _fake_killer(calls))
    assert M.main(["--impl", "povray", "--ids", "1242", "--resume", str(old)]) == 0
    assert len(calls) == 2  # the baseline and the mutant: run again under POV-Ray
    assert "1 rows of another --impl run again" in capsys.readouterr().err
    calls.clear()
    assert M.main(["--ids", "1242", "--resume", str(old)]) == 0
    assert len(calls) == 1  # the baseline only: the default killer's row is kept
