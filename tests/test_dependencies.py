"""Declared dependency floors are real: the code runs on them.

``scripts/test.sh`` (CI) reinstalls the declared mpmath floor exactly, checks that it is
what Python imports, and reruns this module and the tests that use mpmath: a green CI
proves the floor.
"""

from __future__ import annotations

import inspect
import re
import tomllib
from pathlib import Path

import mpmath

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def _floor(name: str) -> tuple[int, ...]:
    deps = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["project"]["dependencies"]
    for d in deps:
        m = re.fullmatch(rf"{name}>=([0-9.]+)", d.replace(" ", ""))
        if m:
            return tuple(int(x) for x in m.group(1).split("."))
    raise AssertionError(f"no {name}>= floor in pyproject.toml")


def _version(v: str) -> tuple[int, ...]:
    return tuple(int(x) for x in re.findall(r"\d+", v)[:3])


def test_mpmath_has_what_the_stability_oracle_uses():
    # optics_checks/stability/oracle.py calls polyroots(..., asc=True): new in mpmath 1.4
    assert "asc" in inspect.signature(mpmath.polyroots).parameters
    assert _version(mpmath.__version__) >= _floor("mpmath")


def test_mpmath_floor_is_at_least_the_first_release_with_asc():
    assert _floor("mpmath") >= (1, 4)
