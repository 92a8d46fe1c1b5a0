"""Time of writing the HTML report against the time of the checks it reports.

Runs the checks of ``--only`` on ``--impl`` in a fresh process, recording the renders
(:func:`optics_checks.report.run_recorded`), then writes the report
(:func:`optics_checks.report.write_report`) into a fresh folder, and prints both times and
their ratio. ``--src`` runs another source tree's ``optics_checks`` (e.g. an export of the
main branch) the same way; with ``--against`` the two trees take turns, ``--runs`` times
each, and the medians of the ratios are printed side by side.

Usage::

    python benchmarks/report_time.py [--impl optics_checks.controls:MirroredCamera]
        [--only render] [--runs 1] [--against OTHER_SOURCE_TREE]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

CHILD = """
import json, sys, time
from pathlib import Path
from optics_checks.protocol import load_implementation
from optics_checks.report import RecordingSubject, run_recorded, write_report
from optics_checks.results import run_record
impl, only, out = sys.argv[1], sys.argv[2].split(","), Path(sys.argv[3])
s = RecordingSubject(load_implementation(impl))
t = time.perf_counter()
rec = run_recorded(s, only, out / "artifacts")
checks = time.perf_counter() - t
record = run_record(s, rec.results, checks, spec=impl, command=["optics-checks"])
t = time.perf_counter()
write_report(out, rec, record)
print(json.dumps({"checks": checks, "report": time.perf_counter() - t,
                  "renders": len(s.rendered)}))
"""


def once(src: Path, impl: str, only: str) -> dict:
    """One fresh process on source tree ``src``: checks and report seconds."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    with tempfile.TemporaryDirectory(prefix="report_time_") as tmp:
        out = subprocess.run([sys.executable, "-c", CHILD, impl, only, str(Path(tmp) / "r")],
                             env=env, cwd=tmp, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--impl", default="optics_checks.controls:MirroredCamera")
    p.add_argument("--only", default="render")
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--against", type=Path, help="another source tree, run in turn")
    args = p.parse_args()
    trees = {"this tree": HERE} | ({"against": args.against} if args.against else {})
    ratios: dict[str, list[float]] = {k: [] for k in trees}
    for k in range(args.runs):
        for name, src in trees.items():
            t = once(src, args.impl, args.only)
            ratios[name].append(t["report"] / t["checks"])
            print(f"run {k + 1} {name}: checks {t['checks']:.1f} s, report {t['report']:.1f} s, "
                  f"report/checks {ratios[name][-1]:.2f} ({t['renders']} renders)", flush=True)
    for name, r in ratios.items():
        print(f"{name}: median report/checks {statistics.median(r):.2f} over {len(r)} runs")


if __name__ == "__main__":
    main()
