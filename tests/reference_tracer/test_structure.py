"""The tracer core stays readable: short functions in the integrator and the world (issue 15)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import reference_tracer

PKG = Path(reference_tracer.__file__).parent
MAX_LINES = 60


@pytest.mark.parametrize("module", ["integrator.py", "world.py", "shadows.py", "hits.py"])
def test_no_function_over_60_lines(module):
    tree = ast.parse((PKG / module).read_text(encoding="utf-8"))
    long = {n.name: n.end_lineno - n.lineno + 1 for n in ast.walk(tree)
            if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)
            and n.end_lineno - n.lineno + 1 > MAX_LINES}
    assert not long, long

