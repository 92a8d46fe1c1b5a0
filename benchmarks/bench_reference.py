"""Speed of the reference tracer against POV-Ray: every ratio of issue 17 in one run.

Configurations (tracer and POV-Ray render the same scene, exported by
``reference_tracer.povray``; POV-Ray with ``+WT<threads>``, the tracer with its default
workers, both at the same size):

``reference``
    the P1 reference scene (ambient + point light), 640×480;
``grid``
    the reference scene lit by POV-Ray's 10×10 ``area_light`` in both (tracer strategy
    ``grid``);
``reference-1w``
    the P1 scene with the tracer in one process (``--workers 1``, not the default):
    two workers buy wall time with about 25 % more CPU, one process shows the CPU a
    render needs (POV-Ray keeps ``+WT<threads>``). Not run unless asked for.

Each is timed as whole processes, ``--runs`` alternating pairs (the order flips every pair,
so both see the same machine noise): wall time and CPU time (user + system of the whole
process tree, from ``getrusage(RUSAGE_CHILDREN)``). Reported: medians, spreads, the ratio
of the medians and the median of the per-pair ratios.

``rss``
    peak RSS of a whole-process 1920×1080 render of the reference scene (largest process
    of the tree);
``tte``
    time to POV-Ray's 10×10 soft-shadow error, **symmetric**, from the speed-against-error
    study (:func:`benchmarks.speed_error.timing.headline`): it times the tracer warm, adds
    the tracer's own start-up (a fresh process rendering 1×1) for the whole-process
    ratio, and removes POV-Ray's start-up for the no-start-up ratio. The headline is the
    worse of the two. The two renderers' timed renders alternate in ``--runs`` rounds
    (medians per configuration).

Usage::

    python benchmarks/bench_reference.py [--runs 7] [--only reference,grid,rss,tte[,reference-1w]]
                                         [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import tomli_w

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.bytecode import byte_compile  # noqa: E402
from reference_tracer.povray.export import export_scene  # noqa: E402
from reference_tracer.povray.run import povray_command  # noqa: E402
from reference_tracer.render import with_overrides  # noqa: E402
from reference_tracer.scene import parse_scene, scene_text  # noqa: E402


def _grid_scene(n: int) -> dict:
    """The reference scene lit by POV-Ray's n×n area light over the sphere light's square."""
    data = tomllib.loads(scene_text("reference")[0])
    data["lights"] = [
        {"type": "ambient", "color": [1, 1, 1]},
        {"type": "window", "center": [0, 0, 10], "axis1": [2, 0, 0], "axis2": [0, 2, 0],
         "strategy": "grid", "grid": [n, n], "attenuation": [1, 0, 0.005]},
    ]
    return data


#: name -> (scene as a TOML dict, what it measures, extra tracer arguments)
CONFIGS = {
    "reference": (lambda: tomllib.loads(scene_text("reference")[0]),
                  "P1 reference scene, ambient + point light", []),
    "grid": (lambda: _grid_scene(10), "POV-Ray's 10×10 area_light in both (tracer: grid)", []),
    "reference-1w": (lambda: tomllib.loads(scene_text("reference")[0]),
                     "P1 reference scene, the tracer in one process (`--workers 1`)",
                     ["--workers", "1"]),
}


def _run(cmd: list[str], cwd: Path) -> tuple[float, float, str]:
    """Wall and CPU seconds (whole process tree) of one command, and its output."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, check=False)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed: {proc.stderr.strip()[-400:]}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu, proc.stdout + proc.stderr


def _pov_cmd(pov: Path, png: Path, width: int, height: int, threads: int) -> list[str]:
    return [f"+WT{threads}" if a.startswith("+WT") else a
            for a in povray_command(str(pov), str(png), width, height)]


def _tracer_cmd(scene: Path, png: Path, width: int, height: int) -> list[str]:
    return [sys.executable, "-m", "reference_tracer", "render", str(scene), "-o", str(png),
            "--width", str(width), "--height", str(height), "-q"]


def _summary(xs: list[float]) -> dict:
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "all": xs}


def pairs(name: str, runs: int, width: int, height: int, threads: int, tmp: Path) -> dict:
    """``runs`` alternating whole-process pairs of one configuration."""
    data, what, extra = CONFIGS[name]
    d = data()
    toml = tmp / f"{name}.toml"
    toml.write_text(tomli_w.dumps(d), encoding="utf-8")
    pov = tmp / f"{name}.pov"
    pov.write_text(export_scene(with_overrides(parse_scene(d), width, height),
                                approximate=True).sdl, encoding="utf-8")
    tracer = [*_tracer_cmd(toml, tmp / f"{name}.png", width, height), *extra]
    povray = _pov_cmd(pov, tmp / f"{name}-pov.png", width, height, threads)
    t = {"wall": [], "cpu": []}
    p = {"wall": [], "cpu": []}
    for i in range(runs):
        order = ((tracer, t), (povray, p)) if i % 2 == 0 else ((povray, p), (tracer, t))
        for cmd, acc in order:
            wall, cpu, _ = _run(cmd, tmp)
            acc["wall"].append(wall)
            acc["cpu"].append(cpu)
    out = {"config": name, "what": what, "runs": runs, "size": [width, height],
           "tracer": {k: _summary(v) for k, v in t.items()},
           "povray": {k: _summary(v) for k, v in p.items()}}
    for k in ("wall", "cpu"):
        out[f"ratio_{k}"] = out["tracer"][k]["median"] / out["povray"][k]["median"]
        out[f"pair_ratio_{k}"] = statistics.median(
            a / b for a, b in zip(t[k], p[k], strict=True))
    return out


