"""Does a render depend on the ray cap? The render group's images with the cap forced.

``integrator.ray_cap`` sets how many rays one generation may hold; a generation over it is
split (``integrator.split``): by pixel ranges, which keeps every pixel's sums, or, for the
rays of one pixel, by halves, which regroups them. This renders every image the render
group renders (the driver's recorder, on a copy of the tracer) once as it is and once per
forced cap, and prints which images change and by how much (docs/render-checks.md,
"twelfth round").

    python benchmarks/ray_cap_sweep.py double,half,unbounded,1024
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks import mutation, mutation_render  # noqa: E402

#: What each named cap returns, given the original ``_ray_cap0``.
CAPS = {"double": "2 * _ray_cap0(scene, budget, tree)",
        "half": "max(1, _ray_cap0(scene, budget, tree) // 2)",
        "plus1": "_ray_cap0(scene, budget, tree) + 1",
        "unbounded": "1 << 40"}


def sweep(caps: list[str]) -> list[dict]:
    """One row per cap: images compared, those that differ, the largest |Δ|."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="ray_cap_sweep_") as tmp:
        work = mutation._workdir(mutation_render.PROFILE, Path(tmp) / "w0")
        mutation_render._record(work, Path(tmp) / "ref")
        target = work / mutation_render.PACKAGE.name / "integrator.py"
        original = target.read_text(encoding="utf-8")
        for i, cap in enumerate(caps):
            body = CAPS[cap] if cap in CAPS else str(int(cap))
            target.write_text(original + "\n_ray_cap0 = ray_cap\n\n\ndef ray_cap(scene, budget="
                              f"MEMORY_BUDGET, tree=False):\n    return {body}\n",
                              encoding="utf-8")
            out = Path(tmp) / f"cap{i}"
            failing = mutation_render._record(work, out)
            target.write_text(original, encoding="utf-8")
            cmp = mutation_render.compare_recordings(Path(tmp) / "ref", out)
            rows.append({"cap": cap, "images": cmp["images"], "differ": cmp["differ"],
                         "max_abs": cmp["max_abs"], "failing": failing})
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("caps", help="comma-separated: double, half, plus1, unbounded or a number")
    args = ap.parse_args(argv)
    caps = args.caps.split(",")
    bad = [c for c in caps if c not in CAPS and not c.isdigit()]
    if bad:
        ap.error(f"caps: {bad[0]!r} is not one of {', '.join(CAPS)} or a whole number")
    for row in sweep(caps):
        print(json.dumps(row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
