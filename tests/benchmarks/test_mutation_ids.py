"""Mutant ids and names survive edits of the tracer (benchmarks/mutation_ids.py): the
registries hold every published id and key, reproduce the enumeration where the tree is
still the one they were registered at, keep every point's id and name across an import
line and a line added inside a function, mark exactly the edited function's rows stale,
keep duplicates apart and never reuse a retired id."""

from __future__ import annotations

import dataclasses
import json
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402
from benchmarks import mutation_ids as I  # noqa: E402
from benchmarks import mutation_render as R  # noqa: E402

DATA = ROOT / "docs" / "data"
PROFILES = {"functions": M.FUNCTIONS, "render": R.PROFILE}
#: The published result files of each profile whose ids are today's numbering (the
#: function profile's files before the census were numbered by an older enumeration).
PUBLISHED = {
    "functions": ["mutation-functions-census.jsonl", "mutation-functions-triage.jsonl",
                  "mutation-functions-coverage-full.jsonl",
                  "mutation-functions-coverage-selected.jsonl",
                  "mutation-functions-delta-quartic.jsonl",
                  "mutation-functions-delta-quartic-new.jsonl",
                  "mutation-functions-argued.jsonl"],
    "render": sorted(p.name for p in DATA.glob("mutation-render*.json*")
                     if p.name not in ("mutation-render-400-triage.json",
                                       "mutation-render-accuracy.json")),
}


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_the_registry_holds_every_published_id_and_key(name):
    reg = I.load(PROFILES[name].registry)
    pairs = {(e["id"], e["name"]) for e in reg}
    assert len({e["id"] for e in reg}) == len(reg) == len({e["name"] for e in reg})
    for f in PUBLISHED[name]:
        rows = M.load_rows(str(DATA / f))
        assert rows, f
        bad = [(r["id"], r["key"]) for r in rows if (r["id"], r["key"]) not in pairs]
        assert not bad, (f, bad[:3])
    # the census is the whole set at 056f94d: the registry's first entries, one for one
    census = M.load_rows(str(DATA / f"mutation-{name}-census.jsonl"))
    assert {(r["id"], r["key"]) for r in census} == {
        (e["id"], e["name"]) for e in reg if e["since"] == I.BASE}


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_the_registry_reproduces_the_enumeration_where_the_tree_is_the_registered_one(name):
    prof = PROFILES[name]
    ms, idents, a = M.enumerate_points(prof)
    plain = M.enumerate_mutants(dataclasses.replace(prof, registry=None))
    base = [e for e in I.load(prof.registry) if e["since"] == I.BASE]
    # the leading files whose points (identity and unit hash) are those registered at
    # 056f94d: there, the registry's ids and names are the plain enumeration's positions
    # and line-based keys exactly (today: every file)
    same = 0
    for f in prof.files:
        now = {(i, m.source_hash) for m, i in zip(ms, idents, strict=True) if m.file == f}
        then = {(I.identity_of(e), e["hash"]) for e in base if e["file"] == f}
        if now != then:
            break
        same += len(now)
    assert [(m.id, m.key()) for m in ms[:same]] == [(m.id, m.key()) for m in plain[:same]]
    assert all(m.key() == m.location_key() for m in ms[:same])
    if same == len(ms):  # the tree of the registration: nothing new, nothing retired
        assert all(a.registered) and not a.retired and len(base) == len(ms)


