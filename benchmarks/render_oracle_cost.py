"""CPU time of ``render_oracle``'s oracle, an earlier revision's beside the current one.

Loads ``optics_checks/checks/render_oracle.py`` as of ``--old`` (``git show``) beside the
current module and times ``predict(sc, chosen_pixels(sc, SEED))`` over the eight
``scenes_for()`` scenes, alternating old / current at the old pixel count / current, and
prints the medians and the judged pixel counts (docs/render-checks.md, ``render_oracle``,
"Time")::

    nice -n 10 python benchmarks/render_oracle_cost.py --old e856798 --runs 5
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script
    sys.path.insert(0, str(ROOT))

from benchmarks.check_revision import load_revision  # noqa: E402


def oracle_seconds(mod: ModuleType, n_pixels: int) -> tuple[float, int]:
    """CPU seconds of the oracle over the check's scenes, and the judged pixels."""
    mod.N_PIXELS = n_pixels
    t, judged = time.process_time(), 0
    for sc in mod.scenes_for(None).values():
        judged += int(mod.predict(sc, mod.chosen_pixels(sc, mod.SEED)).judged.sum())
    return time.process_time() - t, judged


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", default="e856798", help="git revision to compare with")
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args(argv)
    if args.runs < 1:
        print("render_oracle_cost.py: --runs must be >= 1", file=sys.stderr)
        return 2
    from optics_checks.checks import render_oracle as new

    old = load_revision(args.old, "render_oracle")
    old_n = old.N_PIXELS
    cases = {f"{args.old} @ {old_n} px": (old, old_n),
             f"current @ {old_n} px": (new, old_n),
             f"current @ {new.N_PIXELS} px": (new, new.N_PIXELS)}
    times: dict[str, list[float]] = {k: [] for k in cases}
    judged: dict[str, int] = {}
    for _ in range(args.runs):
        for name, (mod, n) in cases.items():
            seconds, judged[name] = oracle_seconds(mod, n)
            times[name].append(seconds)
    for name, ts in times.items():
        print(f"{name:>24}: median {statistics.median(ts):.3f} s CPU "
              f"({min(ts):.3f}-{max(ts):.3f}), {judged[name]} px judged")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
