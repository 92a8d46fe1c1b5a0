"""Full speed-against-error benchmark (a few minutes): writes the report to a directory.

    python benchmarks/speed_error.py --out out/speed-error [--quick] [--docs]

It runs the same code as ``optics-checks report speed-error``. ``--docs`` also copies
the headline plots (small PNGs) to ``docs/speed_error/`` and writes
``optics_checks/speed_error/README_SECTION.md`` from the measured numbers.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def write_docs(out: Path) -> None:
    """Copy the PNGs to docs/speed_error and write README_SECTION.md from results.json."""
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    docs = ROOT / "docs" / "speed_error"
    docs.mkdir(parents=True, exist_ok=True)
    for name in ("convergence.png", "time_error.png", "scaling.png"):
        if (out / name).exists():
            shutil.copyfile(out / name, docs / name)
    m = data["machine"]
    t = data["timing"]
    h = t["headline"]
    cfg = t["config"]
    conv = {(s["light"], s["strategy"], s["integrand"]): s for s in data["convergence"]["series"]}
    lines = ["## Speed against error", "",
             f"Measured {m['date']} on {m['cpu']} ({m['cpu_count']} CPUs, {m['memory']}), "
             f"{m['platform']}, Python {m['python']}.", "",
             "Convergence of the sphere light (relative RMSE against the closed-form limit, "
             "log-log slope over N = 16…4096):", "",
             "| strategy | smooth | horizon (clamped cosine) | shadow edge |", "|---|---|---|---|"]
    for s in ("random", "stratified", "fibonacci", "seed-naive"):
        row = [conv[("sphere", s, g)]["slope"] for g in ("smooth", "horizon", "edge")]
        lines.append(f"| {s} | " + " | ".join(f"{v:+.2f}" for v in row) + " |")
    lines += ["", "seed-naive levels off (biased); POV-Ray's grid rule is biased against the "
              "chapter's limit (see the report).", "",
              "![error vs N](docs/speed_error/convergence.png)", ""]
    if h:
        best = h["best"]
        v = h["strategies"][best]
        lines += [f"Time to error on the soft-shadow scene ({cfg['width']}×{cfg['height']}): "
                  f"the tracer (`{best}`) needs **{v['ratio_wall']:.2f}×** POV-Ray's time to "
                  f"reach POV-Ray's 10×10 area-light error (whole-process wall time, "
                  f"{h['povray_wall']:.2f} s; {v['ratio_no_startup']:.2f}× without POV-Ray's "
                  f"start-up). Target 0.5: {'met' if v['ratio_wall'] <= 0.5 else 'not met'}.",
                  "", "![error vs time](docs/speed_error/time_error.png)", ""]
    rc = data["scaling"]["rss_check"]
    fit = data["scaling"]["resolution"]["fit"]
    lines += [f"Scaling: render time is linear in pixels (R² = {fit['r2']:.3f}); "
              f"{rc['width']}×{rc['height']} peaks at {rc['peak_mib']:.0f} MiB RSS "
              f"(limit 1 GiB).", "", "![scaling](docs/speed_error/scaling.png)", "",
              "Reproduce: `python benchmarks/speed_error.py --out out/speed-error` "
              "(a few minutes) or `optics-checks report speed-error --out DIR` "
              "(`--quick` for a smoke run).", ""]
    (ROOT / "optics_checks" / "speed_error" / "README_SECTION.md").write_text(
        "\n".join(lines), encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; return the exit status."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--docs", action="store_true",
                   help="update docs/speed_error/*.png and README_SECTION.md")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    from optics_checks.speed_error.report import build_report

    path = build_report(args.out, quick=args.quick, progress=not args.no_progress)
    print(f"wrote {path}")
    if args.docs:
        write_docs(Path(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
