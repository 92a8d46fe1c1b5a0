"""The mutation tool's mutants are real single-point changes; the benchmarks reject bad
arguments with status 2 (the runs themselves are benchmarks, not tests)."""

from __future__ import annotations

import ast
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


def test_every_target_has_mutation_points_in_its_kernels(mutation):
    mutants = mutation.enumerate_mutants()
    files = {m.file for m in mutants}
    assert {"optics.py", "roots.py", "sampling.py", "vec.py", "lights/attenuation.py",
            "shapes/sphere.py", "shapes/torus.py"} <= files
    assert {m.function for m in mutants if m.file.startswith("shapes/")} == {"roots"}
    assert {m.kind for m in mutants} >= {"binop", "compare", "unary", "call", "where",
                                         "constant"}


def test_a_mutant_changes_exactly_its_own_node(mutation):
    mutants = mutation.enumerate_mutants()
    for m in random.Random(0).sample(mutants, 60):
        src = (mutation.PACKAGE / m.file).read_text(encoding="utf-8")
        before = ast.unparse(ast.parse(src))
        after = mutation.mutated_source(m)
        assert after != before
        ast.parse(after)
        changed = [a for a, b in zip(before.splitlines(), after.splitlines(), strict=True)
                   if a != b]
        assert len(changed) == 1, (m, changed)


def test_bad_arguments_exit_with_status_2(mutation, capsys):
    assert mutation.main(["--ids", "x"]) == 2
    assert "--ids must be integers" in capsys.readouterr().err
    power = _load("power")
    assert power.main(["--eps", "a,b"]) == 2
    assert "--eps" in capsys.readouterr().err
