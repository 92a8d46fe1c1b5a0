"""The pytest plugin, exercised in a fresh pytest process (as another project's CI would)."""

import subprocess
import sys

import pytest


def _pytest(tmp_path, *args):
    (tmp_path / "test_local.py").write_text("def test_nothing():\n    pass\n")
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-rs",
                           *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)


def test_plugin_is_inert_without_the_option(tmp_path):
    proc = _pytest(tmp_path)
    assert proc.returncode == 0
    assert "1 passed" in proc.stdout and "optics" not in proc.stdout


@pytest.mark.slow
def test_each_check_becomes_a_test_item(tmp_path):
    proc = _pytest(tmp_path, "--optics-impl", "reference", "--optics-only", "reflection", "-v")
    assert proc.returncode == 0, proc.stdout
    assert "optics-checks: reference_tracer" in proc.stdout
    assert "optics_checks/checks/reflection.py::reflection_angle PASSED" in proc.stdout
    assert "collected 6 items" in proc.stdout  # counted as collected, not added afterwards
    assert "6 passed" in proc.stdout  # 5 checks (reflection_oracle added) + the local test


def test_node_ids_have_a_path_and_junit_a_classname(tmp_path):
    import xml.etree.ElementTree as ET

    proc = _pytest(tmp_path, "--optics-impl", "reference", "--optics-only",
                   "reflection_unit,tir_condition", "--junitxml", str(tmp_path / "j.xml"),
                   "--collect-only", "-q")
    assert proc.returncode == 0, proc.stdout
    ids = [line for line in proc.stdout.splitlines() if "::" in line]
    assert ids == ["test_local.py::test_nothing",
                   "optics_checks/checks/reflection.py::reflection_unit",
                   "optics_checks/checks/refraction.py::tir_condition"]
    assert "3 tests collected" in proc.stdout
    proc = _pytest(tmp_path, "--optics-impl", "reference", "--optics-only",
                   "reflection_unit,tir_condition", "--junitxml", str(tmp_path / "j.xml"),
                   "-k", "not tir")
    assert proc.returncode == 0 and "1 deselected" in proc.stdout, proc.stdout
    cases = {c.get("name"): c.get("classname")
             for c in ET.parse(tmp_path / "j.xml").getroot().iter("testcase")}
    assert cases == {"test_nothing": "test_local",
                     "reflection_unit": "optics_checks.checks.reflection"}


@pytest.mark.slow
def test_failures_and_skips_are_reported(tmp_path):
    proc = _pytest(tmp_path, "--optics-impl", "optics_checks.controls:SchlickFresnel",
                   "--optics-only", "fresnel_golden,render_light_total,reflection_unit")
    assert proc.returncode == 1
    assert "fresnel_golden failed" in proc.stdout and "counterexample" in proc.stdout
    assert ("reproduce: optics-checks run --impl optics_checks.controls:SchlickFresnel "
            "--only fresnel_golden") in proc.stdout
    assert "np.float64" not in proc.stdout
    proc = _pytest(tmp_path, "--optics-impl", "optics_checks.controls:Float32Implementation",
                   "--optics-only", "render_light_total")
    assert proc.returncode == 0 and "1 skipped" in proc.stdout
    assert "lacks render" in proc.stdout


def test_bad_impl_is_a_usage_error(tmp_path):
    proc = _pytest(tmp_path, "--optics-impl", "no_such_module:x")
    assert proc.returncode == 4
    assert "bad --optics-impl" in proc.stderr and "cannot import module" in proc.stderr
