"""The mutation tool's mutants are real single-point changes; the benchmarks reject bad
arguments with status 2 (the runs themselves are benchmarks, not tests)."""

from __future__ import annotations

import ast
import dataclasses
import importlib.util
import random
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _load(name: str):
    path = ROOT / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"benchmarks_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[f"benchmarks_{name}"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def mutation():
    return _load("mutation")


def test_every_target_file_is_mutated_whole(mutation):
    mutants = mutation.enumerate_mutants()
    files = {m.file for m in mutants}
    assert {"optics.py", "roots.py", "sampling.py", "vec.py", "lights/attenuation.py",
            "shapes/sphere.py", "shapes/torus.py"} <= files
    torus = {m.function for m in mutants if m.file == "shapes/torus.py"}
    assert {"roots", "occludes", "clears", "<module>"} <= torus  # shortcuts and constants
    assert {m.kind for m in mutants} >= {"binop", "compare", "unary", "call", "where",
                                         "constant", "dropcall"}
    assert len({m.key() for m in mutants}) == len(mutants)  # every node once


@pytest.mark.slow
def test_a_mutant_changes_exactly_its_own_node(mutation):
    mutants = mutation.enumerate_mutants()
    kept, _ = mutation.distinct(random.Random(0).sample(mutants, 60))
    for m in kept:
        src = (mutation.PACKAGE / m.file).read_text(encoding="utf-8")
        before = ast.unparse(ast.parse(src))
        after = mutation.mutated_source(m)
        assert after != before
        ast.parse(after)
        changed = [a for a, b in zip(before.splitlines(), after.splitlines(), strict=True)
                   if a != b]
        assert len(changed) == 1, (m, changed)


@pytest.fixture()
def toy(mutation, tmp_path):
    pkg = tmp_path / "toy"
    pkg.mkdir()
    (pkg / "a.py").write_text('"""Doc."""\nK = 2.0\n\n\ndef f(a, b, c):\n'
                              '    return a + b + c if 0 < a <= b else abs(a - b)\n',
                              encoding="utf-8")
    (pkg / "b.py").write_text("def g(x):\n    return x * 3\n", encoding="utf-8")
    return mutation.Profile("toy", pkg, ("a.py", "b.py"), killer=("-c", "pass"), snapshot=())


def test_every_position_of_a_chain_is_its_own_mutant(mutation, toy):
    ms = mutation.enumerate_mutants(toy)
    adds = [m for m in ms if m.kind == "binop" and m.before == "Add"]
    srcs = {mutation.mutated_source(m, toy.package) for m in adds}
    assert len(adds) == 2 and len(srcs) == 2  # (a + b) + c: outer and inner
    assert any("a - b + c" in s for s in srcs) and any("a + b - c" in s for s in srcs)
    cmp = [mutation.mutated_source(m, toy.package) for m in ms if m.kind == "compare"]
    assert {"0 <= a <= b", "0 < a < b"} <= {s.split("if ")[1].split(" else")[0] for s in cmp}
    assert any("K = 1.0" in mutation.mutated_source(m, toy.package) for m in ms)  # constants
    assert any("else a - b" in mutation.mutated_source(m, toy.package) for m in ms)  # abs
    assert not any(m.line == 1 for m in ms)  # the docstring is not mutated


def test_a_mutant_in_a_decorator_or_a_nested_def_is_applied(mutation, tmp_path):
    """mutated_source skips subtrees whose lines cannot hold the mutant: a decorator lies
    above its def's first line, so it must still be reached."""
    pkg = tmp_path / "deco"
    pkg.mkdir()
    (pkg / "c.py").write_text("import functools\n\n\n@functools.lru_cache(maxsize=2 + 1)\n"
                              "def h(x):\n    def inner(y):\n        return y - 1\n"
                              "    return inner(x) * 2\n", encoding="utf-8")
    prof = mutation.Profile("deco", pkg, ("c.py",), killer=("-c", "pass"), snapshot=())
    ms = mutation.enumerate_mutants(prof)
    srcs = {mutation.mutated_source(m, pkg) for m in ms}
    assert any("maxsize=2 - 1" in s for s in srcs)  # in the decorator, above `def h`
    assert any("return y + 1" in s for s in srcs)  # in a nested def
    assert any("inner(x) / 2" in s for s in srcs)
    assert len(srcs) == len(ms)  # each applied, each different


def test_the_sample_is_stratified_by_file_and_distinct(mutation, toy):
    ms = mutation.enumerate_mutants(toy)
    n_a = sum(m.file == "a.py" for m in ms)
    sample = mutation.stratified_sample(ms, 4, 1, toy.package)
    assert len(sample) == 4
    share = sum(m.file == "a.py" for m in sample)
    assert abs(share - 4 * n_a / len(ms)) < 1
    srcs = [mutation.mutated_source(m, toy.package) for m in sample]
    assert len(set(srcs)) == len(srcs)


def test_a_minimum_share_reaches_every_file(mutation, toy):
    ms = mutation.enumerate_mutants(toy)
    assert {m.file for m in mutation.stratified_sample(ms, 2, 1, toy.package)} == {"a.py"}
    sample = mutation.stratified_sample(ms, 2, 1, toy.package, minimum=1)
    assert sorted(m.file for m in sample) == ["a.py", "b.py"]


def test_excluded_functions_are_skipped_whole(mutation, toy):
    (toy.package / "c.py").write_text("def f(x):\n    def inner(y):\n        return y + 1\n"
                                      "    return inner(x) * 2\n\n\ndef h(x):\n"
                                      "    return x - 1\n", encoding="utf-8")
    prof = dataclasses.replace(toy, files=("c.py",))
    assert {m.function for m in mutation.enumerate_mutants(prof)} == {"f", "inner", "h"}
    prof = dataclasses.replace(prof, exclude=frozenset({"f"}))
    assert {m.function for m in mutation.enumerate_mutants(prof)} == {"h"}  # inner too


def test_the_score_excludes_only_equivalent_mutants(mutation):
    rows = ([{"status": "killed", "verdict": ""}] * 95
            + [{"status": "survived", "verdict": "equivalent"}] * 3
            + [{"status": "survived", "verdict": "accuracy"}] * 2
            + [{"status": "survived", "verdict": "live"}] * 3)
    sc = mutation.score(rows)
    assert sc["denominator"] == 100 and sc["score"] == 0.95
    assert sc["accuracy_only"] == 2 and sc["live"] == 3
    assert 0.88 < sc["ci95"][0] < 0.95 < sc["ci95"][1] < 0.99


def test_a_toy_profile_runs_end_to_end(mutation, toy, capsys):
    ms = mutation.enumerate_mutants(toy)
    assert mutation.run_profile(toy, ms[:1], 30, len(ms)) == 0
    assert "survived" in capsys.readouterr().out  # "pass" kills nothing


def test_bad_arguments_exit_with_status_2(mutation, capsys):
    assert mutation.main(["--ids", "x"]) == 2
    assert "--ids must be integers" in capsys.readouterr().err
    power = _load("power")
    assert power.main(["--eps", "a,b"]) == 2
    assert "--eps" in capsys.readouterr().err
