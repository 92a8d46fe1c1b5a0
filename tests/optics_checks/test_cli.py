import json
import subprocess
import sys

import pytest

from optics_checks.cli import main


def test_list_describes_every_check(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "sampling_chi2" in out and "requires: sample_sphere" in out


def test_run_reference_passes_and_writes_json(tmp_path, capsys):
    path = tmp_path / "r.json"
    assert main(["run", "--impl", "reference", "--only", "reflection,tir", "--json",
                 str(path)]) == 0
    out = capsys.readouterr().out
    assert "reflection_angle" in out and "snell_law" not in out
    data = json.loads(path.read_text())
    assert data["implementation"] == "reference_tracer"
    assert {r["name"] for r in data["results"]} >= {"reflection_angle", "tir_condition"}


@pytest.mark.slow
def test_failing_implementation_exits_1(capsys):
    assert main(["run", "--impl", "optics_checks.controls:SchlickFresnel", "--only",
                 "energy"]) == 1
    assert "FAILED" in capsys.readouterr().out


def test_bad_impl_exits_2_with_a_message(capsys):
    assert main(["run", "--impl", "no_such_pkg.mod:obj"]) == 2
    err = capsys.readouterr().err
    assert "bad --impl 'no_such_pkg.mod:obj'" in err and "Traceback" not in err


def test_unknown_only_exits_2(capsys):
    assert main(["run", "--impl", "reference", "--only", "nonsense"]) == 2
    assert "unknown check or group 'nonsense'" in capsys.readouterr().err


def test_module_entry_point_reports_bad_impl_without_traceback():
    proc = subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl", "nope:x"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "cannot import module 'nope'" in proc.stderr and "Traceback" not in proc.stderr
