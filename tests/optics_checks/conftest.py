"""Fixtures for the optics_checks tests: the reference adapter and its full results (once)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def reference():
    from optics_checks.adapters.reference import ReferenceAdapter

    return ReferenceAdapter()


@pytest.fixture(scope="session")
def verdict_memo():
    """This test process's :class:`~optics_checks.memo.VerdictMemo`: the negative controls of
    the render group pass it, so a check whose whole exchange with a control replays
    bit-identical to one recorded in an earlier run (of the reference or another control)
    gives that run's outcome without its analysis (tests/optics_checks/test_memo.py).

    While it runs a check, the implementation's renders also go through this process's
    :class:`render_shortcut.RenderShortcut`: a control's render of a scene whose recorded
    reference execution never ran a function the control rebinds is that recording's bits
    (tests/optics_checks/test_render_shortcut.py)."""
    from render_shortcut import RenderShortcut, ShortcutMemo

    return ShortcutMemo(RenderShortcut())


@pytest.fixture(scope="session")
def reference_quartic_corpus(reference):
    """``roots_quartic_corpus`` on the float64 reference, run once per test process: the
    quick tests of its clustered and found rows both read it (~0.4 CPU-s a run)."""
    from optics_checks import run_checks

    (res,) = run_checks(reference, ["roots_quartic_corpus"])
    return res


@pytest.fixture(scope="session")
def reference_results(reference, verdict_memo):
    from optics_checks import run_checks
    from optics_checks.context import RunContext

    return {r.name: r for r in run_checks(reference, ctx=RunContext(memo=verdict_memo))}
