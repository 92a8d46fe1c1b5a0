"""Cost against the number of objects: the tracer (BVH, reference_tracer/bvh.py) and POV-Ray.

The scene (:func:`spheres_scene`): N objects, N − 1 matte spheres of radius 0.5 resting
on a plane, at
seeded random places in a square whose side grows as √N (the density stays the same),
one point light and an ambient term, 320×240, ``max_depth = 3``, the camera framing the
whole square. Each N is timed as whole processes (scene file in, PNG out), tracer and
POV-Ray ``+WT<threads>`` in alternating pairs (the order flips every pair), as
benchmarks/bench_reference.py does; reported: per N the medians, the ratio of the
medians and the median of the per-pair ratios, and a log-log plot of time against N.

Usage::

    python benchmarks/bench_scaling.py [--n 1,10,100,1000,10000,100000] [--runs 3]
                                       [--big-runs 1] [--plot scaling.png] [--json out.json]
                                       [--tracer-python PATH --tracer-root DIR]

``--big-runs`` pairs are used for N ≥ 10,000. ``--rss N`` only measures the peak RSS of
a whole-process tracer render at N objects (largest process of the tree, as
bench_reference.py measures it). ``--stages N`` only prints where one process's CPU time
goes at N objects (imports, the scene's TOML parse, its nesting guard, validation, the
World with its BVH, a one-worker render), ``--runs`` times, medians. ``--tracer-root``
times another checkout's tracer (e.g. the main branch, as a baseline) with its own
interpreter.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
import tomli_w

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.bench_reference import _pov_cmd, _run  # noqa: E402
from benchmarks.bytecode import byte_compile  # noqa: E402
from reference_tracer.povray.export import export_scene  # noqa: E402
from reference_tracer.scene import parse_scene  # noqa: E402

WIDTH, HEIGHT = 320, 240


def spheres_scene(n: int, seed: int = 0) -> dict:
    """N objects: the plane z = 0 and N − 1 matte spheres (r = 0.5) resting on it in a
    square of side max(4, 2√N) (N counts the plane, so that N = 100,000 is the cap)."""
    side = max(4.0, 2.0 * np.sqrt(n))
    rng = np.random.default_rng(seed + n)
    xy = rng.uniform(-side / 2, side / 2, size=(n - 1, 2))
    objects = [{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "floor"}]
    objects += [{"shape": "sphere", "center": [float(x), float(y), 0.5], "radius": 0.5,
                 "material": "matte"} for x, y in xy]
    return {
        "camera": {"position": [0.0, -0.9 * side, 0.75 * side], "look_at": [0, 0, 0],
                   "up": [0, 0, 1], "fov": 60},
        "image": {"width": WIDTH, "height": HEIGHT, "max_depth": 3,
                  "background": [0.05, 0.05, 0.1]},
        "materials": {"floor": {"color": [0.8, 0.8, 0.8], "ks": 0.0},
                      "matte": {"color": [0.9, 0.4, 0.2], "ks": 0.0}},
        "objects": objects,
        "lights": [{"type": "ambient", "color": [1, 1, 1]},
                   {"type": "point", "position": [0.5 * side, -0.5 * side, side],
                    "color": [1, 1, 1]}],
    }


def write_scene(n: int, tmp: Path) -> tuple[Path, Path]:
    """The scene as TOML (for the tracer) and as POV-Ray SDL; their paths."""
    data = spheres_scene(n)
    toml = tmp / f"spheres-{n}.toml"
    toml.write_text(tomli_w.dumps(data), encoding="utf-8")
    pov = tmp / f"spheres-{n}.pov"
    pov.write_text(export_scene(parse_scene(data), approximate=True).sdl, encoding="utf-8")
    return toml, pov


def tracer_cmd(python: str, scene: Path, png: Path) -> list[str]:
    return [python, "-m", "reference_tracer", "render", str(scene), "-o", str(png),
            "--width", str(WIDTH), "--height", str(HEIGHT), "-q"]


def measure(n: int, runs: int, threads: int, tmp: Path, python: str, cwd: Path) -> dict:
    """``runs`` alternating whole-process pairs at N objects."""
    toml, pov = write_scene(n, tmp)
    tracer = tracer_cmd(python, toml, tmp / f"t-{n}.png")
    povray = _pov_cmd(pov, tmp / f"p-{n}.png", WIDTH, HEIGHT, threads)
    t, p = [], []
    for i in range(runs):
        order = ((tracer, t), (povray, p)) if i % 2 == 0 else ((povray, p), (tracer, t))
        for cmd, acc in order:
            acc.append(_run(cmd, cwd if cmd is tracer else tmp)[0])
    return {"n": n, "runs": runs, "tracer": t, "povray": p,
            "tracer_median": statistics.median(t), "povray_median": statistics.median(p),
            "ratio": statistics.median(t) / statistics.median(p),
            "pair_ratio": statistics.median(a / b for a, b in zip(t, p, strict=True))}


def peak_rss(n: int, tmp: Path, python: str, cwd: Path) -> dict:
    """Peak RSS (MiB, largest process of the tree) and wall time of one tracer render."""
    import subprocess
    import time

    toml, _ = write_scene(n, tmp)
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    t0 = time.perf_counter()
    out = subprocess.run([python, "-c", code, *tracer_cmd(python, toml, tmp / "rss.png")],
                         capture_output=True, text=True, cwd=cwd, check=True).stdout
    return {"n": n, "peak_rss_mib": int(out.split()[-1]) / 1024,
            "wall": time.perf_counter() - t0}


#: Run in a fresh tracer process (``--stages``): CPU seconds of each stage of one render.
_STAGES = """
import gc, json, sys, time
clock = time.process_time
t0 = clock()
import importlib
import safe_io.read as read
from reference_tracer import scene as S
from reference_tracer.integrator import Integrator
from reference_tracer.world import World
render = importlib.import_module("reference_tracer.render").render
t1 = clock()
text, source = S.scene_text(sys.argv[1])
gc.disable()  # as load_scene, while the scene is parsed and validated
t2 = clock()
read.nesting_depth(text)
t3 = clock()
data = S.parse_toml(text, source)
t4 = clock()
scene = S.parse_scene(data, source)
del data  # freed inside load_scene too
t5 = clock()
gc.enable()
Integrator(scene, World)
t6 = clock()
render(scene, workers=1)
t7 = clock()
print(json.dumps({"import": t1 - t0, "read": t2 - t1, "nesting guard": t3 - t2,
                  "TOML parse (with the guard)": t4 - t3, "validation": t5 - t4,
                  "integrator + World + BVH": t6 - t5,
                  "render, 1 worker (with its World)": t7 - t6}))
