"""The README's generated sections match the files that own them."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_readme_sections_are_up_to_date():
    path = ROOT / "scripts" / "build_readme.py"
    spec = importlib.util.spec_from_file_location("build_readme", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert mod.PATTERN.search(text), "README.md has no include sections"
    assert mod.build(text) == text, "README.md is out of date: run python scripts/build_readme.py"


def test_readme_test_command_is_what_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "bash scripts/test.sh" in ci
    assert "bash scripts/test.sh" in (ROOT / "README.md").read_text()
