"""The mutation engine's cheap-kill machinery: per-file --first, --fail-fast, merged runs."""

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402


def _mutant(file: str) -> M.Mutant:
    return M.Mutant(1, file, "f", 3, 4, "binop", "Add", "Sub", 0, 3, 9)


def test_the_default_killer_fails_fast_and_names_likely_checks_first():
    assert M.FUNCTIONS.killer[-1] == "--fail-fast"
    k = M.FUNCTIONS.killer_for(_mutant("shapes/torus.py"))
    assert k[:len(M.FUNCTIONS.killer)] == M.FUNCTIONS.killer
    first = k[k.index("--first") + 1].split(",")
    assert "shadows" in first and "intersections" in first
    assert "lights" in M.FUNCTIONS.killer_for(_mutant("sampling.py"))[-1].split(",")


def test_learned_killers_are_added_once_and_other_files_keep_the_plain_killer():
    k = M.FUNCTIONS.killer_for(_mutant("optics.py"), ["stability_torus", "reflection"])
    first = k[-1].split(",")
    assert first.count("reflection") == 1 and first[-1] == "stability_torus"
    bare = M.Profile("x", M.PACKAGE, ("optics.py",))
    assert bare.killer_for(_mutant("optics.py")) == M.KILLER


def _row(mid: int, key: str, status: str) -> dict:
    return {"id": mid, "file": "shapes/disk.py", "function": "<module>", "line": 20,
            "kind": "constant", "before": "1", "after": "2", "key": key, "status": status,
            "seconds": 1.0, "killed_by": [], "verdict": "", "reason": ""}


def test_merge_kills_a_mutant_any_run_killed_and_reapplies_verdicts(tmp_path, capsys):
    eq = "shapes/disk.py:20:16-20:17:constant:1->2#0"  # argued equivalent in VERDICTS
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    a.write_text("\n".join(json.dumps(r) for r in (
        _row(1, "k1", "survived"), _row(2, "k2", "killed"), _row(3, eq, "survived"),
        _row(4, "k4", "survived"))) + "\n")
    b.write_text(json.dumps(_row(1, "k1", "killed")) + "\n"
                 + json.dumps(_row(4, "k4", "survived")) + "\n")
    out = tmp_path / "m.json"
    assert M.main(["--merge", f"{a},{b}", "--json", str(out)]) == 0
    sc = json.loads(out.read_text())["score"]
    assert (sc["killed"], sc["equivalent"], sc["live"], sc["denominator"]) == (2, 1, 1, 3)
    assert "merged 2 runs: 2/3 killed" in capsys.readouterr().out