"""


def stages(n: int, runs: int, tmp: Path, python: str, cwd: Path) -> dict:
    """Median CPU seconds per stage of ``runs`` fresh processes (:data:`_STAGES`)."""
    import subprocess

    toml, _ = write_scene(n, tmp)
    env = {**os.environ, "PYTHONPATH": str(cwd)}
    got = [json.loads(subprocess.run([python, "-c", _STAGES, str(toml)], capture_output=True,
                                     text=True, cwd=cwd, env=env, check=True).stdout)
           for _ in range(runs)]
    return {k: statistics.median(g[k] for g in got) for k in got[0]}


def plot(results: list[dict], path: Path, threads: int) -> None:
    """Log-log wall time against N for both renderers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = [r["n"] for r in results]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(n, [r["tracer_median"] for r in results], "o-", label="reference tracer (BVH)")
    ax.loglog(n, [r["povray_median"] for r in results], "s-", label=f"POV-Ray 3.7 +WT{threads}")
    ax.set_xlabel("objects N (a plane and N − 1 spheres)")
    ax.set_ylabel(f"wall time, whole process, s ({WIDTH}×{HEIGHT})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", default="1,10,100,1000,10000,100000")
    ap.add_argument("--runs", type=int, default=3, help="alternating pairs per N < 10,000")
    ap.add_argument("--big-runs", type=int, default=1, help="pairs per N ≥ 10,000")
    ap.add_argument("--pov-threads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--plot")
    ap.add_argument("--json")
    ap.add_argument("--tracer-python", default=sys.executable)
    ap.add_argument("--tracer-root", type=Path, default=ROOT)
    ap.add_argument("--rss", type=int, help="only the peak RSS of a render at this N")
    ap.add_argument("--stages", type=int, help="only the CPU seconds per stage at this N")
    args = ap.parse_args(argv)
    if args.stages:
        byte_compile()
        with tempfile.TemporaryDirectory(prefix="scaling-") as tmp:
            got = stages(args.stages, args.runs, Path(tmp), args.tracer_python, args.tracer_root)
        print(f"N={args.stages:,}, CPU s, median of {args.runs}: "
              + ", ".join(f"{k} {v:.3f}" for k, v in got.items()))
        return 0
    if args.rss:
        byte_compile()
        with tempfile.TemporaryDirectory(prefix="scaling-") as tmp:
            r = peak_rss(args.rss, Path(tmp), args.tracer_python, args.tracer_root)
        print(f"N={r['n']:,}: peak RSS {r['peak_rss_mib']:.0f} MiB, {r['wall']:.1f} s")
        return 0
    if shutil.which("povray") is None:
        print("POV-Ray is not installed: no ratio can be measured", file=sys.stderr)
        return 2
    byte_compile()
    results = []
    with tempfile.TemporaryDirectory(prefix="scaling-") as tmp:
        for n in (int(x) for x in args.n.split(",")):
            runs = args.runs if n < 10_000 else args.big_runs
            results.append(measure(n, runs, args.pov_threads, Path(tmp), args.tracer_python,
                                   args.tracer_root))
            r = results[-1]
            print(f"N={n}: tracer {r['tracer_median']:.2f} s, POV-Ray {r['povray_median']:.2f} s",
                  file=sys.stderr)
    print(f"| N | pairs | tracer wall s | POV-Ray +WT{args.pov_threads} wall s | ratio (pairs) |")
    print("|---|---|---|---|---|")
    for r in results:
        print(f"| {r['n']:,} | {r['runs']} | {r['tracer_median']:.2f} | {r['povray_median']:.2f} | "
              f"**{r['ratio']:.2f}** ({r['pair_ratio']:.2f}) |")
    if args.plot:
        plot(results, Path(args.plot), args.pov_threads)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
