"""Fixtures for the optics_checks tests: the reference adapter and its full results (once)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def reference():
    from optics_checks.adapters.reference import ReferenceAdapter

    return ReferenceAdapter()


@pytest.fixture(scope="session")
def reference_results(reference):
    from optics_checks import run_checks

    return {r.name: r for r in run_checks(reference)}
