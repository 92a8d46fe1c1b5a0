"""Smallest perturbation each geometric render check detects, and render-group timings.

Sweep: for each (check, perturbed reference renderer) pair, the perturbation's amount is
bisected on a log scale between an amount the check passes and one it fails, so the
table gives the detection threshold to within a factor ``2^(1/4)`` (4 steps per octave
after the bracket). Binary perturbations (one level more or less, a shifted supersampling
grid) are reported as detected or not. The renderers are in
``optics_checks/adapters/reference_perturbed.py``.

Timings: wall and CPU time of ``optics-checks run --only render`` on the reference (median
of ``--repeat`` runs), POV-Ray and Mitsuba (one run each, optional), with the 1-minute load
average before and after (the machine may be shared: wall time then says little, CPU time
is what the run costs).

False alarms: ``--false-alarms N`` runs the geometric checks Mitsuba can express with N
sampler seeds (Mitsuba is correct: every failure is a false alarm of the Monte Carlo
noise) and reports the failures and the worst and median ratio of error to bound.

Usage::

    python benchmarks/render_sensitivity.py            # sweep, markdown table
    python benchmarks/render_sensitivity.py --timings  # + render-group timings
    python benchmarks/render_sensitivity.py --no-sweep --false-alarms 20
    python benchmarks/render_sensitivity.py --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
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
    # the shading-rule checks (render_lobe, render_weights, render_combined)
    ("render_highlight_lobe", "exponent × (1 + δ)", "relative δ",
     lambda a: rp.ExponentScaled(1.0 + a), 1e-6, 0.5),
    ("render_mirror_weight", "kr^(1 + δ)", "δ",
     lambda a: rp.MirrorWeightPower(1.0 + a), 1e-15, 1.0),
    ("render_transmission_filter", "refracted filter (kt^(1 + δ))·P", "δ",
     lambda a: rp.TransmissionFilterWrong(1.0 + a), 1e-15, 1.0),
    ("render_ambient_lights", "ambient × (1 + δ) per extra light", "δ",
     lambda a: rp.AmbientPerLight(a), 1e-15, 1.0),
    ("render_highlight_in_shadow", "share δ of the highlight unshadowed", "δ",
     lambda a: rp.SpecularIgnoresShadow(a), 1e-15, 1.0),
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


def sweep(only: set[str] | None = None) -> list[dict]:
    rows = []
    for check, label, unit, make, lo, hi in SWEEPS:
        if only and check not in only:
            continue
        t = time.perf_counter()
        ok, bad = threshold(check, make, lo, hi)
        rows.append({"check": check, "perturbation": label, "unit": unit, "passes_at": ok,
                     "detected_at": bad, "seconds": time.perf_counter() - t})
        print(f"{check:28s} {label:34s} detected at {bad:.3g} {unit} (passes at {ok:.3g})",
              file=sys.stderr)
    for check, label, make in BINARY:
        if only and check not in only:
            continue
        rows.append({"check": check, "perturbation": label, "unit": "",
                     "detected": fails(check, make())})
        print(f"{check:28s} {label:34s} detected: {rows[-1]['detected']}", file=sys.stderr)
    return rows


#: Checks whose Monte Carlo noise on Mitsuba makes them statistical.
MITSUBA_CHECKS = ["render_pixel_sampling", "render_refraction_index",
                  "render_reflection_direction", "render_recursion_depth"]


def false_alarms(seeds: int, peer: str = "mitsuba") -> dict:
    """Failures of the geometric checks on a (correct) Monte Carlo peer over ``seeds``
    sampler seeds: ``peer`` is a short name with a ``render_seed`` (mitsuba, cycles,
    luxcore-raster-fix)."""
    from optics_checks.protocol import load_implementation

    counts = {c: 0 for c in MITSUBA_CHECKS}
    ratios: dict[str, list[float]] = {c: [] for c in MITSUBA_CHECKS}
    for seed in range(seeds):
        impl = load_implementation(peer)
        impl.render_seed = 1000 + seed
        for r in run_checks(impl, MITSUBA_CHECKS):
            counts[r.name] += r.status != "passed"
            if r.worst_error is not None and r.bound:
                ratios[r.name].append(r.worst_error / r.bound)
        print(f"seed {1000 + seed}: {counts}", file=sys.stderr)
    return {"peer": peer, "seeds": seeds, "failures": counts,
            "worst_ratio": {c: max(v) if v else None for c, v in ratios.items()},
            "median_ratio": {c: statistics.median(v) if v else None
                             for c, v in ratios.items()}}


def _cli_time(impl: str) -> tuple[float, float]:
    """Wall and CPU (user + system of the child and its workers) seconds of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl", impl, "--only",
                    "render"], check=False, capture_output=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def timings(repeat: int, others: bool) -> dict:
    """Median wall and CPU time of the reference's render group; POV-Ray and Mitsuba once
    (their own processes: POV-Ray's CPU time is counted, Mitsuba's threads too)."""
    out = {"load_before": os.getloadavg()[0]}
    ref = [_cli_time("reference") for _ in range(repeat)]
    out["reference"] = {"wall_median": statistics.median(w for w, _ in ref),
                        "cpu_median": statistics.median(c for _, c in ref), "runs": ref}
    if others:
        out["povray"] = dict(zip(("wall", "cpu"), _cli_time("povray"), strict=True))
        out["mitsuba"] = dict(zip(("wall", "cpu"), _cli_time("mitsuba"), strict=True))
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
    p.add_argument("--false-alarms", type=int, metavar="SEEDS", default=0,
                   help="run the geometric checks on a peer with this many sampler seeds")
    p.add_argument("--peer", default="mitsuba",
                   help="the peer of --false-alarms (mitsuba, cycles, luxcore-raster-fix)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON")
    p.add_argument("--checks", help="comma-separated checks to sweep (default: all)")
    args = p.parse_args()
    out: dict = {}
    if not args.no_sweep:
        only = {c.strip() for c in args.checks.split(",")} if args.checks else None
        out["sweep"] = sweep(only)
        print(table(out["sweep"]))
    if args.timings:
        out["timings"] = timings(args.repeat, not args.no_others)
        print(json.dumps(out["timings"], indent=2))
    if args.false_alarms:
        out["false_alarms"] = false_alarms(args.false_alarms, args.peer)
        print(json.dumps(out["false_alarms"], indent=2))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
