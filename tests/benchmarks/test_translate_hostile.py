"""benchmarks/translate_hostile.py: its count on a few scenes, and bad arguments."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location(
        "translate_hostile", ROOT / "benchmarks" / "translate_hostile.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_refused_scene_is_the_loaders_value_error(capsys):
    assert _script().main(["--scenes", "12", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert "12 scenes the loader refuses (hostile,gate edits, seed 3)" in out
    assert "value_error: 12 (12 with the loader's message)" in out


@pytest.mark.parametrize(("argv", "says"), [
    (["--scenes", "0"], "--scenes must be from 1 to 100,000 (got 0)"),
    (["--scenes", "-5"], "--scenes must be from 1 to 100,000 (got -5)"),
    (["--scenes", "10000000"], "--scenes must be from 1 to 100,000 (got 10000000)"),
    (["--scenes", "many"], "--scenes must be an integer (got 'many')"),
    (["--seed", "-1"], "--seed must be from 0 to"),
    (["--sources", "hostile,nope"], "--sources must be hostile, gate or both, "
                                    "comma-separated (got 'nope')"),
    (["--sources", ""], "--sources must be hostile, gate or both"),
])
def test_a_bad_argument_is_one_line_and_status_2(argv, says, capsys):
    assert _script().main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and says in captured.err, captured.err
