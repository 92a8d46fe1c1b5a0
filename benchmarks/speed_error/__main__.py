"""``python -m benchmarks.speed_error --out DIR [--quick] [--docs]``: the report.

A few minutes at full size. ``--quick`` is a smoke configuration (tiny sizes, seconds;
the numbers mean nothing). ``--docs`` also copies the headline plots to
``docs/speed_error/`` and rewrites the measured part of ``docs/speed-against-error.md``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "speed-against-error.md"
BEGIN, END = "<!-- BEGIN measured -->", "<!-- END measured -->"


def parser() -> argparse.ArgumentParser:
    """The command line: ``--out``, ``--quick``, ``--docs``, ``--no-progress``."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.speed_error",
                                description="Speed against error report (Markdown + PNG).")
    p.add_argument("--out", metavar="DIR", default="speed-error-report",
                   help="output directory (default: %(default)s)")
    p.add_argument("--quick", action="store_true",
                   help="smoke configuration: tiny sizes, seconds; numbers not meaningful")
    p.add_argument("--docs", action="store_true",
                   help="update docs/speed_error/*.png and docs/speed-against-error.md")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def measured_markdown(data: dict) -> str:
    """The measured part of docs/speed-against-error.md, from ``results.json``."""
    m, t = data["machine"], data["timing"]
    h, cfg = t["headline"], t["config"]
    conv = {(s["light"], s["strategy"], s["integrand"]): s for s in data["convergence"]["series"]}
    lines = [f"Measured {m['date']} on {m['cpu']} ({m['cpu_count']} CPUs, {m['memory']}), "
             f"{m['platform']}, Python {m['python']}.", "",
             "Convergence of the sphere light (relative RMSE against the closed-form limit, "
             "log-log slope over N = 16…4096):", "",
             "| strategy | smooth | horizon (clamped cosine) | shadow edge |", "|---|---|---|---|"]
    for s in ("random", "stratified", "fibonacci", "seed-naive"):
        row = [conv[("sphere", s, g)]["slope"] for g in ("smooth", "horizon", "edge")]
        lines.append(f"| {s} | " + " | ".join(f"{v:+.2f}" for v in row) + " |")
    lines += ["", "seed-naive levels off (biased); POV-Ray's grid rule is biased against the "
              "chapter's limit (see the report).", "",
              "![error vs N](speed_error/convergence.png)", ""]
    if h:
        best = h["best"]
        v = h["strategies"][best]
        lines += [f"Time to error on the soft-shadow scene ({cfg['width']}×{cfg['height']}), "
                  f"symmetric: the tracer (`{best}`) needs **{v['headline']:.2f}×** POV-Ray's "
                  f"time to reach POV-Ray's 10×10 area-light error, the worse of "
                  f"{v['ratio_whole_process']:.2f}× with both whole processes (POV-Ray "
                  f"{h['povray_wall']:.2f} s, the tracer's start-up "
                  f"{h.get('tracer_startup', 0.0):.2f} s added) and "
                  f"{v['ratio_no_startup']:.2f}× with both start-ups removed.", "",
                  "![error vs time](speed_error/time_error.png)", ""]
    rc = data["scaling"]["rss_check"]
    fit = data["scaling"]["resolution"]["fit"]
    lines += [f"Scaling: render time is linear in pixels (R² = {fit['r2']:.3f}); "
              f"{rc['width']}×{rc['height']} peaks at {rc['peak_mib']:.0f} MiB RSS "
              f"(limit 1 GiB).", "", "![scaling](speed_error/scaling.png)"]
    return "\n".join(lines)


def write_docs(out: Path) -> None:
    """Copy the PNGs to docs/speed_error/ and refresh the measured part of the page."""
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    plots = ROOT / "docs" / "speed_error"
    plots.mkdir(parents=True, exist_ok=True)
    for name in ("convergence.png", "time_error.png", "scaling.png"):
        if (out / name).exists():
            shutil.copyfile(out / name, plots / name)
    text = DOC.read_text(encoding="utf-8")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    DOC.write_text(f"{head}{BEGIN}\n{measured_markdown(data)}\n{END}{tail}", encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv``, write the report (and the docs with ``--docs``); the exit status."""
    args = parser().parse_args(argv)
    from ..bytecode import byte_compile
    from .report import build_report

    byte_compile()  # time the tracer as an installed package starts (benchmarks/bytecode.py)

    path = build_report(args.out, quick=args.quick, progress=not args.no_progress)
    print(f"wrote {path}")
    if args.docs:
        write_docs(Path(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
