"""A check module as of an earlier git revision, loaded beside the current one.

Used by the side-by-side cost benchmarks (``render_oracle_cost.py``, ``area_light_cost.py``):
the old module is compiled from ``git show REV:PATH`` under a private name, with its
``@check`` registration left out, so both versions run in one process on the same inputs.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from unittest import mock

ROOT = Path(__file__).resolve().parents[1]


def load_revision(rev: str, module: str) -> ModuleType:
    """``optics_checks.checks.<module>`` as of ``rev``, its ``@check`` registration left out."""
    from optics_checks import registry

    path = f"optics_checks/checks/{module}.py"
    src = subprocess.run(["git", "show", f"{rev}:{path}"], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    spec = importlib.util.spec_from_loader(f"optics_checks.checks._{module}_old", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "optics_checks.checks"
    sys.modules[spec.name] = mod
    with mock.patch.object(registry, "check", lambda *a, **k: (lambda f: f)):
        exec(compile(src, f"{module}@{rev}", "exec"), mod.__dict__)
    return mod
