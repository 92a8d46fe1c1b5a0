"""Reports of two real runs (a passing implementation, a failing negative control), made once,
and a headless Chromium to open them in."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from optics_checks.cli import main

#: A fast selection with a vector group, a statistical check and render checks.
ONLY = "reflection,tir,sampling_moments,render_shadow_filter_product,render_light_total"

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync")


def _run(tmp: Path, impl: str) -> dict:
    out = {"dir": tmp / "report", "junit": tmp / "junit.xml", "json": tmp / "run.json"}
    out["status"] = main(["run", "--impl", impl, "--only", ONLY, "--report", str(out["dir"]),
                          "--junit", str(out["junit"]), "--json", str(out["json"])])
    out["record"] = json.loads(out["json"].read_text(encoding="utf-8"))
    return out


@pytest.fixture(scope="session")
def passing_run(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("pass"), "reference")


@pytest.fixture(scope="session")
def failing_run(tmp_path_factory):
    # flipped left-right: render_shadow_filter_product must fail, the vector checks pass
    return _run(tmp_path_factory.mktemp("fail"), "optics_checks.controls:MirroredCamera")


@pytest.fixture(scope="session")
def chromium(tmp_path_factory):
    """``chromium(args...) -> CompletedProcess``: Debian's chromium, headless, fresh profile."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("chromium is not installed (scripts/test.sh installs it as root: "
                    "apt-get install -y chromium)")

    def run(*args: str, timeout: float = 90.0) -> subprocess.CompletedProcess:
        profile = tmp_path_factory.mktemp("chromium-profile")
        return subprocess.run([exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=timeout, check=True)

    return run
