"""Derandomized hypothesis tests draw the same examples whatever ran before them."""

from __future__ import annotations

import sys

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
