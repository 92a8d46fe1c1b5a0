"""Derandomized hypothesis tests draw the same examples whatever ran before them."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis_pool import PROJECT_PACKAGES, project_modules


def test_every_project_module_is_imported_before_any_test():
    """Hypothesis draws constants from the local modules in ``sys.modules`` at each draw;
    one imported mid-session (a check's lazily imported adapter, say) would change the
    examples of every later test in that process."""
    missing = [m for m in project_modules() if m not in sys.modules]
    assert not missing, missing


def test_the_pool_lists_every_package_and_no_command():
    names = project_modules()
    assert set(PROJECT_PACKAGES) <= set(names)
    assert "optics_checks.adapters.mitsuba" in names  # imported lazily by the checks
    assert not [n for n in names if n.endswith("__main__")]


def test_a_module_written_to_a_temporary_directory_is_forgotten(tmp_path, monkeypatch):
    """A test's own temporary module is dropped when the test ends (here called by hand);
    the project's modules and the environment's are kept even when the checkout or the
    virtual environment lies under the temporary root."""
    import importlib

    from hypothesis_pool import drop_temporary_modules, kept_roots

    (tmp_path / "zz_pool_probe.py").write_text("PROBE = 987654321\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    before = set(sys.modules) - {"zz_pool_probe"}
    importlib.import_module("zz_pool_probe")
    import hypothesis_pool

    roots = (tmp_path.resolve(),)
    assert drop_temporary_modules(before | {"hypothesis_pool"}, roots, kept_roots()) == [
        "zz_pool_probe"]
    assert "zz_pool_probe" not in sys.modules
    # the same module under a kept root survives; one imported before is never touched
    importlib.import_module("zz_pool_probe")
    assert drop_temporary_modules(before, roots, (tmp_path.resolve(),)) == []
    assert drop_temporary_modules(set(sys.modules), roots) == []
    del sys.modules["zz_pool_probe"]
    # a checkout under the temporary root: its modules are kept
    checkout = (kept_roots()[0],)
    assert hypothesis_pool.is_temporary(hypothesis_pool, checkout) is True
    assert hypothesis_pool.is_temporary(hypothesis_pool, checkout, kept_roots()) is False


ORDER_TESTS = '''
import importlib, sys, tempfile
from pathlib import Path

def test_writes_and_imports_a_module(monkeypatch):
    where = Path(tempfile.mkdtemp())
    (where / "zz_written.py").write_text("CONSTANT = 424242424242\\n")
    monkeypatch.syspath_prepend(str(where))
    assert importlib.import_module("zz_written").CONSTANT == 424242424242

def test_the_next_test_does_not_see_it():
    assert "zz_written" not in sys.modules
'''


@pytest.mark.slow  # a real pytest session
def test_the_suites_hook_forgets_a_tests_temporary_module(tmp_path):
    """The conftest's hook, in a session of its own: a module one test wrote and imported
    is gone from ``sys.modules`` when the next test starts (without the hook the second
    test fails)."""
    import shutil
    import subprocess

    here = Path(__file__).resolve().parent
    for name in ("conftest.py", "scene_fixtures.py", "hypothesis_pool.py"):
        shutil.copy(here / name, tmp_path / name)
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "test_order.py").write_text(ORDER_TESTS, encoding="utf-8")
    proc = subprocess.run([sys.executable, "-m", "pytest", "-p", "no:xdist", "-p",
                           "no:cacheprovider", "-q", "--rootdir", str(tmp_path), "-c",
                           "/dev/null", "--confcutdir", str(tmp_path), "-p", "conftest",
                           "tests"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120, env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "2 passed" in proc.stdout, proc.stdout
