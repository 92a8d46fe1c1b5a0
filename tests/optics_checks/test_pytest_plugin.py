"""The pytest plugin, exercised in a fresh pytest process (as another project's CI would)."""

import subprocess
import sys

import pytest


def _pytest(tmp_path, *args):
    (tmp_path / "test_local.py").write_text("def test_nothing():\n    pass\n")
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-rs",
                           *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)


@pytest.mark.slow  # a real pytest process
def test_plugin_is_inert_without_the_option(tmp_path):
    proc = _pytest(tmp_path)
    assert proc.returncode == 0
    assert "1 passed" in proc.stdout and "optics" not in proc.stdout


@pytest.mark.slow
def test_node_ids_have_a_path_and_junit_a_classname(tmp_path):
    # also: each check becomes a test item (the run below)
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
    # each check becomes a test item, run in the same pytest process as the local test
    proc = _pytest(tmp_path, "--optics-impl", "reference", "--optics-only",
                   "reflection,tir_condition", "--junitxml", str(tmp_path / "j.xml"),
                   "-k", "not tir", "-v")
    assert proc.returncode == 0 and "1 deselected" in proc.stdout, proc.stdout
    assert "optics-checks: reference_tracer" in proc.stdout
    assert "optics_checks/checks/reflection.py::reflection_angle PASSED" in proc.stdout
    assert "collected 7 items" in proc.stdout  # counted as collected, not added afterwards
    assert "6 passed" in proc.stdout  # 5 reflection checks + the local test
    cases = {c.get("name"): c.get("classname")
             for c in ET.parse(tmp_path / "j.xml").getroot().iter("testcase")}
    reflection = ("reflection_oracle", "reflection_angle", "reflection_coplanar",
                  "reflection_unit", "reflection_involution")
    assert cases == {"test_nothing": "test_local",
                     **dict.fromkeys(reflection, "optics_checks.checks.reflection")}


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


@pytest.mark.slow  # a real pytest process
def test_an_implementation_that_crashes_ends_one_item_not_pytest(tmp_path):
    # SIGSEGV on the first call, fine afterwards: pytest must live on, report the item as
    # failed with the reason, and run the next check in a fresh child
    (tmp_path / "crashes_once.py").write_text(
        "import os, signal\nimport numpy as np\n"
        "MARK = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'struck')\n"
        "def reflect(d, n):\n"
        "    if not os.path.exists(MARK):\n"
        "        open(MARK, 'w').close()\n"
        "        os.kill(os.getpid(), signal.SIGSEGV)\n"
        "    d, n = np.asarray(d), np.asarray(n)\n"
        "    return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n\n")
    proc = _pytest(tmp_path, "--optics-impl", "crashes_once", "--optics-only",
                   "reflection_angle,reflection_unit", "-v")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "reflection.py::reflection_angle FAILED" in proc.stdout
    assert "reflection.py::reflection_unit PASSED" in proc.stdout
    assert "killed by SIGSEGV" in proc.stdout
    assert "1 failed, 2 passed" in proc.stdout
    assert "INTERNALERROR" not in proc.stdout + proc.stderr
