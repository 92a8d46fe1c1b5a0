"""CPU-seconds of each check of a whole run, in this process (``time.process_time``).

``optics-checks run`` reports each check's wall seconds, which a loaded machine stretches
(other processes' CPU shows as the check's). This runs the selected checks one after
another in one process, in the run's order and with one run context (so that each pays
what it pays in the run: the first import of scipy.stats, a table another check built
first), and prints each check's CPU-s, the total and the status line, for comparing two
revisions side by side (alternate them; set ``PYTHONPATH`` to each worktree)::

    PYTHONPATH=. nice -n 5 python benchmarks/check_cpu.py --impl reference --top 12

Timings only: the verdicts are compared with ``benchmarks/run_record_diff.py``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script: after PYTHONPATH (the revision timed)
    sys.path.append(str(ROOT))


def main(argv: list[str] | None = None) -> int:
    """Run the checks and print their CPU-seconds."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--impl", default="reference", help="implementation (default reference)")
    ap.add_argument("--only", default=None, help="comma-separated checks or groups")
    ap.add_argument("--top", type=int, default=15, help="checks listed, costliest first")
    args = ap.parse_args(argv)

    from optics_checks.context import RunContext
    from optics_checks.protocol import ImplementationError, Subject, load_implementation
    from optics_checks.registry import run_check, select

    try:
        checks = select(args.only.split(",") if args.only else None)
        t0 = time.process_time()
        subject = Subject(load_implementation(args.impl))
    except (KeyError, ImplementationError) as e:  # a name or an implementation not found
        msg = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        print(f"check_cpu: {str(msg).splitlines()[0][:300]}", file=sys.stderr)
        return 2
    load = time.process_time() - t0
    ctx = RunContext().bind(subject)
    cpu = {}
    statuses: dict[str, int] = {}
    for chk in checks:
        t = time.process_time()
        res = run_check(chk, subject, None, ctx)
        cpu[chk.name] = time.process_time() - t
        statuses[res.status] = statuses.get(res.status, 0) + 1
    for name, sec in sorted(cpu.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{name:34s} {sec:7.3f}")
    print(f"{'(loading the implementation)':34s} {load:7.3f}")
    print(f"{len(cpu)} checks: {sum(cpu.values()):.3f} CPU-s; "
          + ", ".join(f"{n} {k}" for k, n in sorted(statuses.items())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
