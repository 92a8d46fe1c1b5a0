"""The render group on several renderers, as one markdown verdict table (docs/peers.md).

``python benchmarks/peer_verdicts.py --out DIR reference povray mitsuba cycles luxcore``
runs ``optics-checks run --impl X --only render --timeout T --json DIR/X.json`` (``--only``
names other checks) for each
renderer whose JSON is not in DIR yet (``--rerun`` to run them all again), then prints one
row per check and one column per renderer: status, worst error / bound, seconds. The
per-check timeout ``T`` is ``--timeout`` (default 3600 s: LuxCore's two-mirror check alone
renders 16 scenes on one thread).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

SHORT = {"passed": "pass", "failed": "**fail**", "skipped": "skip", "error": "**error**"}


def run(impl: str, out: Path, timeout: float = 3600.0, only: str = "render") -> dict:
    """The run record of ``impl``'s checks ``only`` (cached as ``out/impl.json``)."""
    path = out / f"{impl}.json"
    if not path.exists():
        subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl", impl,
                        "--only", only, "--timeout", f"{timeout:g}", "--json", str(path)],
                       stdout=subprocess.DEVNULL, check=False)
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(record, dict) or not isinstance(record.get("results"), list):
            raise ValueError("no results list")
    except (OSError, UnicodeDecodeError, ValueError) as exc:  # a cached file is an input too
        print(f"peer_verdicts: {path}: not a run record of optics-checks ({exc}); "
              "delete it or pass --rerun", file=sys.stderr)
        raise SystemExit(2) from None
    return record


def cell(r: dict) -> str:
    """``status worst / bound (s)`` of one result."""
    text = SHORT.get(r["status"], r["status"])
    if r.get("worst_error") is not None and r.get("bound") is not None:
        text += f" {r['worst_error']:.3g} / {r['bound']:.3g}"
    return f"{text} ({r['seconds']:.1f} s)"


def table(records: dict[str, dict]) -> str:
    """The markdown verdict table of ``{renderer: run record}``."""
    names = list(records)
    checks: list[str] = []
    for rec in records.values():
        checks += [r["name"] for r in rec["results"] if r["name"] not in checks]
    lines = ["| check | " + " | ".join(names) + " |",
             "|---|" + "---|" * len(names)]
    by = {n: {r["name"]: r for r in rec["results"]} for n, rec in records.items()}
    for c in checks:
        lines.append(f"| `{c}` | " + " | ".join(cell(by[n][c]) if c in by[n] else "-"
                                                for n in names) + " |")
    totals = []
    for rec in records.values():
        k = rec["counts"]
        totals.append(f"{k.get('passed', 0)} pass, {k.get('failed', 0)} fail, "
                      f"{k.get('skipped', 0)} skip, {rec['seconds']:.0f} s")
    lines.append("| **total** | " + " | ".join(totals) + " |")
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("impls", nargs="+", help="short names, e.g. reference povray cycles")
    p.add_argument("--out", required=True, help="directory of the run records")
    p.add_argument("--rerun", action="store_true", help="run every renderer again")
    p.add_argument("--timeout", type=float, default=3600.0,
                   help="seconds one check may run (0: no limit; default 3600)")
    p.add_argument("--only", default="render",
                   help="checks or groups to run, as optics-checks run --only (default render)")
    args = p.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.rerun:
        for impl in args.impls:
            (out / f"{impl}.json").unlink(missing_ok=True)
    print(table({impl: run(impl, out, args.timeout, args.only) for impl in args.impls}))


if __name__ == "__main__":
    main()
