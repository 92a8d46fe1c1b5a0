"""``optics-checks``: run the physics checks on an implementation from the command line.

Exit status: 0 when every selected check passes (skips allowed), 1 otherwise, 2 for a
bad ``--impl``, ``--seeds`` or ``--only`` (unknown or empty), 130 after Ctrl-C and 143
after SIGTERM (then no ``--json``/``--junit``/``--report`` output is written, or all are).

Building the parser imports no check and nothing of any implementation; ``run`` imports
the checks and runs them on the implementation in a child process
(:mod:`optics_checks.isolation`): this process never imports the implementation.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import textwrap
import threading
import time
from collections.abc import Sequence
from pathlib import Path

from .messages import one_line, plain, show
from .options import add_options


class OneLineParser(argparse.ArgumentParser):
    """argparse, with errors on one line (no usage block), exit status 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def _jobs(text: str) -> int:
    """``--jobs`` value: a whole number of checks at a time, 1 to 64."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}") from None
    if not 1 <= v <= 64:
        raise argparse.ArgumentTypeError(f"expected 1 to 64 checks at a time, got {v}")
    return v


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    p = OneLineParser(prog="optics-checks", description=plain(__doc__.splitlines()[0]))
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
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
                          "(with --report: REPORT/artifacts; default: a new temporary "
                          "directory)")
    run.add_argument("--fail-fast", action="store_true",
                     help="stop at the first check that fails or errors (the checks not run "
                          "are left out of the table and outputs; exit status 1)")
    run.add_argument("--first", metavar="NAMES", action="append", default=None,
                     help="run these selected checks (or groups) first, in the registry's "
                          "order; with --fail-fast, the ones likeliest to fail")
    run.add_argument("--jobs", metavar="N", type=_jobs, default=1,
                     help="checks run at a time, each in a child process of its own "
                          "(default 1); the results are the same, in the same order")
    run.add_argument("--seeds", metavar="N,N,…",
                     help="seed set of the statistical checks, as many seeds as their own "
                          "(default 1,2,3,4); printed in each failure's reproduce command")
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
    camp.add_argument("--retry", metavar="STATUSES", default="",
                      help="on resume, run again the tasks recorded with these statuses, "
                           "e.g. crash,timeout (lost tasks always run again)")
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


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the same clean-up runs."""


def _terminate(signum, frame):
    raise Terminated()


