"""The render mutation samples of 80, 120 and 160 (seed 23) nest, and the 80 are the ones
published (docs/data/mutation-render.json), so the larger samples were run as the smaller
one plus the new mutants only (docs/render-checks.md, "Rule coverage")."""

from __future__ import annotations

import dataclasses
import io
import json
import subprocess
import tarfile
from pathlib import Path

import pytest

from benchmarks import mutation, mutation_ids
from benchmarks import mutation_render as mr

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


#: The tree the samples were drawn on: since the id registry (docs/function-checks.md §4)
#: an edit of a tracer file keeps every published id, but a new draw over today's points
#: is another sample, so the draws are reproduced on the registration's tree.
DRAWN_AT = "056f94d"


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """The render profile's mutants on the package of :data:`DRAWN_AT` (from git), in
    that tree's numbering, and that package; skipped where the history is not there."""
    root = Path(__file__).resolve().parents[2]
    tmp = tmp_path_factory.mktemp("drawn")
    try:
        tar = subprocess.run(["git", "-C", str(root), "archive", DRAWN_AT, "reference_tracer"],
                             capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip(f"the tree the samples were drawn on ({DRAWN_AT}) is not in this clone's "
                    "history (a shallow clone)")
    tarfile.open(fileobj=io.BytesIO(tar)).extractall(tmp, filter="data")
    pkg = tmp / "reference_tracer"
    files = tuple(f for f in mr.PROFILE.files if (pkg / f).is_file())
    prof = dataclasses.replace(mr.PROFILE, package=pkg, files=files, registry=None)
    return mutation.enumerate_mutants(prof), pkg


def _draw(drawn, n):
    ms, pkg = drawn
    return {m.id for m in mutation.stratified_sample(ms, n, 23, pkg, minimum=1)}


@pytest.mark.slow  # the sampler renders every candidate's source: ~1 min
def test_the_published_samples_nest_and_the_80_are_the_published_ones(drawn):
    ms, _ = drawn
    ids = {n: _draw(drawn, n) for n in (80, 120, 160)}
    assert len(ids[80]) == 80 and len(ids[120]) == 120 and len(ids[160]) == 160
    assert ids[80] < ids[120] < ids[160]
    old = json.loads((DATA / "mutation-render.json").read_text(encoding="utf-8"))
    keys = {m.id: m.key() for m in ms}
    assert {r["id"] for r in old["results"]} == ids[80]
    assert all(keys[r["id"]] == r["key"] for r in old["results"])
    # and today's enumeration names every one of them the same (the registry)
    today = {m.id: m.key() for m in mr.enumerate_mutants()}
    retired = {e["id"] for e in mutation_ids.load(mr.PROFILE.registry)} - set(today)
    assert all(today[r["id"]] == r["key"] for r in old["results"] if r["id"] not in retired)


@pytest.mark.slow
def test_the_160_file_holds_the_160_with_a_verdict_for_every_survivor(drawn):
    data = json.loads((DATA / "mutation-render-160.json").read_text(encoding="utf-8"))
    assert {r["id"] for r in data["results"]} == _draw(drawn, 160)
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
