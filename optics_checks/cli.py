"""``optics-checks``: run the physics checks on an implementation from the command line.

Exit status: 0 when every selected check passes (skips allowed), 1 otherwise, 2 for a
bad ``--impl`` or unknown ``--only`` names.

Building the parser imports no check and nothing of any implementation; ``run`` loads
the implementation first (the reference tracer only when ``--impl`` names it), then the
checks.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import textwrap
import time
from collections.abc import Sequence

from .messages import one_line, show
from .options import add_options


class OneLineParser(argparse.ArgumentParser):
    """argparse, with errors on one line (no usage block), exit status 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def _parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="optics-checks", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run checks on an implementation")
    add_options(run.add_argument)
    run.add_argument("--json", metavar="FILE", help="also write the results as JSON to FILE")
    run.add_argument("--artifacts", metavar="DIR",
                     help="where failing render checks save their image and diagnostic PNG "
                          "(default: $OPTICS_CHECKS_ARTIFACTS, else a new temporary directory)")
    sub.add_parser("list", help="describe the checks")
    from .lab import add_lab_parser

    add_lab_parser(sub)
    return p


def _list() -> str:
    from .registry import all_checks

    lines = []
    for c in all_checks():
        needs = ", ".join(sorted(c.requires))
        lines.append(f"{c.name}  [{', '.join(c.groups)}]  requires: {needs}")
        lines += textwrap.wrap(c.description, 88, initial_indent="    ", subsequent_indent="    ",
                               break_on_hyphens=False)  # keep case ids whole
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("optics-checks: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (``optics-checks list | head``): stop quietly, the way
        # the Python documentation recommends (stdout to devnull, status 1).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def _main(argv: Sequence[str] | None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "lab":
        from .lab import run_lab

        return run_lab(args)
    if args.command == "list":
        print(_list())
        return 0
    if args.artifacts:
        import os

        os.environ["OPTICS_CHECKS_ARTIFACTS"] = args.artifacts  # read by checks._imaging
    from .protocol import ImplementationError, Subject, load_implementation

    if not args.impl:
        print("optics-checks: error: run needs --impl package.module:object", file=sys.stderr)
        return 2
    try:  # the implementation first: the checks below never import it
        subject = Subject(load_implementation(args.impl))
    except (Exception, SystemExit) as exc:  # user code: whatever it raises, one line
        why = str(exc) if isinstance(exc, ImplementationError) else \
            f"{type(exc).__name__}: {exc}"
        print(f"optics-checks: error: bad --impl {show(args.impl)}: {one_line(why)}",
              file=sys.stderr)
        return 2
    from .files import atomic_write
    from .registry import run_checks, select
    from .results import format_table
    if args.json:  # checked before the checks run, not after minutes of them
        from .files import OutputError, check_target

        try:
            check_target(args.json, "--json")
        except OutputError as exc:
            print(f"optics-checks: error: {exc}", file=sys.stderr)
            return 2
    try:
        select(args.only)
    except KeyError as exc:
        print(f"optics-checks: error: {exc.args[0]}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    results = run_checks(subject, args.only, timeout=args.timeout or None)
    wall = time.perf_counter() - start
    title = (f"optics-checks on {subject.name} ({subject.dtype.name}; capabilities: "
             f"{', '.join(sorted(subject.capabilities))})")
    print(format_table(results, title))
    print(f"wall time {wall:.2f} s")
    if args.json:
        report = {"implementation": subject.name, "dtype": subject.dtype.name,
                  "capabilities": sorted(subject.capabilities), "seconds": wall,
                  "results": [r.to_dict() for r in results]}
        try:
            atomic_write(args.json, lambda f: json.dump(report, f, indent=2), mode="w")
        except OSError as exc:
            print(f"optics-checks: error: --json: {one_line(exc.strerror or exc)}",
                  file=sys.stderr)
            return 2
    return 0 if all(r.ok for r in results) else 1
