"""Mutation testing of the suite itself: mutate the tracer's optics kernels, let
``optics-checks run --impl reference`` kill the mutants.

Why an AST mutator and not mutmut or cosmic-ray (both install from PyPI): mutmut 3 only
drives pytest (its trampolines need the test runner), and the killer here must be the
``optics-checks`` command alone; cosmic-ray takes any test command but mutates the files in
place and has no way to keep the set to the kernel *functions* named below (its operator
set on these modules gives thousands of mutants, hours of CPU on this machine). This
mutator keeps the set focused:

* targets: ``reference_tracer/optics.py``, ``roots.py``, ``sampling.py``, ``vec.py`` (every
  function), ``lights/attenuation.py`` (``attenuation``), ``shapes/*.py`` (the ``roots``
  method of every shape: the ray intersections);
* operators: ``+``↔``−``, ``*``↔``/``, ``<``↔``<=``, ``>``↔``>=``, ``==``↔``!=``, ``&``↔``|``,
  ``and``↔``or``, unary ``−x``→``x``, ``np.minimum``↔``np.maximum``, ``np.where(c, a, b)``
  → ``np.where(c, b, a)``, a numeric constant ``c`` → ``c + 1`` (``0.5`` → ``1.5``) and
  ``2.0`` → ``1.0``;
* each mutant is one change, written into a temporary copy of ``reference_tracer`` that is
  put first on ``PYTHONPATH`` with a snapshot of ``optics_checks`` (the worktree is never
  modified, and editing it during a run changes nothing), and judged by one fresh
  ``python -m optics_checks run --impl reference`` process: killed when it exits non-zero
  or times out, survived when it exits 0.

Usage::

    nice -n 10 python benchmarks/mutation.py [--max 200] [--seed 13] [--timeout 180]
                                             [--only optics,roots] [--json out.json]
                                             [--list] [--ids 3,17]
"""

from __future__ import annotations

import argparse
import ast
import copy
import dataclasses
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "reference_tracer"

#: target file (relative to the package) -> function names (None: every function)
TARGETS: dict[str, frozenset[str] | None] = {
    "optics.py": None,
    "roots.py": None,
    "sampling.py": None,
    "vec.py": None,
    "lights/attenuation.py": frozenset({"attenuation"}),
    **{f"shapes/{p.name}": frozenset({"roots"})
       for p in sorted((PACKAGE / "shapes").glob("*.py")) if p.name not in ("__init__.py",
                                                                             "base.py")},
}

_BINOPS = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
           ast.BitAnd: ast.BitOr, ast.BitOr: ast.BitAnd}
_CMPOPS = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
           ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}
_SWAPS = {"minimum": "maximum", "maximum": "minimum"}


@dataclasses.dataclass(frozen=True)
class Mutant:
    """One single-point change: file, function, line, column, and what changes."""

    id: int
    file: str
    function: str
    line: int
    col: int
    kind: str
    before: str
    after: str


def _functions(tree: ast.Module, names: frozenset[str] | None) -> Iterator[ast.FunctionDef]:
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and (names is None or node.name in names):
            if ast.get_docstring(node) is not None or node.body:
                yield node


def _candidates(node: ast.AST) -> Iterator[tuple[str, str, str]]:
    """(kind, before, after) descriptions of the mutations applicable at ``node``."""
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        yield "binop", type(node.op).__name__, _BINOPS[type(node.op)].__name__
    elif isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _CMPOPS:
        yield "compare", type(node.ops[0]).__name__, _CMPOPS[type(node.ops[0])].__name__
    elif isinstance(node, ast.BoolOp):
        yield "boolop", type(node.op).__name__, "Or" if isinstance(node.op, ast.And) else "And"
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        yield "unary", "-x", "x"
    elif isinstance(node, ast.Attribute) and node.attr in _SWAPS:
        yield "call", node.attr, _SWAPS[node.attr]
    elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
          and node.func.attr == "where" and len(node.args) == 3):
        yield "where", "where(c, a, b)", "where(c, b, a)"
    elif (isinstance(node, ast.Constant) and isinstance(node.value, int | float)
          and not isinstance(node.value, bool)):
        yield "constant", repr(node.value), repr(node.value + 1)
        if node.value == 2.0:
            yield "constant", repr(node.value), "1.0"


def _docstring_nodes(func: ast.FunctionDef) -> set[int]:
    body = func.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        return {id(body[0].value)}
    return set()


def enumerate_mutants() -> list[Mutant]:
    """Every mutation point of the targets, in a stable order."""
    out: list[Mutant] = []
    for rel, names in TARGETS.items():
        tree = ast.parse((PACKAGE / rel).read_text(encoding="utf-8"))
        for func in _functions(tree, names):
            skip = _docstring_nodes(func)
            for node in ast.walk(func):
                if id(node) in skip or not hasattr(node, "lineno"):
                    continue
                for kind, before, after in _candidates(node):
                    out.append(Mutant(len(out), rel, func.name, node.lineno, node.col_offset,
                                      kind, before, after))
    return out


