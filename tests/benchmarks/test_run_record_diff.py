"""benchmarks/run_record_diff.py: the guard that a speed-up left a run record as it was."""

from __future__ import annotations

import copy
import json

from benchmarks import run_record_diff as rd


def _record() -> dict:
    return {"schema": "optics-checks-run", "started": "2026-12-25T10:00:00", "seconds": 12.1,
            "check_seconds": 11.3, "report_seconds": 0.0, "command": "optics-checks run",
            "counts": {"passed": 2},
            "results": [{"name": "a", "status": "passed", "seconds": 0.5, "worst": 1e-7,
                         "details": [{"id": "x", "ratio": float("nan")}]},
                        {"name": "b", "status": "passed", "seconds": 0.2, "worst": 0.25}]}


def test_times_and_the_command_line_are_not_compared():
    a, b = _record(), _record()
    b.update(started="2026-12-26T00:00:00", seconds=99.0, check_seconds=1.0, command="x")
    b["results"][0]["seconds"] = 7.0
    assert rd.compare(a, b) == []  # NaN equals NaN here


def test_a_changed_value_a_missing_field_and_a_reordered_run_are_named():
    a = _record()
    b = copy.deepcopy(a)
    b["results"][1]["worst"] = 0.25000000000000006
    del b["results"][0]["details"][0]["ratio"]
    diff = rd.compare(a, b)
    assert "results[b].worst: 0.25 before, 0.25000000000000006 after" in diff
    assert "results[a].details[0].ratio: only in before" in diff
    c = copy.deepcopy(a)
    c["results"].reverse()
    assert rd.compare(a, c)[-1].startswith("results: checks ['a', 'b'] before")


def test_exit_status(tmp_path, capsys):
    a, b = _record(), _record()
    for r in (a, b):  # JSON proper has no NaN, and the reader refuses it
        r["results"][0]["details"][0]["ratio"] = "nan"
    (tmp_path / "a.json").write_text(json.dumps(a), encoding="utf-8")
    (tmp_path / "b.json").write_text(json.dumps(b), encoding="utf-8")
    assert rd.main([str(tmp_path / "a.json"), str(tmp_path / "b.json")]) == 0
    assert "2 results: identical apart from times" in capsys.readouterr().out
    b["counts"]["passed"] = 1
    (tmp_path / "b.json").write_text(json.dumps(b), encoding="utf-8")
    assert rd.main([str(tmp_path / "a.json"), str(tmp_path / "b.json")]) == 1
    assert "1 differences" in capsys.readouterr().out


def test_a_file_that_is_no_run_record_is_one_line_and_status_2(tmp_path, capsys):
    (tmp_path / "a.json").write_text(json.dumps(_record()).replace("NaN", '"nan"'),
                                     encoding="utf-8")
    (tmp_path / "b.json").write_text('{"results": 3}', encoding="utf-8")
    (tmp_path / "c.json").write_text("not json", encoding="utf-8")
    for bad in ("b.json", "c.json", "missing.json"):
        assert rd.main([str(tmp_path / "a.json"), str(tmp_path / bad)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("run_record_diff: "), err
