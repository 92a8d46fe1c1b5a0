"""The measured triage of the whole-set census (benchmarks/mutation_sizes.py triage-*): its
rows are today's mutants, it only ever adds accuracy-only verdicts, and its classifier
tells a measured accuracy-only change from a live one on real mutants."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402
from benchmarks import mutation_sizes as S  # noqa: E402

CENSUS = ROOT / "docs" / "data" / "mutation-functions-census.jsonl"
#: The whole-killer run of the points registered after the census (the pairs-as-doubles
#: fix's _taylor4 and _pairs_as_double): the census's extension, triaged like it.
CENSUS_NEW = ROOT / "docs" / "data" / "mutation-functions-delta-quartic-new.jsonl"


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def test_triage_rows_are_todays_survivors_and_give_only_accuracy_verdicts(by_id):
    keys = {m.key() for m in by_id.values()}
    census = {r["key"]: r for p in (CENSUS, CENSUS_NEW) for r in M.load_rows(str(p))}
    rows = [json.loads(x) for x in M.TRIAGE.read_text(encoding="utf-8").splitlines()]
    assert rows and len({r["key"] for r in rows}) == len(rows)
    # a retired point's row (its code edited away since) stays as the record of what was
    # measured; the merge leaves it out of the score
    retired = {e["id"]: e["name"] for e in M.enumerate_points()[2].retired}
    for r in rows:
        assert (r["key"] in keys and by_id[r["id"]].key() == r["key"]
                or retired.get(r["id"]) == r["key"])
        assert r["key"] in census  # measured only what the census ran
    verdicts = M.triage_verdicts()
    assert verdicts and {v for v, _ in verdicts.values()} == {"accuracy"}
    # an unchanged output is no argument, a failing judged row no accuracy: neither a verdict
    for r in rows:
        if r["class"] in ("unchanged", "live", "certifies-more"):
            assert r["key"] not in verdicts
    # a hand-argued verdict is never replaced by a measured one
    assert all(M.VERDICTS[k] == v for k, v in verdicts.items() if M.VERDICTS[k][0] == "accuracy"
               and M.VERDICTS[k][1].startswith("measured (mutation_sizes.py triage-"))


@pytest.mark.slow  # the roots battery; the triage itself stays quick (shadow and shapes)
def test_triage_roots_tells_a_miscompensated_discriminant_from_an_accuracy_change(by_id):
    # 95: the Dekker product's error term with its sign flipped (live: near-double
    # quadratics leave the backward bound); 325: np.where arms swapped in the resolvent
    # root (accuracy-only since the pairing fix)
    live, acc = S.triage_roots([by_id[95], by_id[325]], out=io.StringIO())
    assert live["class"] == "live" and live["fails"][0].startswith("quadratic row")
    assert acc["class"] == "accuracy" and acc["fails"] == [] and 0 < acc["max_rel"] < 1e-3


def test_triage_shadow_and_shapes_classify_real_mutants(by_id):
    rows = S.triage_shadow([by_id[1870], by_id[1634]], out=io.StringIO())
    # _pieces_clear r/… instead of r·…: segments far from any root declared clear
    assert rows[0]["class"] == "live" and rows[0]["cleared_more"] > 0
    assert rows[0]["max_size"] > 1e-3
    assert rows[1]["class"] == "unchanged"
    (cone,) = S.triage_shapes([by_id[1037]], out=io.StringIO())
    assert cone["class"] == "accuracy" and 0 < cone["max_over_bound"] <= 1.0


@pytest.mark.parametrize("bad, says", [
    ('{"key": "a", "class": "live"}\n{oops\n', "row 2: not JSON"),
    ('[1, 2]\n', "row 1: a field of the wrong type"),
    ('{"key": "a", "class": "accuracy", "rays": 5}\n', "row 1: no field 'beyond_bound'"),
])
def test_a_corrupt_triage_file_is_one_line_and_status_2(tmp_path, bad, says):
    # a copy of the driver whose repository root holds the corrupt triage rows
    import subprocess

    (tmp_path / "benchmarks").mkdir()
    for f in ("__init__.py", "mutation.py", "mutation_ids.py"):
        src = ROOT / "benchmarks" / f
        (tmp_path / "benchmarks" / f).write_text(
            src.read_text(encoding="utf-8") if src.exists() else "", encoding="utf-8")
    (tmp_path / "docs" / "data").mkdir(parents=True)
    (tmp_path / "docs" / "data" / "mutation-functions-triage.jsonl").write_text(bad)
    proc = subprocess.run([sys.executable, str(tmp_path / "benchmarks" / "mutation.py"),
                           "--list"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2 and proc.stdout == ""
    (line,) = proc.stderr.strip().splitlines()
    assert "mutation-functions-triage.jsonl" in line and says in line, line
