"""Memory bounded by design: peak memory set by the budget, not by the scene.

Each measurement runs in its own process (``hostile.memory_probe``) and reads the
high-water mark ``ru_maxrss`` before and after the render. The lights are at the
documented maxima (65 536 points in one light, a 256×256 grid, 262 144 points in all)
on a tiny image, so the light points, not the pixels, would dominate an unchunked
implementation (the issue's sphere light at the old maximum took ~50 MB per shading
point). Pixels: memory per pixel measured as the slope between two image sizes.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from reference_tracer import limits

TESTS = Path(__file__).resolve().parents[1]


def peak(case: str, w: int, h: int) -> int:
    p = subprocess.run([sys.executable, "-m", "hostile.memory_probe", case, str(w), str(h)],
                       cwd=TESTS, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    return int(p.stdout.split()[0])


@pytest.mark.parametrize("case,w,h", [("sphere_max", 16, 1), ("grid_max", 16, 1),
                                      ("total_max", 4, 1)])
@pytest.mark.slow
def test_light_points_at_the_maxima_stay_within_the_budget(case, w, h):
    used = peak(case, w, h)
    assert used < limits.MEMORY_BUDGET, f"{case}: {used / 2**20:.0f} MiB"
    # Tighter: all light points of one shading batch at once, (3 + 1) float64 per
    # point and pixel, would already take 16 · 65536 · 32 B = 32 MiB for one array.
    assert used < 32 << 20, f"{case}: {used / 2**20:.0f} MiB"


@pytest.mark.slow
def test_memory_per_pixel():
    small, large = peak("point", 256, 256), peak("point", 1024, 1024)
    per_pixel = (large - small) / (1024 * 1024 - 256 * 256)
    assert per_pixel < limits.BYTES_PER_PIXEL, f"{per_pixel:.1f} bytes per pixel"
    assert large < limits.MEMORY_BUDGET + limits.BYTES_PER_PIXEL * 1024 * 1024
