"""Options shared by the CLI and the pytest plugin (defined once, two prefixes)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

IMPL_HELP = ("implementation to check: package.module:object, a module, or a built-in short "
             "name ('reference' is the reference tracer's adapter)")
ONLY_HELP = "comma-separated check or group names (default: all)"
TIMEOUT_HELP = ("seconds one check may run; a check still running then is reported as a "
                "failure and the run goes on (default: 600; 0: no limit)")


def timeout_seconds(text: str) -> float:
    """``--timeout`` value: a finite number of seconds >= 0 (0: no limit)."""
    import argparse
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text[:40]!r}") from None
    if not (math.isfinite(v) and v >= 0.0):
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds >= 0, got {v}")
    return v


def add_options(addoption: Callable[..., Any], prefix: str = "") -> None:
    """Register ``--{prefix}impl``, ``--{prefix}only`` and ``--{prefix}timeout`` with an
    argparse-like ``addoption``."""
    addoption(f"--{prefix}impl", metavar="MODULE:OBJECT", default=None, help=IMPL_HELP)
    addoption(f"--{prefix}only", metavar="NAMES", action="append", default=None, help=ONLY_HELP)
    addoption(f"--{prefix}timeout", metavar="SECONDS", type=timeout_seconds, default=600.0,
              help=TIMEOUT_HELP)
