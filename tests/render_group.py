"""A wrong renderer run over the whole ``render`` group, shared by the render-control tests."""

from __future__ import annotations

import numpy as np

from optics_checks import run_checks
from optics_checks.context import RunContext
from optics_checks.registry import select


def failed_over_render_group(control, memo) -> tuple[set[str], list]:
    """The names of the render checks ``control`` (an adapter instance) fails, and every
    result, with the session's verdict ``memo``."""
    names = [c.name for c in select(["render"])]
    with np.errstate(all="ignore"):
        results = run_checks(control, names, ctx=RunContext(memo=memo))
    return {r.name for r in results if not r.ok}, results
