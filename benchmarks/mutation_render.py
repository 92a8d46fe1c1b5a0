"""Rule coverage of the render checks: mutate the tracer's shading and visibility code, let
``optics-checks run --impl reference --only render`` alone kill the mutants.

A thin profile over :mod:`benchmarks.mutation` (its :class:`Mutant`, operator set and
:func:`mutated_source`; each mutant is one change written into a temporary copy of
``reference_tracer``, the worktree is never modified):

* targets: every function of ``integrator.py``, ``shadows.py``, ``lights/*.py``,
  ``media.py``, ``camera.py`` and ``image.py``, except the lights' POV-Ray export
  (:data:`EXCLUDED`);
* killer: one fresh ``python -m optics_checks run --impl reference --only render`` process
  per mutant (killed: non-zero exit or timeout; survived: exit 0);
* sample: stratified by file, ``--max`` mutants in all, each file's share proportional to
  its mutation points (at least one), drawn with ``--seed``;
* reach: one in-process run of the render group under ``sys.settrace`` records which
  lines of the targets execute; a mutant on a line never executed is reported as
  **unreached** (the render checks never run that code: it survives without a verdict).

The score is killed / (sampled − argued equivalent), with a Clopper–Pearson 95 %
interval (``scipy.stats.binomtest``); ``--equivalent ID,ID`` names mutants argued
equivalent after reading them (docs/render-checks.md lists each with its argument).

Usage::

    nice -n 10 python benchmarks/mutation_render.py [--max 80] [--seed 23] [--timeout 120]
        [--json out.json] [--list] [--ids 3,17] [--equivalent 5,9]
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from scipy.stats import binomtest

from benchmarks.mutation import Mutant, _candidates, _docstring_nodes, mutated_source

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "reference_tracer"

#: Target files (relative to the package); every function in each.
TARGETS = ("integrator.py", "shadows.py", "media.py", "camera.py", "image.py",
           *sorted(f"lights/{p.name}" for p in (PACKAGE / "lights").glob("*.py")
                   if p.name != "__init__.py"))

#: Functions left out: the POV-Ray export of each light (SDL text, judged by the golden
#: POV-Ray comparisons, never called by a reference render).
EXCLUDED = frozenset({"povray", "_povray_grid"})

KILLER = ["-m", "optics_checks", "run", "--impl", "reference", "--only", "render"]


def enumerate_mutants() -> list[Mutant]:
    """Every mutation point of the targets' functions (methods included), stable order."""
    out: list[Mutant] = []
    for rel in TARGETS:
        tree = ast.parse((PACKAGE / rel).read_text(encoding="utf-8"))
        for func in ast.walk(tree):
            if not isinstance(func, ast.FunctionDef) or func.name in EXCLUDED:
                continue
            skip = _docstring_nodes(func)
            for node in ast.walk(func):
                if id(node) in skip or not hasattr(node, "lineno"):
                    continue
                for kind, before, after in _candidates(node):
                    out.append(Mutant(len(out), rel, func.name, node.lineno, node.col_offset,
                                      kind, before, after))
    # a nested function is walked twice (itself and its parent): keep one of each point
    seen, unique = set(), []
    for m in out:
        key = (m.file, m.line, m.col, m.kind, m.before, m.after)
        if key not in seen:
            seen.add(key)
            unique.append(dataclasses.replace(m, id=len(unique)))
    return unique


def stratified(mutants: list[Mutant], total: int, seed: int) -> list[Mutant]:
    """``total`` mutants, each file's share proportional to its points (at least 1)."""
    rng = random.Random(seed)
    by_file: dict[str, list[Mutant]] = {}
    for m in mutants:
        by_file.setdefault(m.file, []).append(m)
    n = len(mutants)
    chosen = []
    for ms in by_file.values():
        k = min(len(ms), max(1, round(total * len(ms) / n)))
        chosen += rng.sample(ms, k)
    return sorted(chosen, key=lambda m: m.id)


def executed_lines() -> dict[str, set[int]]:
    """Lines of the targets executed by one in-process run of the render group."""
    from optics_checks import run_checks
    from optics_checks.adapters.reference import ReferenceAdapter

    files = {str((PACKAGE / rel).resolve()): rel for rel in TARGETS}
    hit: dict[str, set[int]] = {rel: set() for rel in TARGETS}

    def tracer(frame, event, arg):
        rel = files.get(frame.f_code.co_filename)
        if rel is None:
            return None
        if event == "line":
            hit[rel].add(frame.f_lineno)
        return tracer

    sys.settrace(tracer)
    try:
        results = run_checks(ReferenceAdapter(), ["render"])
    finally:
        sys.settrace(None)
    bad = [r.name for r in results if not r.ok]
    if bad:
        raise RuntimeError(f"the unmutated reference fails {bad}")
    return hit


def reached(m: Mutant, lines: dict[str, set[int]]) -> bool:
    """Whether the statement holding the mutation point executes (its first line, or any
    line of a multi-line expression starting there)."""
    return m.line in lines.get(m.file, set())


