"""The function profile's sampler draws each file from its own stream: editing one file
re-draws only that file's mutants (the shared stream of mutation_render.py re-drew every
later file)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def mutation():
    path = ROOT / "benchmarks" / "mutation.py"
    spec = importlib.util.spec_from_file_location("benchmarks_mutation_pf", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["benchmarks_mutation_pf"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def _files(pkg: Path, first: str) -> None:
    pkg.mkdir(exist_ok=True)
    (pkg / "a.py").write_text(first, encoding="utf-8")
    body = "".join(f"def g{i}(x, y):\n    return x * {i + 3} + y - {i + 7}\n\n\n"
                   for i in range(12))
    (pkg / "b.py").write_text(body, encoding="utf-8")
    (pkg / "c.py").write_text(body.replace("def g", "def h"), encoding="utf-8")


SHORT = "def f(a, b):\n    return a + b if a < b else a - b\n"
LONG = SHORT + "\n\ndef f2(a, b):\n    return a * b + 1 if a <= b else a / b - 2\n"


def _keys(mutation, prof, count, **kw):
    ms = mutation.enumerate_mutants(prof)
    sample = mutation.stratified_sample(ms, count, 5, prof.package, **kw)
    return ms, {f: {m.key() for m in sample if m.file == f} for f in prof.files}


def test_editing_one_file_redraws_only_that_file(mutation, tmp_path):
    pkg = tmp_path / "toy"
    prof = mutation.Profile("toy", pkg, ("a.py", "b.py", "c.py"), killer=("-c", "pass"),
                            snapshot=())
    _files(pkg, SHORT)
    ms0, before = _keys(mutation, prof, 12, per_file=True)
    _files(pkg, LONG)  # a.py gains points: every later id shifts
    ms1, after = _keys(mutation, prof, 12, per_file=True)
    assert len(ms1) > len(ms0)
    for f in ("b.py", "c.py"):
        n0 = len(before[f])
        n1 = len(after[f])
        # a file keeps its draws: the same keys where its share is the same, else its
        # first draws (the shares follow the point counts, by largest remainders)
        assert (before[f] <= after[f]) if n1 >= n0 else (after[f] <= before[f]), f
    # and with one stream shared in file order the later files are re-drawn
    _files(pkg, SHORT)
    _, shared0 = _keys(mutation, prof, 12)
    _files(pkg, LONG)
    _, shared1 = _keys(mutation, prof, 12)
    assert any(not (shared0[f] <= shared1[f] or shared1[f] <= shared0[f])
               for f in ("b.py", "c.py"))


def test_the_per_file_draw_is_seeded_and_stratified(mutation, tmp_path):
    pkg = tmp_path / "toy"
    prof = mutation.Profile("toy", pkg, ("a.py", "b.py", "c.py"), killer=("-c", "pass"),
                            snapshot=())
    _files(pkg, LONG)
    ms = mutation.enumerate_mutants(prof)
    one = mutation.stratified_sample(ms, 12, 5, pkg, per_file=True)
    assert one == mutation.stratified_sample(ms, 12, 5, pkg, per_file=True)
    assert one != mutation.stratified_sample(ms, 12, 6, pkg, per_file=True)
    for f in prof.files:
        share = sum(m.file == f for m in one)
        assert abs(share - 12 * sum(m.file == f for m in ms) / len(ms)) < 1
    srcs = [mutation.mutated_source(m, pkg) for m in one]
    assert len(set(srcs)) == len(srcs)


@pytest.mark.slow  # a real mutation CLI run
def test_the_cli_uses_the_per_file_stream_and_keeps_the_shared_one(tmp_path):
    cmd = [sys.executable, str(ROOT / "benchmarks" / "mutation.py"), "--list", "--max", "20",
           "--seed", "13"]
    per = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    shared = subprocess.run(cmd + ["--shared-stream"], capture_output=True, text=True,
                            check=True).stdout
    assert per.splitlines()[-1] == shared.splitlines()[-1]  # "20 of N mutation points"
    assert per != shared
