"""CPU time of ``render_area_light``'s analysis, an earlier revision's beside the current one.

Renders the check's scenes once with the reference, then runs the check on those images
(``render_all`` answered from them: the analysis alone), alternating the module as of
``--old`` (``git show``) and the current one, and prints each side's median CPU-s and
whether the two outcomes agree field by field (docs/render-checks.md, "Timings")::

    nice -n 5 python benchmarks/area_light_cost.py --old 9c349e0 --runs 5

The first call of each side is left out of the medians (it fills the current module's
floor-point cache, which a process running the check more than once, the render controls'
tests, keeps).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script
    sys.path.insert(0, str(ROOT))

from benchmarks.check_revision import load_revision  # noqa: E402


def fields(outcome) -> tuple:
    """What a run record keeps of an outcome (the artefact directory aside)."""
    return (outcome.passed, outcome.worst_error, outcome.bound, outcome.bound_kind,
            repr(outcome.counterexample), outcome.cases, outcome.message,
            repr(outcome.details))


def main(argv: list[str] | None = None) -> int:
    """Time both sides; exit status 1 if their outcomes differ."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--old", required=True, help="git revision to compare against")
    ap.add_argument("--runs", type=int, default=5, help="timed calls per side (default 5)")
    args = ap.parse_args(argv)

    from scipy.optimize import least_squares  # noqa: F401  (its import is not the analysis)

    from optics_checks.adapters.reference import ReferenceAdapter
    from optics_checks.checks import render_area_light as new
    from optics_checks.protocol import Subject

    old = load_revision(args.old, "render_area_light")
    s = Subject(ReferenceAdapter())
    imgs = new.render_all(s, new.light_scenes(s))
    sides = {"old": old, "new": new}
    times: dict[str, list[float]] = {k: [] for k in sides}
    out = {}
    for mod in sides.values():
        mod.render_all = lambda s, scenes: imgs
    for run in range(args.runs + 1):
        for name, mod in sides.items():
            t = time.process_time()
            with np.errstate(all="ignore"):
                out[name] = mod.render_area_light(s)
            if run:
                times[name].append(time.process_time() - t)
    same = fields(out["old"]) == fields(out["new"])
    for name in sides:
        print(f"{name}: median {statistics.median(times[name]):.3f} CPU-s "
              f"({', '.join(f'{t:.3f}' for t in times[name])})")
    print("outcomes identical" if same else "OUTCOMES DIFFER")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
