"""``optics-checks report speed-error [--out DIR] [--quick]``: the command-line hook.

:func:`add_report_parser` adds the ``report`` command (with its ``speed-error``
sub-command) to an ``argparse`` sub-parser set; :func:`run_report` runs it.
"""

from __future__ import annotations

import argparse
import sys


def add_speed_error_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``speed-error``: ``--out``, ``--quick``, ``--no-progress``."""
    p.add_argument("--out", metavar="DIR", default="speed-error-report",
                   help="output directory (default: %(default)s)")
    p.add_argument("--quick", action="store_true",
                   help="smoke configuration: tiny sizes, seconds; numbers not meaningful")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def add_report_parser(subparsers) -> argparse.ArgumentParser:
    """Add ``report speed-error`` to ``subparsers`` (from ``add_subparsers``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The parent parser's sub-commands.

    Returns
    -------
    argparse.ArgumentParser
        The ``report`` parser.
    """
    rep = subparsers.add_parser("report", help="write a measurement report")
    kinds = rep.add_subparsers(dest="report", required=True)
    se = kinds.add_parser("speed-error", help="speed against error: convergence, time to "
                          "error against POV-Ray, scaling (Markdown + PNG)")
    add_speed_error_arguments(se)
    return rep


def run_report(args: argparse.Namespace) -> int:
    """Run the report chosen by ``args`` (``args.report == "speed-error"``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``out``, ``quick`` and ``no_progress``.

    Returns
    -------
    int
        Exit status: 0 on success, 2 for an unknown report.
    """
    if getattr(args, "report", "speed-error") != "speed-error":
        print(f"optics-checks: error: unknown report {args.report!r}", file=sys.stderr)
        return 2
    from .report import build_report

    path = build_report(args.out, quick=args.quick, progress=not args.no_progress)
    print(f"wrote {path}")
    return 0
