"""Where a render's time goes: a cProfile of one in-process render, by stage.

Prints, for one scene rendered in a single process (no workers, so the profile sees every
call), the cumulative seconds of the pipeline's stages — nearest hits, shading, shadow
rays, the shapes' roots, spawning, refraction media — and the import time of the package
(``python -X importtime`` is the finer view of that). Run it on two checkouts to see where
a change moved the time (docs/speed.md quotes such a pair).

Usage::

    python benchmarks/profile_render.py [SCENE] [--width W --height H] [--top N]

``SCENE`` is a built-in scene name or a TOML file (default ``reference``).
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

#: stage name -> (file suffix, function name) whose cumulative time it reports
STAGES = {
    "nearest hit (World.intersect)": ("world.py", "intersect"),
    "direct light (Integrator.direct)": ("integrator.py", "direct"),
    "  shadow rays (Visibility.__call__)": ("shadows.py", "__call__"),
    "    of which transmittance": ("world.py", "transmittance"),
    "  light samples (illuminate)": (None, "illuminate"),
    "  highlights (_blinn)": ("integrator.py", "_blinn"),
    "refraction (Integrator.transmit)": ("integrator.py", "transmit"),
    "  media (Media.cross)": ("media.py", "cross"),
    "shape roots (all shapes)": ("shapes/", "roots"),
    "spawning (rays.spawn)": ("rays.py", "spawn"),
}


def stage_seconds(stats: pstats.Stats) -> dict[str, float]:
    """Cumulative seconds per stage of :data:`STAGES` (summed over matching functions)."""
    out = dict.fromkeys(STAGES, 0.0)
    for (file, _line, func), (_cc, _nc, _tt, ct, _callers) in stats.stats.items():
        for name, (suffix, fn) in STAGES.items():
            if func == fn and (suffix is None or suffix in file.replace("\\", "/")):
                out[name] += ct
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("scene", nargs="?", default="reference")
    p.add_argument("--width", type=int)
    p.add_argument("--height", type=int)
    p.add_argument("--top", type=int, default=12, help="also list the N costliest functions")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    from reference_tracer.render import render, with_overrides
    from reference_tracer.scene import load_scene
    imported = time.perf_counter() - t0
    scene = with_overrides(load_scene(args.scene), width=args.width, height=args.height)
    render(scene, workers=1)  # warm: first-call costs out of the profile
    prof = cProfile.Profile()
    start = time.perf_counter()
    prof.enable()
    render(scene, workers=1)
    prof.disable()
    total = time.perf_counter() - start
    stats = pstats.Stats(prof)
    print(f"scene {args.scene} {scene.image.width}x{scene.image.height}: render {total:.3f} s "
          f"under the profiler (import {imported:.3f} s)")
    for name, sec in stage_seconds(stats).items():
        print(f"  {name:38s} {sec:7.3f} s  {100 * sec / total:5.1f} %")
    if args.top:
        print(f"costliest {args.top} functions by own time:")
        stats.sort_stats("tottime").print_stats(args.top)
    return 0


if __name__ == "__main__":
    sys.exit(main())