@pytest.fixture(scope="module")
def edited(tmp_path_factory):
    """A copy of reference_tracer with a line inserted at the top of integrator.py and one
    added inside Integrator.render_pixels; the render profile on it (same registry)."""
    pkg = tmp_path_factory.mktemp("edited") / "reference_tracer"
    shutil.copytree(R.PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    f = pkg / "integrator.py"
    text = f.read_text(encoding="utf-8")
    anchor = "        pending = [gen]\n"
    assert text.count(anchor) == 1
    text = "import math  # noqa: F401\n" + text.replace(
        anchor, "        spare = 3.0 * first_pixel\n" + anchor)
    f.write_text(text, encoding="utf-8")
    return dataclasses.replace(R.PROFILE, package=pkg)


#: Rows run on today's code: render_pixels and step (exact pixel sums, r15),
#: Visibility.__init__ (flat shapes behind their plane, r16) and _power_uniform (one
#: broadcast exponent, r17); the census's rows of those functions ran before and are stale
#: before any edit of the test.
TODAY_ROWS = (DATA / "mutation-render-delta-r15.json", DATA / "mutation-render-delta-r16.json",
              DATA / "mutation-render-delta-r17.json")


def test_an_edit_of_integrator_keeps_every_id_and_key_and_stales_only_its_function(edited):
    today, _, a0 = M.enumerate_points(R.PROFILE)
    before = {m.key(): m for m in today}
    ms, _, a = M.enumerate_points(edited)
    after = {m.key(): m for m in ms}
    assert [e["id"] for e in a.retired] == [e["id"] for e in a0.retired]  # no more retire
    for k, m in before.items():  # every point keeps its id and name, at its new place
        n = after[k]
        assert n.id == m.id and (n.file, n.kind, n.before, n.after) == \
            (m.file, m.kind, m.before, m.after)
        # one line more above every integrator.py point, two below the added one (166)
        assert n.line == m.line + (m.file == "integrator.py") * (1 + (m.line >= 166))
    new = [m for m in ms if m.key() not in before]
    assert sorted((m.kind, m.before) for m in new) == [("binop", "Mult"), ("constant", "3.0")]
    ever = max(e["id"] for e in I.load(R.PROFILE.registry))
    assert sorted(m.id for m in new) == [ever + 1, ever + 2]  # fresh ids, none reused
    assert all(m.scope == "Integrator.render_pixels" and "@" not in m.key() for m in new)
    # a mutation is applied at today's place: the shifted point changes its own node
    m = next(m for m in ms if m.file == "integrator.py" and m.kind == "compare"
             and m.scope == "Integrator.render_pixels")
    src = (edited.package / "integrator.py").read_text(encoding="utf-8").splitlines()
    assert "self.max_rays" in src[m.line - 1]
    assert "g.size >= self.max_rays" in M.mutated_source(m, edited.package)
    # with the rows run on today's code, only render_pixels' rows go stale
    census = M.load_rows(str(DATA / "mutation-render-census.jsonl"))
    todays = [r for f in TODAY_ROWS for r in M.load_rows(str(f))]
    _, stale0, _, _ = I.split_rows([census, todays], R.PROFILE)
    assert not stale0  # nothing stale in today's tree
    kept, stale, retired, unknown = I.split_rows([census, todays], edited)
    want = {k for k, m in before.items() if m.scope == "Integrator.render_pixels"}
    assert want and set(stale) == want and not unknown
    assert {r["id"] for r in retired.values()} == {e["id"] for e in a0.retired}
    # a row run on the edited code (it carries its hash) is current again
    fresh = {**stale[min(want)], "source_hash": after[min(want)].source_hash}
    kept2, stale2, _, _ = I.split_rows([census, todays, [fresh]], edited)
    assert set(stale2) == want - {min(want)} and fresh in kept2


def test_merge_leaves_stale_rows_out_and_prints_the_command_that_reruns_them(
        edited, tmp_path, capsys, monkeypatch):
    files = [DATA / "mutation-render-census.jsonl", *TODAY_ROWS]
    out = tmp_path / "m.json"
    monkeypatch.setattr(R, "PROFILE", edited)
    assert R.main(["--merge", ",".join(map(str, files)), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    data = json.loads(out.read_text(encoding="utf-8"))
    stale = {r["id"] for r in data["stale"]}
    retired = {r["id"] for r in data["retired"]}
    points = len(M.enumerate_mutants(edited))
    assert stale and len(data["results"]) == points - 2 - len(stale)  # 2 new: not run
    assert f"{len(stale)} stale rows" in text
    assert f"--ids {','.join(map(str, sorted(stale)))}" in text
    assert {r["id"] for r in data["results"]}.isdisjoint(stale | retired)


def _toy(tmp_path: Path, body: str) -> M.Profile:
    pkg = tmp_path / "toy"
    pkg.mkdir(exist_ok=True)
    (pkg / "a.py").write_text(body, encoding="utf-8")
    return M.Profile("toy", pkg, ("a.py",), killer=("-c", "pass"), snapshot=(),
                     registry=tmp_path / "ids.jsonl")


DUP = "K = 3\n\n\ndef f(a):\n    x = a + 1\n    x = a + 1\n    return x * K\n"


def test_duplicates_stay_distinct_and_keep_their_ids(tmp_path):
    prof = _toy(tmp_path, DUP)
    I.register(prof, since="t0")
    ms = M.enumerate_mutants(prof)
    adds = [m for m in ms if m.kind == "binop" and m.before == "Add"]
    assert len(adds) == 2 and len({m.id for m in adds}) == 2 and len({m.key() for m in adds}) == 2
    first = {(m.id, m.key()) for m in ms}
    (prof.package / "a.py").write_text(
        "import os\n" + DUP.replace("    return", "    y = os.sep\n    return"),
        encoding="utf-8")
    ms2, _, a = M.enumerate_points(prof)
    assert {(m.id, m.key()) for m in ms2} == first and all(a.registered)
    assert [m.line for m in ms2 if m.kind == "binop" and m.before == "Add"] == [6, 7]
    # rows run at the registration: f changed, the module constant's statement did not
    reg = {e["name"]: e for e in I.load(prof.registry)}
    today = {x.key(): x for x in ms2}
    st = {m.id: I.row_state({"key": m.key(), "source_hash": reg[m.key()]["hash"]}, today,
                            reg) for m in ms2}
    assert {m.function: st[m.id] for m in ms2} == {"f": "stale", "<module>": "current"}
    # a row without a hash ran at 056f94d; this registry is not of 056f94d: stale
    assert I.row_state({"key": adds[0].key()}, today, reg) == "stale"


def test_a_retired_id_is_never_reused_and_registering_only_appends(tmp_path):
    prof = _toy(tmp_path, DUP + "\n\ndef g(b):\n    return b - 2\n")
    I.register(prof, since="t0")
    text0 = prof.registry.read_text(encoding="utf-8")
    g_ids = {m.id for m in M.enumerate_mutants(prof) if m.function == "g"}
    top = max(m.id for m in M.enumerate_mutants(prof))
    assert g_ids
    (prof.package / "a.py").write_text(DUP + "\n\ndef h(c):\n    return c / 5\n",
                                       encoding="utf-8")
    ms, _, a = M.enumerate_points(prof)
    assert {e["id"] for e in a.retired} == g_ids  # g is gone
    new = [m for m in ms if m.function == "h"]
    assert new and min(m.id for m in new) == top + 1
    added = I.register(prof, since="t1")
    assert [e["id"] for e in added] == sorted(m.id for m in new)
    assert prof.registry.read_text(encoding="utf-8").startswith(text0)  # never renumbered
    assert I.register(prof) == []  # nothing new
    # g back: its old identities match again, its ids are not issued twice
    (prof.package / "a.py").write_text(DUP + "\n\ndef g(b):\n    return b - 2\n",
                                       encoding="utf-8")
    ids = [m.id for m in M.enumerate_mutants(prof)]
    assert len(ids) == len(set(ids)) and g_ids <= set(ids)


def test_the_stale_selector_and_a_corrupt_registry(tmp_path, capsys):
    prof = _toy(tmp_path, DUP)
    I.register(prof, since="t0")
    rows = tmp_path / "run.jsonl"
    rows.write_text("".join(json.dumps({**dataclasses.asdict(m), "key": m.key(),
                                        "status": "killed"}) + "\n"
                            for m in M.enumerate_mutants(prof)), encoding="utf-8")
    old = {m.id for m in M.enumerate_mutants(prof)}
    (prof.package / "a.py").write_text(DUP.replace("x * K", "x * K + 0"), encoding="utf-8")
    ms, _, a = M.enumerate_points(prof)
    assert a.retired and len(ms) == len(old) + 2  # x * K's statement changed: a new point
    assert M.main(["--stale", str(rows), "--list"], prof) == 0
    out = capsys.readouterr().out
    f_ids = sorted(m.id for m in ms if m.function == "f" and m.id in old)
    assert len(f_ids) == 4 and out.splitlines()[-1] == f"4 of {len(ms)} mutation points"
    assert [int(x.split()[0]) for x in out.splitlines()[:-1]] == f_ids
    # --resume keeps only the current rows: the stale ones run again
    done = M.resumed(str(rows), ms, "t", prof)
    assert {r["id"] for r in done} == {m.id for m in ms if m.function == "<module>"}
    assert "4 stale rows run again" in capsys.readouterr().err
    prof.registry.write_text('{"id": 0}\n', encoding="utf-8")
    assert M.main(["--list"], prof) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "ids.jsonl: line 1: not a registry entry" in err


def test_keys_made_on_a_branch_without_the_registry_translate_to_todays_names(edited):
    # the branch's tree is the edited one, enumerated by position (no registry); today's
    # tree is the same after the merge, enumerated with the registry
    names = I.translate_tree(edited, edited.package)
    branch = M.enumerate_mutants(dataclasses.replace(edited, registry=None))
    today = {m.key(): m for m in M.enumerate_mutants(edited)}
    base = {m.key(): m for m in R.enumerate_mutants()}
    assert set(names) == {m.location_key() for m in branch} and None not in names.values()
    shifted = [m for m in branch if m.file == "integrator.py" and m.location_key() not in base]
    assert shifted  # the branch's integrator.py keys are not the published ones ...
    for m in shifted:  # ... and translate to the published name of the same point
        i, name = names[m.location_key()]
        t = today[name]
        assert (t.id, t.line, t.col, t.kind, t.before) == (i, m.line, m.col, m.kind, m.before)
        assert name in base or t.id >= len(base)
    row = {"id": shifted[0].id, "key": shifted[0].location_key(), "status": "killed"}
    (got,) = I.translate_rows([row], names)
    assert got["key"] == names[row["key"]][1] and got["ran_as"] == [row["id"], row["key"]]


def test_check_names_what_a_published_key_names_after_an_edit(edited):
    base = R.enumerate_mutants()
    in_pixels = next(m for m in base if m.scope == "Integrator.render_pixels")
    elsewhere = next(m for m in base if m.file == "camera.py")
    branch = {m.key(): m for m in M.enumerate_mutants(edited)}
    shifted = branch[in_pixels.key()].location_key()  # its key on a registry-less branch
    got = I.check(edited, dict.fromkeys([in_pixels.key(), elsewhere.key(), shifted,
                                         "integrator.py:1:0-1:1:binop:Add->Sub#0"], "t"))
    assert set(got["today"]) >= {in_pixels.key(), elsewhere.key()}
    assert got["changed"] == [in_pixels.key()]  # its verdict was argued on older code
    assert "integrator.py:1:0-1:1:binop:Add->Sub#0" in got["unknown"]
    assert shifted in got["unknown"] + got["ambiguous"]