def peak_rss(width: int, height: int, tmp: Path) -> dict:
    """Peak RSS (MiB, largest process of the tree) of a whole-process reference render."""
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    cmd = [sys.executable, "-c", code,
           *_tracer_cmd(Path("reference"), tmp / "rss.png", width, height)]
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp, check=True).stdout
    return {"size": [width, height], "peak_rss_mib": int(out.split()[-1]) / 1024}


def time_to_error(runs: int, tmp: Path) -> dict:
    """The symmetric time-to-POV-Ray's-10×10-error ratios (see the module doc)."""
    from benchmarks.speed_error import timing

    cfg = timing.TimingConfig(strategies=("stratified", "fibonacci"), ns=(16, 64, 256),
                              reference_points=1024, repeats=runs, povray_ns=(8, 10, 12),
                              pov_reference_n=32)
    res = timing.run_timing(cfg, tmp / "tte")
    h = res.headline
    if not h:
        return {"error": "POV-Ray not available"}
    out = {"target_rmse": h["target_rmse"], "povray_wall": h["povray_wall"],
           "povray_startup": res.povray_startup, "tracer_startup": h["tracer_startup"],
           "size": [cfg.width, cfg.height], "strategies": {}}
    for s, v in h["strategies"].items():  # the study's symmetric ratios (timing.headline)
        out["strategies"][s] = {"tracer_warm": v["tracer_seconds"],
                                "extrapolated": v["extrapolated"],
                                "ratio_whole_process": v["ratio_whole_process"],
                                "ratio_no_startup": v["ratio_no_startup"],
                                "headline": v["headline"]}
    out["best"] = h["best"]
    out["headline"] = out["strategies"][h["best"]]["headline"]
    return out


def _fmt(s: dict) -> str:
    return f"{s['median']:.2f} ({s['min']:.2f}–{s['max']:.2f})"


def report(results: dict, threads: int) -> list[str]:
    """Markdown tables of every measured ratio."""
    lines = []
    if any(name in results for name in CONFIGS):
        lines = [f"| config | tracer wall s | POV-Ray +WT{threads} wall s | wall ratio (pairs) | "
                 "tracer CPU s | POV-Ray CPU s | CPU ratio (pairs) |",
                 "|---|---|---|---|---|---|---|"]
    for name in CONFIGS:
        r = results.get(name)
        if r:
            lines.append(
                f"| {name}: {r['what']}, {r['size'][0]}×{r['size'][1]}, {r['runs']} pairs | "
                f"{_fmt(r['tracer']['wall'])} | {_fmt(r['povray']['wall'])} | "
                f"**{r['ratio_wall']:.2f}** ({r['pair_ratio_wall']:.2f}) | "
                f"{_fmt(r['tracer']['cpu'])} | {_fmt(r['povray']['cpu'])} | "
                f"**{r['ratio_cpu']:.2f}** ({r['pair_ratio_cpu']:.2f}) |")
    if "rss" in results:
        r = results["rss"]
        lines += ["", f"Peak RSS, reference {r['size'][0]}×{r['size'][1]}, whole process: "
                      f"**{r['peak_rss_mib']:.0f} MiB**."]
    if "tte" in results and "headline" in results["tte"]:
        r = results["tte"]
        lines += ["", f"Time to POV-Ray's 10×10 error (RMSE {r['target_rmse']:.2e}, "
                      f"{r['size'][0]}×{r['size'][1]}; POV-Ray {r['povray_wall']:.2f} s wall, "
                      f"start-up {r['povray_startup']:.2f} s; tracer start-up "
                      f"{r['tracer_startup']:.2f} s):", "",
                  "| strategy | tracer warm s | whole-process ratio | no-start-up ratio | "
                  "headline (worse) |", "|---|---|---|---|---|"]
        for s, v in r["strategies"].items():
            lines.append(f"| {s}{' (extrapolated)' if v['extrapolated'] else ''} | "
                         f"{v['tracer_warm']:.3f} | {v['ratio_whole_process']:.2f} | "
                         f"{v['ratio_no_startup']:.2f} | **{v['headline']:.2f}** |")
        lines += ["", f"Headline: **{r['headline']:.2f}** (`{r['best']}`)."]
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="alternating pairs (default 7)")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--pov-threads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--only", default="reference,grid,rss,tte")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    if shutil.which("povray") is None:
        print("POV-Ray is not installed: no ratio can be measured", file=sys.stderr)
        return 2
    byte_compile()  # start as an installed package does (benchmarks/bytecode.py)
    results: dict = {}
    with tempfile.TemporaryDirectory(prefix="bench-") as tmp:
        tmp = Path(tmp)
        for name in args.only.split(","):
            if name in CONFIGS:
                results[name] = pairs(name, args.runs, args.width, args.height,
                                      args.pov_threads, tmp)
            elif name == "rss":
                results[name] = peak_rss(1920, 1080, tmp)
            elif name == "tte":
                results[name] = time_to_error(args.runs, tmp)
            else:
                raise SystemExit(f"--only: unknown measurement {name!r}")
            print(f"done: {name}", file=sys.stderr)
    print("\n".join(report(results, args.pov_threads)))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
