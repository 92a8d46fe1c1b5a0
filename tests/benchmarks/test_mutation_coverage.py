"""Coverage selection of the mutation drivers (benchmarks/mutation_coverage.py): a mutant is
judged by exactly the checks that execute its site, import-time sites by every check, and
a site no check executes is "not covered", never a kill."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402
from benchmarks import mutation_coverage as C  # noqa: E402

SOURCE = '''\
import numpy as np

LIMIT = 2.0 * 3


def scaled(x, k=1.5 + 1):
    """Doc."""
    y = (x +
         1)
    return np.where(y > LIMIT, y, -y)


def decorate(f):
    return f


class Shape:
    size = 4 - 1

    @decorate
    def area(self, s=2):
        return s * self.size
'''


@pytest.fixture
def package(tmp_path):
    (tmp_path / "mod.py").write_text(SOURCE, encoding="utf-8")
    return tmp_path


def _mutants(package: Path) -> dict[str, M.Mutant]:
    profile = M.Profile("t", package, ("mod.py",))
    return {f"{m.line}:{m.kind}:{m.before}->{m.after}": m
            for m in M.enumerate_mutants(profile)}


def _map(checks: dict[str, set[int]], imported: set[int]) -> C.CoverageMap:
    return C.CoverageMap("k", {c: {"mod.py": frozenset(s)} for c, s in checks.items()},
                         {"mod.py": frozenset(imported)}, {})


# the lines importing SOURCE executes (statements outside function bodies, def lines)
IMPORTED = {1, 3, 6, 13, 17, 18, 20, 21}


def test_the_selection_is_every_check_that_executes_a_line_of_the_site(package):
    ms = _mutants(package)
    cmap = _map({"a": {8, 9}, "b": {9}, "c": {10}, "d": set()}, IMPORTED)
    among = ["a", "b", "c", "d"]
    # y = (x +\n 1): a two-line statement; a check that recorded either line runs
    two_line = ms["8:binop:Add->Sub"]
    assert C.site(two_line, package).lines == {8, 9}
    assert C.select_for(two_line, cmap, among, package) == C.Selection(("a", "b"), "covered")
    got = C.select_for(ms["10:compare:Gt->GtE"], cmap, among, package)
    assert got.checks == ("c",)
    # only the killer's checks are candidates
    assert C.select_for(two_line, cmap, ["b", "c"], package).checks == ("b",)


def test_import_time_sites_select_every_check(package):
    ms = _mutants(package)
    cmap = _map({"a": {8}}, IMPORTED)
    for key in ("3:binop:Mult->Div",      # a module constant
                "6:binop:Add->Sub",       # a default argument
                "18:binop:Sub->Add",      # a class body
                "21:constant:2->3"):      # a method's default under a decorator
        s = C.site(ms[key], package)
        assert not s.deferred, key
        assert C.select_for(ms[key], cmap, ["a"], package) == C.Selection(None, "import time")
    # a body line that importing executes (a function called at import) selects all too
    body = ms["22:binop:Mult->Div"]
    assert C.site(body, package).deferred
    assert C.select_for(body, cmap, ["a"], package).checks == ()
    assert C.select_for(body, _map({"a": {8}}, IMPORTED | {22}), ["a"], package).checks is None


def test_a_site_no_check_executes_is_not_covered_and_never_a_kill(package):
    ms = _mutants(package)
    sel = C.select_for(ms["10:compare:Gt->GtE"], _map({"a": {8}}, IMPORTED), ["a"], package)
    assert sel.not_covered and sel.why == "not covered"
    with pytest.raises(ValueError):
        C.restrict(M.KILLER, sel)
    rows = [{"status": "not covered", "verdict": "live"}, {"status": "killed", "verdict": ""},
            {"status": "survived", "verdict": "equivalent"}]
    sc = M.score(rows)
    assert (sc["killed"], sc["denominator"], sc["live"], sc["not_covered"]) == (1, 2, 1, 1)


def test_restrict_replaces_the_killers_own_selection():
    sel = C.Selection(("reflection_angle", "snell_law"), "covered")
    k = C.restrict((*M.KILLER, "--only", "render", "--fail-fast", "--first", "x"), sel)
    assert k == (*M.KILLER, "--fail-fast", "--first", "x", "--only",
                 "reflection_angle,snell_law")
    assert C.restrict(M.KILLER, C.Selection(None, "import time")) == M.KILLER
    assert C.checks_of((*M.KILLER, "--only", "reflection_angle", "--only", "snell_law")) == \
        ["reflection_angle", "snell_law"]


def test_resume_skips_recorded_keys_and_tolerates_a_torn_last_line(tmp_path):
    f = tmp_path / "run.jsonl"
    f.write_text(json.dumps({"key": "a", "status": "killed"}) + "\n" + '{"key": "b", "sta',
                 encoding="utf-8")
    assert [r["key"] for r in M.load_rows(str(f))] == ["a"]


@pytest.mark.slow  # a real killer run; the selection logic is the fixture package's tests'
def test_a_real_check_selects_the_mutant_it_kills(tmp_path):
    """reflection_angle, measured in its own optics-checks process (the reflection runs in
    the implementation's child), covers optics.reflect; with an empty selection the
    mutant would be called not covered, and the selected killer kills it."""
    cmap = C.build(["reflection_angle"], log=lambda *a: None)
    assert 20 in cmap.checks["reflection_angle"]["optics.py"]  # reflect's body, in the child
    assert 20 not in cmap.imported["optics.py"]
    key = "optics.py:20:11-20:36:binop:Sub->Add#0"  # reflect: d + (2 d·n) n
    m = next(m for m in M.enumerate_mutants() if m.key() == key)
    sel = C.select_for(m, cmap, ["reflection_angle"])
    assert sel.checks == ("reflection_angle",)
    work = M._workdir(M.FUNCTIONS, tmp_path / "w")
    (work / "reference_tracer" / m.file).write_text(M.mutated_source(m), encoding="utf-8")
    status, _, failing = M.run_killer(work, 300.0, C.restrict(M.KILLER, sel))
    assert (status, failing) == ("killed", ["reflection_angle"])


def test_each_driver_selects_among_its_own_killers_checks():
    from benchmarks import mutation_render as MR
    from optics_checks.registry import select

    assert C.checks_of(MR.KILLER) == [c.name for c in select(["render"])]
    assert C.checks_of(M.FUNCTIONS.killer) == [c.name for c in select(None)]
    assert set(C.checks_of(MR.KILLER)) <= set(C.all_checks())


DATA = ROOT / "docs" / "data"


def test_the_published_validation_runs_agree_mutant_by_mutant():
    """The exactness validation (docs/function-checks.md §4): the whole killer and the
    selected killer on the same mutants, every status the same, every key today's."""
    keys = {m.key(): m.id for m in M.enumerate_mutants()}
    for prof in ("functions", "render"):
        full, sel = ({r["key"]: r for r in M.load_rows(
            str(DATA / f"mutation-{prof}-coverage-{run}.jsonl"))} for run in ("full", "selected"))
        assert full.keys() == sel.keys() and len(full) >= 20
        assert all(M.survived(full[k]) == M.survived(sel[k]) for k in full), prof
        assert all("selected" in r and "selected" not in full[r["key"]] for r in sel.values())
        if prof == "functions":
            assert all(keys[k] == r["id"] for k, r in full.items())
            assert sum(not M.survived(r) for r in full.values()) >= 40


def test_the_published_census_rows_are_todays_mutants_each_once():
    rows = M.load_rows(str(DATA / "mutation-functions-census.jsonl"))
    keys = {m.key(): m.id for m in M.enumerate_mutants()}
    assert len({r["key"] for r in rows}) == len(rows)
    assert all(keys[r["key"]] == r["id"] for r in rows)
    assert all(r["status"] in ("killed", "timeout", *M.SURVIVED) for r in rows)


def test_by_file_runs_the_smallest_files_first_each_in_id_order():
    ms = [M.Mutant(i, f, "f", 1, 0, "binop", "Add", "Sub") for i, f in
          enumerate(["b.py", "a.py", "b.py", "c.py", "b.py", "a.py"])]
    got = [m.id for m in M.file_order(ms[1:], ms)]
    assert got == [3, 1, 5, 2, 4]  # c (1 point), a (2), b (3; its id 0 already done)
