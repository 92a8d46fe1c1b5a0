"""benchmarks/peer_verdicts.py: one row per check, one column per renderer."""

from __future__ import annotations

from benchmarks.peer_verdicts import table


def _rec(results, seconds=1.0):
    counts = {"passed": sum(r["status"] == "passed" for r in results),
              "failed": sum(r["status"] == "failed" for r in results),
              "skipped": sum(r["status"] == "skipped" for r in results)}
    return {"results": results, "counts": counts, "seconds": seconds}


def test_table_has_a_row_per_check_and_marks_failures():
    a = _rec([{"name": "c1", "status": "passed", "worst_error": 1e-3, "bound": 2e-3,
               "seconds": 0.5},
              {"name": "c2", "status": "skipped", "worst_error": None, "bound": None,
               "seconds": 0.0}])
    b = _rec([{"name": "c1", "status": "failed", "worst_error": 1.0, "bound": 0.007,
               "seconds": 3.0}], seconds=3.0)
    lines = table({"ref": a, "lux": b}).splitlines()
    assert lines[0] == "| check | ref | lux |"
    assert lines[2] == "| `c1` | pass 0.001 / 0.002 (0.5 s) | **fail** 1 / 0.007 (3.0 s) |"
    assert lines[3] == "| `c2` | skip (0.0 s) | - |"
    assert lines[4].startswith("| **total** | 1 pass, 0 fail, 1 skip")


def test_each_run_gets_the_per_check_timeout(tmp_path, monkeypatch):
    """The table's runs must not stop a slow renderer's check at the CLI's 600 s default."""
    import json
    import subprocess

    from benchmarks import peer_verdicts

    seen = []

    def fake_run(argv, **kw):
        seen.append(argv)
        (tmp_path / "lux.json").write_text(json.dumps(_rec([])))

    monkeypatch.setattr(subprocess, "run", fake_run)
    peer_verdicts.run("lux", tmp_path, timeout=5400)
    assert seen and seen[0][seen[0].index("--timeout") + 1] == "5400"
    peer_verdicts.run("lux", tmp_path)  # cached: not run again
    assert len(seen) == 1


def test_a_cached_record_that_is_not_one_is_one_line_and_status_2(tmp_path, capsys):
    """The cache in --out is read back: a broken or foreign file there is bad input."""
    import pytest

    from benchmarks import peer_verdicts

    for text in ("{bad", "[]", '{"results": 3}'):
        (tmp_path / "ref.json").write_text(text)
        with pytest.raises(SystemExit) as exc:
            peer_verdicts.run("ref", tmp_path)
        err = capsys.readouterr().err
        assert exc.value.code == 2 and err.count("\n") == 1 and "ref.json" in err
        assert (tmp_path / "ref.json").read_text() == text  # never overwritten
