"""Whole-process wall time of the reference tracer against POV-Ray, side by side.

Each configuration pairs a tracer scene with the closest POV-Ray scene (exported by
``reference_tracer.povray``), and the two are run alternately, ``--runs`` times each,
as fresh processes, so both see the same machine noise. Medians, spreads, ratios and
rays per second are printed as a Markdown table. POV-Ray runs with ``+WT2`` (both
cores) unless ``--pov-threads`` says otherwise; the tracer with its default workers.

Usage::

    python benchmarks/bench_reference.py [--runs 5] [--width 640 --height 480]
                                         [--only reference,area] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

from reference_tracer.povray.export import export_scene
from reference_tracer.render import with_overrides
from reference_tracer.scene import load_scene, parse_scene, scene_text


def _area_grid_variant(n: int) -> dict:
    """The reference scene lit by POV-Ray's n×n area light over the sphere light's square."""
    data = tomllib.loads(scene_text("reference")[0])
    data["lights"] = [
        {"type": "ambient", "color": [1, 1, 1]},
        {"type": "window", "center": [0, 0, 10], "axis1": [2, 0, 0], "axis2": [0, 2, 0],
         "strategy": "grid", "grid": [n, n], "attenuation": [1, 0, 0.005]},
    ]
    return data


#: name -> (tracer scene spec, POV-Ray scene builder, what it measures)
CONFIGS = {
    "reference": ("reference", lambda: load_scene("reference"),
                  "reference scene, ambient + point light"),
    "area": ("reference-sphere-light-100", lambda: parse_scene(_area_grid_variant(10)),
             "tracer: sphere light of 100 points; POV-Ray: 10x10 area_light"),
    "area-grid": (None, lambda: parse_scene(_area_grid_variant(10)),
                  "both: POV-Ray's 10x10 area_light (tracer strategy grid)"),
}


def _time(cmd: list[str], cwd: str) -> tuple[float, str]:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, check=False)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed: {proc.stderr.strip()[-400:]}")
    return wall, proc.stdout + proc.stderr


def _spread(xs: list[float]) -> str:
    return f"{statistics.median(xs):.2f} ({min(xs):.2f}–{max(xs):.2f})"


def run(name: str, runs: int, width: int, height: int, pov_threads: int, tmp: Path) -> dict:
    spec, pov_scene, what = CONFIGS[name]
    pov = with_overrides(pov_scene(), width, height)
    if spec is None:  # the tracer renders the very scene POV-Ray gets
        spec = str(tmp / f"{name}.toml")
        Path(spec).write_text(_toml(_area_grid_variant(10)))
    export = export_scene(pov, approximate=True)
    pov_file = tmp / f"{name}.pov"
    pov_file.write_text(export.sdl)
    stats_file = tmp / f"{name}.json"
    tracer_cmd = [sys.executable, "-m", "reference_tracer", "render", spec, "-o",
                  str(tmp / f"{name}.png"), "--width", str(width), "--height", str(height), "-q",
                  "--stats-json", str(stats_file)]
    pov_cmd = ["povray", "-D", "-A", f"+WT{pov_threads}", "+FN16", "File_Gamma=1.0",
               f"+W{width}", f"+H{height}", f"+I{pov_file}", f"+O{tmp / (name + '-pov.png')}"]
    t_tracer, t_pov, pov_log = [], [], ""
    for _ in range(runs):
        t_tracer.append(_time(tracer_cmd, str(tmp))[0])
        if shutil.which("povray"):
            w, pov_log = _time(pov_cmd, str(tmp))
            t_pov.append(w)
    st = json.loads(stats_file.read_text())
    out = {"config": name, "what": what, "runs": runs, "tracer_wall": t_tracer,
           "tracer_rays": st["total_rays"], "tracer_shadow_rays": st["shadow_rays"],
           "approximations": export.notes}
    if t_pov:
        import re

        m = re.search(r"Shadow Ray Tests:\s+(\d+)", pov_log)
        r = re.search(r"(?m)^Rays:\s+(\d+)", pov_log)
        out.update(pov_wall=t_pov, pov_shadow_rays=int(m.group(1)) if m else None,
                   pov_rays=int(r.group(1)) if r else None,
                   ratio=statistics.median(t_tracer) / statistics.median(t_pov))
    return out


def _toml(data: dict) -> str:
    """Minimal TOML writer for the benchmark's generated scene (tables and arrays of tables)."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        return repr(v)

    lines = []
    for key, section in data.items():
        if isinstance(section, list):
            for item in section:
                lines.append(f"[[{key}]]")
                lines += [f"{k} = {val(v)}" for k, v in item.items()]
        elif key == "materials":
            for mname, m in section.items():
                lines.append(f"[materials.{mname}]")
                lines += [f"{k} = {val(v)}" for k, v in m.items()]
        else:
            lines.append(f"[{key}]")
            lines += [f"{k} = {val(v)}" for k, v in section.items()]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--pov-threads", type=int, default=2)
    ap.add_argument("--only", default="reference,area,area-grid")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    results = []
    with tempfile.TemporaryDirectory(prefix="bench-") as tmp:
        for name in args.only.split(","):
            results.append(run(name, args.runs, args.width, args.height, args.pov_threads,
                               Path(tmp)))
    print(f"| config | tracer wall s, median (min–max) | POV-Ray +WT{args.pov_threads} wall s "
          "| ratio | tracer rays | tracer Mrays/s | POV-Ray shadow rays |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        med = statistics.median(r["tracer_wall"])
        pov = _spread(r["pov_wall"]) if "pov_wall" in r else "n/a"
        ratio = f"{r['ratio']:.2f}" if "ratio" in r else "n/a"
        print(f"| {r['config']}: {r['what']} | {_spread(r['tracer_wall'])} | {pov} | {ratio} | "
              f"{r['tracer_rays']:,} | {r['tracer_rays'] / med / 1e6:.2f} | "
              f"{r.get('pov_shadow_rays') or 'n/a'} |")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
