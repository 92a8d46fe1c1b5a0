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
from pathlib import Path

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
    run.add_argument("--json", metavar="FILE",
                     help="also write the run record as JSON to FILE (schema in docs/reports.md)")
    run.add_argument("--junit", metavar="FILE",
                     help="also write JUnit XML to FILE (one testcase per check)")
    run.add_argument("--report", metavar="DIR",
                     help="also write an HTML report DIR/index.html (images beside it)")
    run.add_argument("--artifacts", metavar="DIR",
                     help="where failing render checks save their image and diagnostic PNG "
                          "(default: $OPTICS_CHECKS_ARTIFACTS, else a new temporary directory)")
    sub.add_parser("list", help="describe the checks")
    camp = sub.add_parser("campaign", help="run many implementations on Dask distributed")
    camp.add_argument("campaign", metavar="CAMPAIGN.toml", help="the campaign file")
    camp.add_argument("--out", metavar="DIR", required=True,
                      help="results.jsonl (resumable), summary.csv and index.html go here")
    camp.add_argument("--scheduler", metavar="ADDRESS",
                      help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: "
                           "$DASK_SCHEDULER_ADDRESS, else a LocalCluster of processes)")
    camp.add_argument("--workers", type=int, metavar="N",
                      help="LocalCluster worker processes (default: Dask's choice)")
    from .lab import add_lab_parser
    from .speed_error import add_parser as add_speed_error_parser

    add_lab_parser(sub)
    add_speed_error_parser(sub)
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
    if args.command == "campaign":
        return _campaign(args)
    if args.command == "speed-error":
        from .speed_error import main as speed_error_main

        return speed_error_main(args)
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
    from .registry import run_checks, select
    from .results import format_table
    try:
        select(args.only)
    except KeyError as exc:
        print(f"optics-checks: error: {exc.args[0]}", file=sys.stderr)
        return 2
    bad = _bad_outputs(args)
    if bad:
        print(f"optics-checks: error: {bad}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    if args.report:
        from .report import RecordingSubject, run_recorded

        subject = RecordingSubject(subject.impl, subject.name)
        recorded = run_recorded(subject, args.only, Path(args.report) / "artifacts",
                                timeout=args.timeout or None)
        results = recorded.results
    else:
        results = run_checks(subject, args.only, timeout=args.timeout or None)
    wall = time.perf_counter() - start
    title = (f"optics-checks on {subject.name} ({subject.dtype.name}; capabilities: "
             f"{', '.join(sorted(subject.capabilities))})")
    print(format_table(results, title))
    print(f"wall time {wall:.2f} s")
    _write_outputs(args, subject, results, wall, recorded if args.report else None)
    return 0 if all(r.ok for r in results) else 1


def _reproduce(args: argparse.Namespace) -> list[str]:
    """The command line that reruns these checks on this implementation."""
    cmd = ["optics-checks", "run", "--impl", args.impl]
    for item in args.only or ():
        cmd += ["--only", item]
    return cmd


def _bad_outputs(args: argparse.Namespace) -> str | None:
    """One line naming an output option that cannot be written, else None (checked before
    the run, so a bad path costs nothing and leaves nothing behind)."""
    for flag, value in (("--json", args.json), ("--junit", args.junit)):
        if value is None:
            continue
        p = Path(value)
        if p.is_dir():
            return f"{flag} {value!r} is a directory; expected a file name"
        if not p.parent.is_dir():
            return f"{flag} {value!r}: directory {str(p.parent)!r} does not exist"
        from .files import OutputError, check_target

        try:  # a symbolic link, FIFO or device is refused, never replaced
            check_target(p, flag)
        except OutputError as exc:
            return str(exc)
    if args.report is not None:
        p = Path(args.report)
        if p.exists() and not p.is_dir():
            return f"--report {args.report!r} exists and is not a directory"
        if not p.parent.is_dir():
            return f"--report {args.report!r}: directory {str(p.parent)!r} does not exist"
    return None


def _write_outputs(args: argparse.Namespace, subject, results, wall: float, recorded) -> None:
    """Write the --json, --junit and --report outputs of a run (each replaced atomically)."""
    if not (args.json or args.junit or args.report):
        return
    from .results import run_record

    record = run_record(subject, results, wall, spec=args.impl, command=_reproduce(args))
    if args.json:
        from .report.atomic import write_atomic

        write_atomic(args.json, json.dumps(record, indent=2, ensure_ascii=False))
    if args.junit:
        from .report import write_junit

        write_junit(args.junit, record)
    if args.report:
        from .report import write_report

        print(f"report: {write_report(args.report, recorded, record)}")


def _campaign(args: argparse.Namespace) -> int:
    """``optics-checks campaign``: 0 when every implementation passes, 1 otherwise."""
    from .campaign.config import CampaignError, load_campaign
    from .campaign.runner import DaskMissing, run_campaign

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        print(f"optics-checks: error: --out {args.out!r} exists and is not a directory",
              file=sys.stderr)
        return 2
    if not out.parent.is_dir():
        print(f"optics-checks: error: --out {args.out!r}: directory {str(out.parent)!r} does "
              f"not exist", file=sys.stderr)
        return 2
    if args.workers is not None and args.workers < 1:
        print("optics-checks: error: --workers must be at least 1", file=sys.stderr)
        return 2
    try:
        campaign = load_campaign(args.campaign)
        summary = run_campaign(campaign, out, args.scheduler, args.workers)
    except (CampaignError, DaskMissing) as exc:
        print(f"optics-checks: error: {exc}", file=sys.stderr)
        return 2
    print(f"summary: {out / 'summary.csv'}; grid: {out / 'index.html'}")
    bad = sum(e["failed"] + e["error"] + e["timeout"] + e["crash"] + e["memory"] + e["exit"]
              for e in summary)
    return 0 if bad == 0 else 1