class _Apply(ast.NodeTransformer):
    def __init__(self, m: Mutant):
        self.m = m
        self.done = False

    def generic_visit(self, node: ast.AST) -> ast.AST:
        node = super().generic_visit(node)
        m = self.m
        if (self.done or getattr(node, "lineno", None) != m.line
                or getattr(node, "col_offset", None) != m.col):
            return node
        for kind, before, after in _candidates(node):
            if (kind, before, after) != (m.kind, m.before, m.after):
                continue
            self.done = True
            if kind == "binop":
                node.op = getattr(ast, after)()
            elif kind == "compare":
                node.ops = [getattr(ast, after)()]
            elif kind == "boolop":
                node.op = getattr(ast, after)()
            elif kind == "unary":
                return node.operand
            elif kind == "call":
                node.attr = after
            elif kind == "where":
                node.args = [node.args[0], node.args[2], node.args[1]]
            elif kind == "constant":
                node.value = type(node.value)(ast.literal_eval(after))
            return node
        return node


def mutated_source(m: Mutant) -> str:
    """The source of ``m.file`` with mutant ``m`` applied."""
    tree = ast.parse((PACKAGE / m.file).read_text(encoding="utf-8"))
    t = _Apply(m)
    tree = t.visit(copy.deepcopy(tree))
    if not t.done:
        raise RuntimeError(f"mutant {m.id} did not apply")
    return ast.unparse(ast.fix_missing_locations(tree))


def run_killer(pythonpath: Path, timeout: float) -> tuple[str, float, list[str]]:
    """Run ``optics-checks run --impl reference`` with ``pythonpath`` first on the path.

    Returns (status, seconds, failing checks): status ``killed``, ``survived`` or
    ``timeout`` (a timeout kills).
    """
    env = dict(os.environ, PYTHONPATH=f"{pythonpath}{os.pathsep}{os.environ.get('PYTHONPATH', '')}",
               PYTHONDONTWRITEBYTECODE="1")
    start = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl",
                               "reference"], env=env, capture_output=True, text=True,
                              timeout=timeout, cwd=pythonpath)
    except subprocess.TimeoutExpired:
        return "timeout", time.perf_counter() - start, []
    seconds = time.perf_counter() - start
    failing = [line.split()[0] for line in proc.stdout.splitlines()
               if len(line.split()) > 1 and line.split()[1] in ("FAILED", "ERROR")]
    if proc.returncode == 0:
        return "survived", seconds, []
    if not failing:
        failing = [(proc.stderr.strip().splitlines() or ["exit status"])[-1][:120]]
    return "killed", seconds, failing


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=200, help="mutants to run (a seeded sample)")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds per mutant")
    ap.add_argument("--only", help="comma-separated target stems, e.g. optics,roots,sphere")
    ap.add_argument("--ids", help="comma-separated mutant ids to run (overrides --max)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--json", metavar="FILE", help="write every result as JSON")
    args = ap.parse_args(argv)
    mutants = enumerate_mutants()
    if args.only:
        stems = {s.strip() for s in args.only.split(",") if s.strip()}
        mutants = [m for m in mutants if Path(m.file).stem in stems]
    if args.ids:
        try:
            want = {int(i) for i in args.ids.split(",") if i.strip()}
        except ValueError:
            print(f"mutation.py: --ids must be integers, got {args.ids!r}", file=sys.stderr)
            return 2
        chosen = [m for m in mutants if m.id in want]
    else:
        chosen = sorted(random.Random(args.seed).sample(mutants, min(args.max, len(mutants))),
                        key=lambda m: m.id)
    if args.list:
        for m in chosen:
            print(f"{m.id:4d} {m.file}:{m.line}:{m.col} {m.function} {m.kind} "
                  f"{m.before} -> {m.after}")
        print(f"{len(chosen)} of {len(mutants)} mutation points")
        return 0
    results = []
    with tempfile.TemporaryDirectory(prefix="mutation_") as tmp:
        work = Path(tmp)
        pkg = work / "reference_tracer"
        shutil.copytree(PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
        # a snapshot of the suite too: edits to the worktree during a run change nothing
        shutil.copytree(ROOT / "optics_checks", work / "optics_checks",
                        ignore=shutil.ignore_patterns("__pycache__"))
        status, secs, failing = run_killer(work, args.timeout)
        print(f"baseline (unmutated copy): {status} in {secs:.1f} s", flush=True)
        if status != "survived":
            print(f"mutation.py: the unmutated tracer fails the suite ({failing}); fix that "
                  "first", file=sys.stderr)
            return 2
        for m in chosen:
            target = pkg / m.file
            original = target.read_text(encoding="utf-8")
            target.write_text(mutated_source(m), encoding="utf-8")
            try:
                status, secs, failing = run_killer(work, args.timeout)
            finally:
                target.write_text(original, encoding="utf-8")
            row = {**dataclasses.asdict(m), "status": status, "seconds": round(secs, 1),
                   "killed_by": failing}
            results.append(row)
            print(f"{m.id:4d} {status:8s} {secs:5.1f}s {m.file}:{m.line} {m.function} "
                  f"{m.kind} {m.before} -> {m.after}  {' '.join(failing[:4])}", flush=True)
    killed = sum(r["status"] != "survived" for r in results)
    print(f"\nmutation score: {killed}/{len(results)} killed "
          f"({100 * killed / max(1, len(results)):.1f} %) of {len(chosen)} sampled from "
          f"{len(mutants)} mutation points")
    for r in results:
        if r["status"] == "survived":
            print(f"  survived {r['id']}: {r['file']}:{r['line']} {r['function']} {r['kind']} "
                  f"{r['before']} -> {r['after']}")
    if args.json:
        Path(args.json).write_text(json.dumps({"points": len(mutants), "results": results},
                                              indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
