"""``optics-checks run --fail-fast`` stops at the first failing check; ``--first`` runs the
named checks first. Both only change how much runs, never a verdict."""

import json

import pytest

from optics_checks.cli import main

SCHLICK = "optics_checks.controls:SchlickFresnel"  # fails fresnel_golden, _energy, …


def _names(path):
    return [r["name"] for r in json.loads(path.read_text())["results"]]


def test_fail_fast_stops_at_the_first_failure(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["run", "--impl", SCHLICK, "--only", "reflection_unit,fresnel_golden,"
                 "fresnel_energy,tir_condition", "--fail-fast", "--json", str(out)]) == 1
    err = capsys.readouterr().err
    # registry order: reflection_unit, tir_condition pass, fresnel_golden fails, the last
    # never runs
    assert _names(out) == ["reflection_unit", "tir_condition", "fresnel_golden"]
    assert "--fail-fast: stopped after fresnel_golden (failed); 1 checks not run" in err
    assert "--fail-fast" in json.loads(out.read_text())["command"]


@pytest.mark.slow  # real runs
def test_without_fail_fast_every_check_runs(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["run", "--impl", SCHLICK, "--only", "reflection_unit,fresnel_golden,"
                 "fresnel_energy,tir_condition", "--json", str(out)]) == 1
    assert _names(out) == ["reflection_unit", "tir_condition", "fresnel_golden",
                           "fresnel_energy"]


@pytest.mark.slow  # real runs
def test_first_runs_named_checks_first_and_fail_fast_stops_there(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["run", "--impl", SCHLICK, "--only", "reflection_unit,fresnel_golden,"
                 "fresnel_energy,tir_condition", "--first", "fresnel_energy",
                 "--fail-fast", "--json", str(out)]) == 1
    assert _names(out) == ["fresnel_energy"]


def test_passing_run_is_the_same_with_fail_fast(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["run", "--impl", "reference", "--only", "reflection_unit,tir_condition",
                 "--first", "tir_condition", "--fail-fast", "--json", str(out)]) == 0
    assert _names(out) == ["tir_condition", "reflection_unit"]


def test_unknown_first_exits_2(capsys):
    assert main(["run", "--impl", "reference", "--first", "nonsense"]) == 2
    assert "nonsense" in capsys.readouterr().err
