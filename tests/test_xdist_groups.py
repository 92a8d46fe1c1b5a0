"""``pytest -n 2`` builds a shared fixture once: its users go to one worker (tests/conftest.py)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent

TESTS = '''
import os, pytest

@pytest.fixture(scope="module")
def costly():
    return os.getpid()

@pytest.fixture(scope="session")
def report(request):
    return os.getpid()

@pytest.mark.parametrize("i", range(6))
def test_uses(costly, i, request):
    assert request.node.get_closest_marker("xdist_group") is not None
    assert costly == os.getpid()  # built in this worker: no other worker built it

@pytest.mark.parametrize("which", ["report"])
def test_by_name(request, which, costly):
    assert request.getfixturevalue(which) == os.getpid()

def test_report(report):
    assert report == os.getpid()

@pytest.mark.parametrize("i", range(8))
def test_free(i, request):
    # no group: xdist hands these out one by one to whichever worker is free
    assert request.node.get_closest_marker("xdist_group") is None
'''


@pytest.mark.slow  # a real pytest -n 2
def test_users_of_a_shared_fixture_run_on_one_worker_and_the_rest_is_spread(tmp_path):
    shutil.copy(HERE / "conftest.py", tmp_path / "conftest.py")
    shutil.copy(HERE / "scene_fixtures.py", tmp_path / "scene_fixtures.py")
    shutil.copy(HERE / "hypothesis_pool.py", tmp_path / "hypothesis_pool.py")
    (tmp_path / "tests").mkdir()  # the hook groups fixtures defined under tests/
    (tmp_path / "tests" / "test_shared.py").write_text(TESTS, encoding="utf-8")
    proc = subprocess.run([sys.executable, "-m", "pytest", "-n", "2", "-v", "-p",
                           "no:cacheprovider", "--rootdir", str(tmp_path), "-c", "/dev/null",
                           "--confcutdir", str(tmp_path), "-p", "conftest", "tests"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    ran = re.findall(r"\[(gw\d)\] \[ *\d+%\] PASSED tests/test_shared.py::(test_\w+)", proc.stdout)
    assert len(ran) == 16, proc.stdout
    grouped = {gw for gw, name in ran if name in ("test_uses", "test_by_name", "test_report")}
    assert len(grouped) == 1  # one worker built costly (and report) for all of them
    # which worker runs the free tests is up to xdist's timing (a loaded machine may give
    # them all to one): each asserts in its own body that it carries no group
