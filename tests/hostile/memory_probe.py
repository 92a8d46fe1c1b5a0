"""Peak memory of one render, run as ``python -m hostile.memory_probe CASE W H``.

Prints ``peak_bytes_above_baseline seconds``: ``ru_maxrss`` (the process's high-water
mark) after the render minus before it, so imports and the parsed scene do not count.
A separate process per measurement: the high-water mark only ever grows.
"""

from __future__ import annotations

import copy
import resource
import sys
import time

import numpy as np

from reference_tracer import limits
from reference_tracer.image import png16_writer
from reference_tracer.render import render
from reference_tracer.scene import parse_scene

from .strategies import ALL_SHAPES_SCENE

CASES = {
    # one light at the per-light cap
    "sphere_max": [{"type": "sphere", "center": [0, 0, 7], "radius": 0.5,
                    "samples": limits.MAX_LIGHT_POINTS}],
    "grid_max": [{"type": "window", "center": [0, 0, 7], "axis1": [1, 0, 0],
                  "axis2": [0, 1, 0], "strategy": "grid", "grid": [256, 256]}],
    # lights summing to the total cap
    "total_max": [{"type": "sphere", "center": [k, 0, 7], "radius": 0.5,
                   "samples": limits.MAX_LIGHT_POINTS}
                  for k in range(limits.MAX_TOTAL_LIGHT_POINTS // limits.MAX_LIGHT_POINTS)],
    "point": [{"type": "point", "position": [2, -3, 6]}],
}


def measure(case: str, width: int, height: int) -> tuple[int, float]:
    data = copy.deepcopy(ALL_SHAPES_SCENE)
    data["image"].update(width=width, height=height)
    if case != "point":  # one opaque hit per camera ray: the light points dominate
        data["objects"] = [data["objects"][0]]
    data["lights"] = CASES[case]
    scene = parse_scene(data)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    img, _ = render(scene, workers=1)
    with open("/dev/null", "wb") as f:
        png16_writer(img)(f)  # the PNG encoding counts too
    seconds = time.perf_counter() - t
    assert np.all(np.isfinite(img))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return (peak - base) * 1024, seconds  # ru_maxrss is in KiB on Linux


if __name__ == "__main__":
    b, s = measure(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
    print(b, f"{s:.2f}")