def _process_age() -> float:
    """Seconds since this process started (Linux ``/proc``; 0 elsewhere), so that the
    printed wall time also covers the interpreter's start and the first imports."""
    try:
        from safe_io import ReadError, read_text

        start_ticks = int(read_text("/proc/self/stat", max_bytes=4096).rsplit(")", 1)[1]
                          .split()[19])
        uptime = float(read_text("/proc/uptime", max_bytes=4096).split()[0])
        return max(0.0, uptime - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (ReadError, OSError, ValueError, IndexError):
        return 0.0


def _leave(status: int) -> None:
    """End the process now with ``status``, without the interpreter's shutdown.

    Used after Ctrl-C or SIGTERM, once every output has been committed or discarded and
    every child process ended (the commands' own ``finally`` blocks): a campaign's
    in-process Dask scheduler and client threads and their exit handlers took another
    1-1.5 s to wind down, which is not what an interrupted user waits for.
    """
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    os._exit(status)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    import signal

    started = time.perf_counter() - _process_age()
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return _main(argv, started)
    except KeyboardInterrupt as exc:
        what = "terminated" if isinstance(exc, Terminated) else "interrupted"
        print(f"optics-checks: {what}", file=sys.stderr)
        status = 143 if isinstance(exc, Terminated) else 130
        if argv is None:  # a command line owns its process: leave it at once
            _leave(status)
        return status
    except BrokenPipeError:
        # The reader went away (``optics-checks list | head``): stop quietly, the way
        # the Python documentation recommends (stdout to devnull, status 1).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _importable_cwd() -> None:
    """Put the current directory on the import path, as ``python -m optics_checks`` does,
    so ``--impl mymodule:Adapter`` finds ``./mymodule.py`` from the console script too."""
    if "" not in sys.path and os.getcwd() not in sys.path:
        sys.path.insert(0, os.getcwd())


def _main(argv: Sequence[str] | None, started: float) -> int:
    args = _parser().parse_args(argv)
    _importable_cwd()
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
    return _run(args, started)


def _error(message: str) -> int:
    print(f"optics-checks: error: {message}", file=sys.stderr)
    return 2


def _run(args: argparse.Namespace, started: float) -> int:
    """``optics-checks run``: the checks in a child process, outputs all or none."""
    if not args.impl:
        return _error("run needs --impl package.module:object")
    from .context import RunContext, SeedError
    from .registry import select, validate_seeds

    try:
        checks = select(args.only)
        if args.first:  # a stable reorder: the named checks first, the rest as they were
            first = {c.name for c in select(args.first)}
            checks = sorted(checks, key=lambda c: c.name not in first)
    except KeyError as exc:
        return _error(exc.args[0])
    try:
        seeds = validate_seeds(args.seeds) if args.seeds is not None else None
    except SeedError as exc:
        return _error(f"--seeds: {exc}")
    bad = _bad_outputs(args)
    if bad:
        return _error(bad)
    from .isolation import ChildRunner, LoadError, run_parallel
    from .outputs import Outputs
    from .results import format_table

    outputs = Outputs()
    try:
        report_dir = outputs.folder(args.report) if args.report else None
        json_tmp = outputs.file(args.json) if args.json else None
        junit_tmp = outputs.file(args.junit) if args.junit else None
        # a report's diagnostics live in its folder (its page links them there)
        artifacts = report_dir / "artifacts" if report_dir else (
            Path(args.artifacts) if args.artifacts else None)
        shown = Path(args.report) / "artifacts" if report_dir else None
        ctx = RunContext(artifacts=artifacts, seeds=seeds, timeout=args.timeout or None,
                         spec=args.impl, shown_artifacts=shown,
                         progress=_Progress(len(checks)))
        jobs = max(1, min(args.jobs, len(checks)))
        with contextlib.ExitStack() as stack:
            runners = [stack.enter_context(ChildRunner(args.impl, ctx, record=bool(args.report)))
                       for _ in range(jobs)]
            runner = runners[0]  # the report's pictures are asked of its child
            try:
                subject = runner.start()
                for other in runners[1:]:
                    other.start()
            except LoadError as exc:
                outputs.discard()
                return _error(f"bad --impl {show(args.impl)}: {one_line(exc)}")
            where = "in a child process" if jobs == 1 else f"in {jobs} child processes"
            print(f"optics-checks: {len(checks)} checks on {subject.name}, {where} "
                  "(one line per check as it finishes)", file=sys.stderr, flush=True)
            results = run_parallel(runners, checks, args.fail_fast)
            failed = [r for r in results if not r.ok]
            if args.fail_fast and failed:
                print(f"optics-checks: --fail-fast: stopped after {failed[0].name} "
                      f"({failed[0].status}); {len(checks) - len(results)} checks not "
                      "run", file=sys.stderr, flush=True)
            check_seconds = time.perf_counter() - started
            title = (f"optics-checks on {subject.name} ({subject.dtype.name}; capabilities: "
                     f"{', '.join(sorted(subject.capabilities))})")
            print(format_table(results, title), flush=True)
            report_seconds = _write_outputs(args, subject, results, check_seconds, ctx,
                                            report_dir, json_tmp, junit_tmp, started)
        outputs.commit()
    finally:
        outputs.discard()  # nothing left to discard after a commit
    wall = time.perf_counter() - started
    extra = f" (checks {check_seconds:.2f} s, report {report_seconds:.2f} s)" \
        if report_seconds is not None else ""
    if args.report:
        print(f"report: {Path(args.report) / 'index.html'}")
    print(f"wall time {wall:.2f} s{extra}")
    return 0 if all(r.ok for r in results) else 1


class _Progress:
    """Prints ``[ k/N] status  check  seconds`` to stderr as each check finishes."""

    def __init__(self, total: int):
        self.total, self.done = total, 0

    def __call__(self, r) -> None:
        self.done += 1
        width = len(str(self.total))
        print(f"[{self.done:>{width}}/{self.total}] {r.status:<7} {r.name}  {r.seconds:.2f} s",
              file=sys.stderr, flush=True)


def _reproduce(args: argparse.Namespace) -> list[str]:
    """The command line that reruns these checks on this implementation."""
    cmd = ["optics-checks", "run", "--impl", args.impl]
    for item in args.only or ():
        cmd += ["--only", item]
    if getattr(args, "fail_fast", False):
        cmd += ["--fail-fast"]
    if args.seeds is not None:
        cmd += ["--seeds", args.seeds]
    return cmd


def _impl_source(spec: str | None) -> Path | None:
    """The ``.py`` file in the current directory that ``--impl`` names, if any (an input
    no output may overwrite)."""
    try:
        source = Path(*spec.partition(":")[0].strip().split(".")).with_suffix(".py")
    except (AttributeError, TypeError, ValueError):  # None, or no module name
        return None
    return source if source.is_file() else None


def _bad_outputs(args: argparse.Namespace) -> str | None:
    """One line naming an output option that cannot be written, else None (checked before
    the run, so a bad path costs nothing and leaves nothing behind)."""
    from safe_io import PathClash, refuse_clashes

    try:  # no output is another output (safe_io: the same file however it is spelt)
        refuse_clashes([("--impl", _impl_source(args.impl))],
                       [("--json", args.json), ("--junit", args.junit),
                        ("--report", Path(args.report) / "index.html" if args.report else None)])
    except PathClash as exc:
        return str(exc)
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


def _write_outputs(args: argparse.Namespace, subject, results, check_seconds: float, ctx,
                   report_dir: Path | None, json_tmp: Path | None, junit_tmp: Path | None,
                   started: float) -> float | None:
    """Write the staged --report, --json and --junit outputs of a run; return the seconds
    the report took (None without --report). The record's ``seconds`` covers the whole
    command up to the last output."""
    if not (args.json or args.junit or args.report):
        return None
    from .results import run_record

    record = run_record(subject, results, check_seconds, spec=args.impl,
                        command=_reproduce(args))
    report_seconds = None
    if report_dir is not None:
        from .report import write_report
        from .report.run import RecordedRun

        print(f"report: writing {args.report} …", file=sys.stderr, flush=True)
        t = time.perf_counter()
        art = ctx.artifact_dir()
        diagnostics = {r.name: [art / a for a in r.artefacts if a.endswith("-diagnostic.png")]
                       for r in results}
        write_report(report_dir, RecordedRun(subject, results, check_seconds, diagnostics), record)
        report_seconds = time.perf_counter() - t
        print(f"report: written in {report_seconds:.2f} s", file=sys.stderr, flush=True)
    record["report_seconds"] = report_seconds
    record["seconds"] = time.perf_counter() - started
    if json_tmp is not None:
        from .report.atomic import write_atomic

        write_atomic(json_tmp, json.dumps(record, indent=2, ensure_ascii=False))
    if junit_tmp is not None:
        from .report import write_junit

        write_junit(junit_tmp, record)
    return report_seconds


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
    from safe_io import PathClash, refuse_clashes

    try:  # the campaign file is not one of the files written into --out
        refuse_clashes([("CAMPAIGN.toml", args.campaign)],
                       [(f"--out/{name}", out / name)
                        for name in ("results.jsonl", "summary.csv", "index.html")])
    except PathClash as exc:
        print(f"optics-checks: error: {exc}", file=sys.stderr)
        return 2
    from .campaign.runner import TASK_FAILURES

    retry = [r.strip() for r in args.retry.split(",") if r.strip()]
    wrong = [r for r in retry if r not in (*TASK_FAILURES, "error")]
    if wrong:
        print(f"optics-checks: error: --retry {wrong[0]!r}: expected a comma-separated list of "
              f"{', '.join((*TASK_FAILURES, 'error'))}", file=sys.stderr)
        return 2
    try:
        campaign = load_campaign(args.campaign)
        summary = run_campaign(campaign, out, args.scheduler, args.workers, retry=retry)
    except (CampaignError, DaskMissing) as exc:
        print(f"optics-checks: error: {exc}", file=sys.stderr)
        return 2
    print(f"summary: {out / 'summary.csv'}; grid: {out / 'index.html'}")
    bad = sum(e["failed"] + e["error"] + sum(e[c] for c in TASK_FAILURES) for e in summary)
    return 0 if bad == 0 else 1
