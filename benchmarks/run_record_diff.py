"""Field-by-field comparison of two ``optics-checks run --json`` records, times aside.

A speed-up of the checks must leave every verdict, measured value, bound, case count,
message and counterexample as it was. Run the whole suite on both revisions and compare::

    optics-checks run --impl reference --json before.json      # on the old revision
    optics-checks run --impl reference --json after.json       # on the new one
    python benchmarks/run_record_diff.py before.json after.json

Only what a run's timing or its moment decides is left out: the run's ``started``,
``seconds``, ``check_seconds`` and ``report_seconds``, the ``command`` line, and each
result's ``seconds``. Every other field is compared exactly (floats bit for bit, as JSON
writes them). Exit status 1 when anything differs, each difference printed on a line; 2,
with one line, when a file is not a run record.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script
    sys.path.insert(0, str(ROOT))

import safe_io  # noqa: E402
from safe_io.text import one_line  # noqa: E402

#: Top-level fields of a run record that time or the command line decide.
RUN_TIMES = ("started", "seconds", "check_seconds", "report_seconds", "command")
#: Fields of one check's result that time decides.
RESULT_TIMES = ("seconds",)


def differences(a: Any, b: Any, where: str = "") -> list[str]:
    """Paths (``results[name].field...``) at which ``a`` and ``b`` differ, with both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b:
                out.append(f"{where}.{k}: only in {'after' if k in b else 'before'}")
            else:
                out += differences(a[k], b[k], f"{where}.{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} items before, {len(b)} after"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True))
                for d in differences(x, y, f"{where}[{i}]")]
    both_nan = a != a and b != b  # (NaN, written as JSON's NaN, equals itself here)
    if type(a) is not type(b) or (a != b and not both_nan):
        return [f"{where}: {a!r} before, {b!r} after"]
    return []


def compare(before: dict, after: dict) -> list[str]:
    """Every difference between two run records outside :data:`RUN_TIMES` and
    :data:`RESULT_TIMES`; results are matched by check name, in order."""
    strip = {k: v for k, v in before.items() if k not in RUN_TIMES and k != "results"}
    out = differences(strip, {k: v for k, v in after.items()
                              if k not in RUN_TIMES and k != "results"})
    names_a = [r["name"] for r in before["results"]]
    names_b = [r["name"] for r in after["results"]]
    if names_a != names_b:
        return [*out, f"results: checks {names_a} before, {names_b} after"]
    for ra, rb in zip(before["results"], after["results"], strict=True):
        out += differences({k: v for k, v in ra.items() if k not in RESULT_TIMES},
                           {k: v for k, v in rb.items() if k not in RESULT_TIMES},
                           f"results[{ra['name']}]")
    return out


def main(argv: list[str] | None = None) -> int:
    """Print the differences; exit status 1 if there are any."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    args = ap.parse_args(argv)
    try:
        recs = [safe_io.read_json(p, max_bytes=256 << 20) for p in (args.before, args.after)]
        diff = compare(*recs)
    except (safe_io.ReadError, KeyError, TypeError, AttributeError) as e:
        print(f"run_record_diff: not two run records: {one_line(str(e))}",
              file=sys.stderr)
        return 2
    for line in diff:
        print(line)
    n = len(recs[0]["results"])
    print(f"{n} results: identical apart from times" if not diff else
          f"{len(diff)} differences")
    return 1 if diff else 0


if __name__ == "__main__":
    raise SystemExit(main())
