"""Smallest perturbation each geometric render check detects, and render-group timings.

Sweep: for each (check, perturbed reference renderer) pair, the perturbation's amount is
bisected on a log scale between an amount the check passes and one it fails, so the
table gives the detection threshold to within a factor ``2^(1/4)`` (4 steps per octave
after the bracket). Binary perturbations (one level more or less, a shifted supersampling
grid) are reported as detected or not. The renderers are in
``optics_checks/adapters/reference_perturbed.py``.

Timings: wall time of ``optics-checks run --only render`` on the reference (median of
``--repeat`` runs), POV-Ray and Mitsuba (one run each, optional), with the 1-minute load
average before and after (the machine may be shared: the spread says how noisy).

Usage::

    python benchmarks/render_sensitivity.py            # sweep, markdown table
    python benchmarks/render_sensitivity.py --timings  # + render-group timings
    python benchmarks/render_sensitivity.py --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp

#: (check, perturbation label, unit, factory amount -> renderer, lo, hi).
SWEEPS = [
    ("render_refraction_index", "index × (1 + δ)", "relative δ",
     lambda a: rp.EtaScaled(1.0 + a), 1e-6, 1e-2),
    ("render_tir_edge", "index × (1 + δ)", "relative δ",
     lambda a: rp.EtaScaled(1.0 + a), 1e-6, 1e-2),
    ("render_tir_prism", "index × (1 + δ)", "relative δ",
     lambda a: rp.EtaScaled(1.0 + a), 1e-5, 3e-2),
    ("render_reflection_direction", "reflected ray turned by δ", "degrees",
     lambda a: rp.ReflectionTilted(a), 1e-5, 2.0),
    ("render_pixel_sampling", "camera samples shifted δ in x", "pixels",
     lambda a: rp.SampleOffset(a, 0.0), 1e-4, 0.5),
    ("render_pixel_sampling", "camera samples shifted δ in y", "pixels",
     lambda a: rp.SampleOffset(0.0, a), 1e-4, 0.5),
    ("render_highlight_position", "light direction turned δ", "degrees",
     lambda a: rp.LightTurned(a), 1e-4, 2.0),
    ("render_highlight_colour", "plasticity − δ", "δ",
     lambda a: rp.PlasticityShifted(-a), 1e-6, 0.5),
]

#: (check, label, renderer): detected or not.
BINARY = [
    ("render_recursion_depth", "max_depth + 1", lambda: rp.DepthOffset(+1)),
    ("render_recursion_depth", "max_depth − 1", lambda: rp.DepthOffset(-1)),
    ("render_pixel_sampling", "2×2 supersampling, grid shifted (0.25 px)",
     lambda: rp.Supersampled(2, centred=False)),
    ("render_pixel_sampling", "4×4 supersampling, grid shifted (0.125 px)",
     lambda: rp.Supersampled(4, centred=False)),
    ("render_pixel_sampling", "8×8 supersampling, grid shifted (0.0625 px)",
     lambda: rp.Supersampled(8, centred=False)),
    ("render_pixel_sampling", "4×4 supersampling, centred (correct)",
     lambda: rp.Supersampled(4, centred=True)),
]


def fails(check: str, renderer) -> bool:
    (res,) = run_checks(renderer, [check])
    if res.status == "error":
        raise RuntimeError(f"{check} errored on {renderer.name}: {res.message}")
    return res.status == "failed"


def threshold(check: str, make, lo: float, hi: float, steps: int = 10) -> tuple[float, float]:
    """``(largest passing, smallest failing)`` amount, bisected in log space."""
    if fails(check, make(lo)):
        return 0.0, lo
    if not fails(check, make(hi)):
        return hi, math.inf
    for _ in range(steps):
        mid = math.sqrt(lo * hi)
        if fails(check, make(mid)):
            hi = mid
        else:
            lo = mid
        if hi / lo < 2 ** 0.25:
            break
    return lo, hi


def sweep() -> list[dict]:
    rows = []
    for check, label, unit, make, lo, hi in SWEEPS:
        t = time.perf_counter()
        ok, bad = threshold(check, make, lo, hi)
        rows.append({"check": check, "perturbation": label, "unit": unit, "passes_at": ok,
                     "detected_at": bad, "seconds": time.perf_counter() - t})
        print(f"{check:28s} {label:34s} detected at {bad:.3g} {unit} (passes at {ok:.3g})",
              file=sys.stderr)
    for check, label, make in BINARY:
        rows.append({"check": check, "perturbation": label, "unit": "",
                     "detected": fails(check, make())})
        print(f"{check:28s} {label:34s} detected: {rows[-1]['detected']}", file=sys.stderr)
    return rows


def _cli_wall(impl: str) -> float:
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl", impl, "--only",
                    "render"], check=False, capture_output=True)
    return time.perf_counter() - t


def timings(repeat: int, others: bool) -> dict:
    out = {"load_before": os.getloadavg()[0]}
    ref = [_cli_wall("reference") for _ in range(repeat)]
    out["reference_s"] = {"median": statistics.median(ref), "min": min(ref), "max": max(ref),
                          "runs": ref}
    if others:
        out["povray_s"] = _cli_wall("povray")
        out["mitsuba_s"] = _cli_wall("mitsuba")
    out["load_after"] = os.getloadavg()[0]
    return out


def table(rows: list[dict]) -> str:
    lines = ["| check | perturbation | smallest detected | largest passed |",
             "|---|---|---|---|"]
    for r in rows:
        if "detected" in r:
            lines.append(f"| `{r['check']}` | {r['perturbation']} | "
                         f"{'detected' if r['detected'] else 'passes'} | |")
        else:
            lines.append(f"| `{r['check']}` | {r['perturbation']} | {r['detected_at']:.2g} "
                         f"{r['unit']} | {r['passes_at']:.2g} |")
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--timings", action="store_true", help="also time the render group")
    p.add_argument("--repeat", type=int, default=3, help="reference timing runs (median)")
    p.add_argument("--no-others", action="store_true", help="time the reference only")
    p.add_argument("--no-sweep", action="store_true", help="skip the sweep")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON")
    args = p.parse_args()
    out: dict = {}
    if not args.no_sweep:
        out["sweep"] = sweep()
        print(table(out["sweep"]))
    if args.timings:
        out["timings"] = timings(args.repeat, not args.no_others)
        print(json.dumps(out["timings"], indent=2))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
