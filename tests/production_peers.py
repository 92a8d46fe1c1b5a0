"""The rule for tests that render with Cycles or LuxCore: skip where the extra is absent,
fail under CI (``CI=true``), where scripts/test.sh installs both."""

from __future__ import annotations

import importlib
import os
from types import ModuleType

import pytest

from optics_checks.adapters.child_render import peer_python

PEERS = {"cycles": "bpy", "luxcore": "pyluxcore"}


def peer_module(peer: str) -> ModuleType:
    """The adapter module of ``peer`` (``cycles`` or ``luxcore``), or skip / fail."""
    package = PEERS[peer]
    # find_spec, not import: the renderers' native libraries never load into this
    # process (optics_checks/adapters/child_render.py says why)
    try:  # this Python, or the one OPTICS_CHECKS_PEER_PYTHON names (numpy < 2 for bpy)
        peer_python(package)
    except ImportError:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI installs the [{peer}] extra (scripts/test.sh), but {package} "
                        "is missing")
        pytest.skip(f"{package} is the optional extra [{peer}]: pip install -e '.[{peer}]'")
    return importlib.import_module(f"optics_checks.adapters.{peer}")
