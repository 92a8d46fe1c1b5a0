"""Fixtures for the render-level checks: POV-Ray (skipped with the install hint if absent)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def povray():
    from reference_tracer.povray.run import INSTALL_HINT, povray_available

    if not povray_available():
        pytest.skip(INSTALL_HINT)
    from optics_checks.adapters.povray import PovrayAdapter

    return PovrayAdapter()
