"""Speed-up of a campaign on a 2-worker Dask LocalCluster against one plain process.

The campaign has ``--impls`` implementations (default 20: the reference adapter, the
float32 positive controls and the negative controls of ``optics_checks.controls``, in
turn) × the groups in ``--only``. Both sides are timed as **fresh processes**, so both pay
their imports and start with cold caches (the checks memoise their high-precision
oracles per process): the baseline process runs the tasks in a loop
(``run_task(..., watchdog=False)``, no Dask at all); the campaign process runs
``run_campaign`` into a fresh folder, starting and stopping its LocalCluster. The two
alternate, ``--runs`` times each; medians of each and of the per-pair ratios are printed.

Usage::

    python benchmarks/campaign_speedup.py [--runs 3] [--impls 20] [--workers 2]
                                          [--only reflection,snell,energy,sampling]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CONTROLS = ("reference", "optics_checks.controls:Float32Implementation",
            "optics_checks.controls:EtaInverted", "optics_checks.controls:TirNeverReported",
            "optics_checks.controls:SchlickFresnel", "optics_checks.controls:ThetaUniformSampler",
            "optics_checks.controls:Float32ClaimingFloat64")


def make_campaign(n: int, only: list[str]):
    """The campaign object (what ``load_campaign`` would return for such a file)."""
    from optics_checks.campaign.config import Campaign, ImplSpec

    impls = tuple(ImplSpec(f"impl-{k:02d} ({CONTROLS[k % len(CONTROLS)].split(':')[-1]})",
                           impl=CONTROLS[k % len(CONTROLS)]) for k in range(n))
    return Campaign(f"speed-up, {n} implementations", impls, tuple(only), None, 600.0,
                    2 * 2**30, Path("campaign.toml"))


def serial(campaign) -> float:
    from optics_checks.campaign.task import build_tasks, run_task

    t0 = time.perf_counter()
    for t in build_tasks(campaign):
        run_task(t, watchdog=False)
    return time.perf_counter() - t0


def distributed(campaign, workers: int) -> float:
    from optics_checks.campaign.runner import run_campaign

    with tempfile.TemporaryDirectory(prefix="campaign-bench-") as tmp:
        t0 = time.perf_counter()
        run_campaign(campaign, Path(tmp) / "out", workers=workers, log=lambda s: None)
        return time.perf_counter() - t0


def child(args) -> None:
    """One timed side, in this (fresh) process."""
    campaign = make_campaign(args.impls, args.only.split(","))
    if args.child == "serial":
        serial(campaign)
    else:
        distributed(campaign, args.workers)


def timed(args, side: str) -> float:
    cmd = [sys.executable, __file__, "--child", side, "--impls", str(args.impls),
           "--workers", str(args.workers), "--only", args.only]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--impls", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", default="reflection,snell,energy,sampling")
    ap.add_argument("--child", choices=("serial", "campaign"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args)
        return
    from optics_checks.campaign.task import build_tasks

    n_tasks = len(build_tasks(make_campaign(args.impls, args.only.split(","))))
    one, many, ratios = [], [], []
    for k in range(args.runs):  # alternate, so both see the same machine noise
        if k % 2 == 0:
            a = timed(args, "serial")
            b = timed(args, "campaign")
        else:
            b = timed(args, "campaign")
            a = timed(args, "serial")
        one.append(a)
        many.append(b)
        ratios.append(a / b)
        print(f"run {k + 1}: one process {a:.1f} s, {args.workers} workers {b:.1f} s, "
              f"speed-up {a / b:.2f}", flush=True)
    print(f"\n| implementations | tasks | one process (s) | {args.workers} Dask workers (s) | "
          f"speed-up |\n|---|---|---|---|---|\n| {args.impls} | {n_tasks} | "
          f"{statistics.median(one):.1f} | {statistics.median(many):.1f} | "
          f"{statistics.median(ratios):.2f} (runs: {', '.join(f'{r:.2f}' for r in ratios)}) |")


if __name__ == "__main__":
    main()
