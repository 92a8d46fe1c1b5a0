"""The render mutation samples of 80, 120 and 160 (seed 23) nest, and the 80 are the ones
published (docs/data/mutation-render.json), so the larger samples were run as the smaller
one plus the new mutants only (docs/render-checks.md, "Rule coverage")."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from benchmarks import mutation_render as mr

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


@pytest.mark.slow  # the sampler renders every candidate's source: ~1 min
def test_the_published_samples_nest_and_the_80_are_the_published_ones():
    ms = mr.enumerate_mutants()
    ids = {n: {m.id for m in mr.stratified(ms, n, 23)} for n in (80, 120, 160)}
    assert len(ids[80]) == 80 and len(ids[120]) == 120 and len(ids[160]) == 160
    assert ids[80] < ids[120] < ids[160]
    old = json.loads((DATA / "mutation-render.json").read_text(encoding="utf-8"))
    keys = {m.id: m.key() for m in ms}
    assert {r["id"] for r in old["results"]} == ids[80]
    assert all(keys[r["id"]] == r["key"] for r in old["results"])


@pytest.mark.slow
def test_the_160_file_holds_the_160_with_a_verdict_for_every_survivor():
    data = json.loads((DATA / "mutation-render-160.json").read_text(encoding="utf-8"))
    ms = mr.enumerate_mutants()
    assert {r["id"] for r in data["results"]} == {m.id for m in mr.stratified(ms, 160, 23)}
    survivors = [r for r in data["results"] if r["status"] == "survived"]
    assert all(r["verdict"] in ("equivalent", "accuracy", "validation", "live")
               for r in survivors)
    assert all(r["reason"] for r in survivors if r["verdict"] != "live")
    recomputed = mr.score(data["results"])
    # the 160 ran with the whole killer, before the score counted "not covered" survivors
    # (benchmarks/mutation_coverage.py): none of its rows can be one
    assert recomputed.pop("not_covered") == 0
    assert data["summary"].pop("not_covered", 0) == 0
    assert data["summary"] == recomputed
