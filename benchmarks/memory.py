"""Peak memory of the worst legal renders at the documented maxima (reference_tracer/limits.py).

    python benchmarks/memory.py [--pixels]

Each case runs in its own process (``tests/hostile/memory_probe.py``) and reports the
growth of the process's high-water mark ``ru_maxrss`` during the render and the 16-bit
PNG encoding (imports and the parsed scene excluded), and the time. Cases: one light at
65 536 points, a 256×256 grid, 262 144 light points in all (tiny images: the light points
dominate), and with ``--pixels`` the largest image, 4096×4096 = 2^24 pixels, of the
all-shapes scene with a point light (minutes).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1] / "tests"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pixels", action="store_true", help="also the 2^24-pixel image (slow)")
    args = p.parse_args()
    cases = [("sphere_max", 8, 6), ("grid_max", 8, 6), ("total_max", 4, 3)]
    if args.pixels:
        cases.append(("point", 4096, 4096))
    print("case         image      peak above baseline   time")
    for case, w, h in cases:
        out = subprocess.run([sys.executable, "-m", "hostile.memory_probe", case, str(w),
                              str(h)], cwd=TESTS, capture_output=True, text=True, check=True)
        used, seconds = out.stdout.split()
        print(f"{case:<12} {w}x{h:<8} {int(used) / 2**20:8.1f} MiB          {seconds} s",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
