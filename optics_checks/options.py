"""Options shared by the CLI and the pytest plugin (defined once, two prefixes)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

IMPL_HELP = ("implementation to check: package.module:object, a module, or a built-in short "
             "name ('reference' is the reference tracer's adapter)")
ONLY_HELP = "comma-separated check or group names (default: all)"


def add_options(addoption: Callable[..., Any], prefix: str = "") -> None:
    """Register ``--{prefix}impl`` and ``--{prefix}only`` with an argparse-like ``addoption``."""
    addoption(f"--{prefix}impl", metavar="MODULE:OBJECT", default=None, help=IMPL_HELP)
    addoption(f"--{prefix}only", metavar="NAMES", action="append", default=None, help=ONLY_HELP)