def run_killer(pythonpath: Path, timeout: float) -> tuple[str, float, list[str]]:
    """The render group in a fresh process with ``pythonpath`` first on the path."""
    env = dict(os.environ, PYTHONPATH=f"{pythonpath}{os.pathsep}"
               f"{os.environ.get('PYTHONPATH', '')}", PYTHONDONTWRITEBYTECODE="1")
    start = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, *KILLER], env=env, capture_output=True,
                              text=True, timeout=timeout, cwd=pythonpath)
    except subprocess.TimeoutExpired:
        return "timeout", time.perf_counter() - start, []
    seconds = time.perf_counter() - start
    if proc.returncode == 0:
        return "survived", seconds, []
    failing = [line.split()[0] for line in proc.stdout.splitlines()
               if len(line.split()) > 1 and line.split()[1] in ("failed", "error",
                                                                   "FAILED", "ERROR")]
    if not failing:
        failing = [(proc.stderr.strip().splitlines() or ["exit status"])[-1][:120]]
    return "killed", seconds, failing


def score(results: list[dict], equivalent: set[int]) -> dict:
    """Killed / non-equivalent with a Clopper–Pearson 95 % interval."""
    judged = [r for r in results if r["id"] not in equivalent]
    killed = sum(r["status"] != "survived" for r in judged)
    n = len(judged)
    ci = binomtest(killed, n).proportion_ci(0.95) if n else None
    return {"killed": killed, "non_equivalent": n, "equivalent": len(results) - n,
            "score": killed / n if n else None,
            "ci95": None if ci is None else [ci.low, ci.high]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--ids", help="comma-separated mutant ids (overrides --max)")
    ap.add_argument("--equivalent", default="", help="ids argued equivalent")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args(argv)
    try:
        want = {int(i) for i in args.ids.split(",") if i.strip()} if args.ids else None
        equivalent = {int(i) for i in args.equivalent.split(",") if i.strip()}
    except ValueError:
        print("mutation_render.py: --ids and --equivalent must be integers", file=sys.stderr)
        return 2
    mutants = enumerate_mutants()
    chosen = ([m for m in mutants if m.id in want] if want is not None
              else stratified(mutants, args.max, args.seed))
    if args.list:
        for m in chosen:
            print(f"{m.id:4d} {m.file}:{m.line}:{m.col} {m.function} {m.kind} "
                  f"{m.before} -> {m.after}")
        print(f"{len(chosen)} of {len(mutants)} mutation points")
        return 0
    lines = executed_lines()
    # run in a seeded random order: any prefix of the run is a stratified-looking sample
    order = list(chosen)
    random.Random(args.seed + 1).shuffle(order)
    results = []
    with tempfile.TemporaryDirectory(prefix="mutation_render_") as tmp:
        work = Path(tmp)
        pkg = work / "reference_tracer"
        shutil.copytree(PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(ROOT / "optics_checks", work / "optics_checks",
                        ignore=shutil.ignore_patterns("__pycache__"))
        status, secs, failing = run_killer(work, args.timeout)
        print(f"baseline (unmutated copy): {status} in {secs:.1f} s", flush=True)
        if status != "survived":
            print(f"mutation_render.py: the unmutated tracer fails ({failing})", file=sys.stderr)
            return 2
        for m in order:
            row = {**dataclasses.asdict(m), "reached": reached(m, lines)}
            if not row["reached"]:
                row.update(status="survived", seconds=0.0, killed_by=[], note="unreached")
            else:
                target = pkg / m.file
                original = target.read_text(encoding="utf-8")
                target.write_text(mutated_source(m), encoding="utf-8")
                try:
                    status, secs, failing = run_killer(work, args.timeout)
                finally:
                    target.write_text(original, encoding="utf-8")
                row.update(status=status, seconds=round(secs, 1), killed_by=failing)
            results.append(row)
            print(f"{m.id:4d} {row['status']:8s} {row['seconds']:5.1f}s {m.file}:{m.line} "
                  f"{m.function} {m.kind} {m.before} -> {m.after}"
                  f"{'  (unreached)' if not row['reached'] else ''}  "
                  f"{' '.join(row['killed_by'][:4])}", flush=True)
            if args.json:  # after every mutant: a stopped run keeps its results
                _write(args.json, len(mutants), results, equivalent)
    summary = score(results, equivalent)
    reached_only = score([r for r in results if r["reached"]], equivalent)
    print(f"\n{len(chosen)} sampled of {len(mutants)} mutation points; all sampled: "
          f"{summary}; reached only: {reached_only}")
    for r in results:
        if r["status"] == "survived":
            print(f"  survived {r['id']}: {r['file']}:{r['line']} {r['function']} {r['kind']} "
                  f"{r['before']} -> {r['after']}{' (unreached)' if not r['reached'] else ''}")
    if args.json:
        _write(args.json, len(mutants), results, equivalent)
    return 0


def _write(path: str, points: int, results: list[dict], equivalent: set[int]) -> None:
    Path(path).write_text(json.dumps({
        "points": points, "summary": score(results, equivalent),
        "reached_summary": score([r for r in results if r["reached"]], equivalent),
        "results": results}, indent=1), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
