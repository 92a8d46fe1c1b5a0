"""Coverage selection for the mutation drivers: judge a mutant by the checks that execute
its site, the same answer as the whole killer at a fraction of its cost.

Standard practice in mutation tools (PIT, mutmut's ``--use-coverage``, Stryker's
``coverageAnalysis: perTest``): a deterministic check that never executes the mutated
code behaves exactly as on the unmutated tracer, where every check passes, so only the
checks that cover the mutant's site can kill it. docs/function-checks.md §4 ("Coverage
selection") states the argument and what is conservative.

* **The map** (:func:`coverage_map`): for every check of the default run and of the render
  group, the lines of ``reference_tracer`` it executes, measured with coverage.py, each
  check in its own fresh ``optics-checks run --impl reference --only CHECK`` process
  (:data:`_CHILD`), so that no render cache or memo of another check can hide a
  dependency; coverage's multiprocessing support measures the implementation's child
  process too (its end is made graceful, so that the child saves its data instead of
  being killed). One more process records what importing every tracer module executes.
  The map is cached in ``.cache/mutation-coverage/KEY.json``, keyed by a hash of every
  file of ``reference_tracer`` and ``optics_checks`` (the enumerated files and the
  checks), of this module's child script and of the Python and coverage versions.
* **The site** (:func:`site`): the lines of the innermost statement holding the mutant
  (decorators included). A mutant outside every function body (module constants, class
  bodies, ``def`` lines, decorators, default arguments, annotations), or whose statement
  shares a line with what importing the modules executes, is **import time**: every check
  is run.
* **The selection** (:func:`select_for`): the checks (among the killer's) that executed a
  line of the site. None of them: the mutant is **not covered**, recorded as its own
  status (a survivor of every killer, never a kill), without a run.

Usage::

    python benchmarks/mutation_coverage.py build      # (re)build the map, print its cost
    python benchmarks/mutation_coverage.py show --profile functions|render ID [ID …]
    python benchmarks/mutation_coverage.py compare FULL.jsonl SELECTED.jsonl

and ``--select coverage`` of ``benchmarks/mutation.py`` and ``benchmarks/mutation_render.py``.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import functools
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

PACKAGE = ROOT / "reference_tracer"
CHECKS = ROOT / "optics_checks"
CACHE = ROOT / ".cache" / "mutation-coverage"

#: The measured process: ``optics-checks run --impl reference --only CHECK`` (or, for
#: ``:import``, an import of every tracer module), with the implementation's child ended
#: at EOF on its channel instead of by SIGKILL, so that coverage's multiprocessing hook
#: saves the child's lines (the checks and their answers are unchanged: the child has
#: answered every request when the parent stops it).
_CHILD = r'''
import sys
from optics_checks import isolation

_stop = isolation.ChildRunner.stop


def _graceful_stop(self):
    if self._conn is not None:
        self._conn.close()
        self._conn = None
    if self._proc is not None:
        self._proc.join(300)
    _stop(self)


isolation.ChildRunner.stop = _graceful_stop
if sys.argv[1] == ":import":
    import importlib
    import pkgutil

    import reference_tracer

    for info in pkgutil.walk_packages(reference_tracer.__path__, "reference_tracer."):
        if not info.name.endswith(".__main__"):  # the command line itself
            importlib.import_module(info.name)
    sys.exit(0)
from optics_checks.cli import main

sys.exit(main(["run", "--impl", "reference", "--only", sys.argv[1]]))
'''

_RC = """[run]
source = {source}
concurrency = multiprocessing,thread
parallel = true
data_file = {data}
patch = _exit, subprocess
disable_warnings = no-data-collected, module-not-imported, module-not-measured
"""

IMPORT = ":import"


def checks_of(killer: Sequence[str] = ()) -> list[str]:
    """The checks a killer's ``optics-checks run`` runs: its ``--only`` items (all of
    them: ``--only`` appends), or the default selection without any."""
    from optics_checks.registry import select

    items = [killer[i + 1] for i, a in enumerate(killer[:-1]) if a == "--only"]
    return [c.name for c in select(items or None)]


def all_checks() -> list[str]:
    """Every check the drivers' killers can run: the default selection and the render
    group, in registry order."""
    return list(dict.fromkeys(checks_of() + checks_of(("--only", "render"))))


def tree_key() -> str:
    """A hash of every file of ``reference_tracer`` and ``optics_checks`` (path and
    bytes, caches left out), of :data:`_CHILD`, :data:`_RC` and the Python and coverage
    versions: the map is valid exactly for this tree."""
    import coverage

    h = hashlib.sha256(f"{sys.version}|{coverage.__version__}|{_CHILD}|{_RC}".encode())
    for top in (PACKAGE, CHECKS):
        for p in sorted(top.rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc":
                h.update(str(p.relative_to(ROOT)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:20]


def _children_cpu() -> float:
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def measure(check: str, timeout: float = 900.0) -> tuple[dict[str, set[int]], float]:
    """The lines of each tracer file (relative path -> line numbers) that one fresh
    ``optics-checks run --impl reference --only CHECK`` executes, in its own process and
    in the implementation's child, and the CPU-seconds it took.

    Raises
    ------
    RuntimeError
        When the unmutated reference does not pass ``check`` (a map of a failing check
        would select nothing sound), or when no line was measured at all.
    """
    from coverage import CoverageData

    with tempfile.TemporaryDirectory(prefix="mutation_coverage_") as tmp:
        tmpd = Path(tmp)
        (tmpd / "child.py").write_text(_CHILD, encoding="utf-8")
        rc = tmpd / "coveragerc"
        rc.write_text(_RC.format(source=PACKAGE, data=tmpd / "cov"), encoding="utf-8")
        env = dict(os.environ, PYTHONPATH=f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}",
                   COVERAGE_RCFILE=str(rc))
        env.pop("COVERAGE_PROCESS_START", None)
        cpu0 = _children_cpu()
        proc = subprocess.run([sys.executable, "-m", "coverage", "run", f"--rcfile={rc}",
                               str(tmpd / "child.py"), check], cwd=tmpd, env=env,
                              capture_output=True, text=True, timeout=timeout)
        cpu = _children_cpu() - cpu0
        if proc.returncode != 0:
            raise RuntimeError(f"{check}: the unmutated reference exits {proc.returncode}: "
                               f"{(proc.stdout + proc.stderr).strip()[-400:]}")
        lines: dict[str, set[int]] = {}
        pkg = PACKAGE.resolve()
        files = sorted(tmpd.glob("cov.*"))
        if check != IMPORT and len(files) < 2:  # the run's process and the child's
            raise RuntimeError(f"{check}: {len(files)} coverage data files, not 2 or more")
        for f in files:
            data = CoverageData(basename=str(f))
            data.read()
            for path in data.measured_files():
                rel = Path(path).resolve()
                if pkg in rel.parents:
                    lines.setdefault(str(rel.relative_to(pkg)), set()).update(
                        data.lines(path) or ())
        if check != IMPORT and not lines:
            raise RuntimeError(f"{check}: no tracer line measured (coverage lost the child?)")
        return lines, cpu


@dataclasses.dataclass
class CoverageMap:
    """Per-check executed lines of the tracer (see the module)."""

    key: str
    checks: dict[str, dict[str, frozenset[int]]]
    imported: dict[str, frozenset[int]]
    cpu_seconds: dict[str, float]

    def to_json(self) -> dict:
        return {"key": self.key, "cpu_seconds": self.cpu_seconds,
                "imported": {f: sorted(s) for f, s in self.imported.items()},
                "checks": {c: {f: sorted(s) for f, s in fs.items()}
                           for c, fs in self.checks.items()}}

    @classmethod
    def from_json(cls, d: dict) -> CoverageMap:
        return cls(d["key"], {c: {f: frozenset(s) for f, s in fs.items()}
                              for c, fs in d["checks"].items()},
                   {f: frozenset(s) for f, s in d["imported"].items()}, d["cpu_seconds"])


def build(checks: Iterable[str] | None = None, key: str | None = None,
          log=print) -> CoverageMap:
    """Measure :func:`measure` for the import and every check, one process each."""
    names = list(checks) if checks is not None else all_checks()
    per: dict[str, dict[str, frozenset[int]]] = {}
    cpu: dict[str, float] = {}
    imported, cpu[IMPORT] = measure(IMPORT)
    for i, name in enumerate(names, 1):
        start = time.perf_counter()
        lines, cpu[name] = measure(name)
        per[name] = {f: frozenset(s) for f, s in lines.items()}
        log(f"[{i:3d}/{len(names)}] {name}: {sum(map(len, lines.values()))} lines, "
            f"{cpu[name]:.1f} CPU-s, {time.perf_counter() - start:.1f} s")
    return CoverageMap(key or tree_key(), per, {f: frozenset(s) for f, s in imported.items()},
                       {k: round(v, 2) for k, v in cpu.items()})


def coverage_map(rebuild: bool = False, log=print) -> CoverageMap:
    """The cached map of this tree (:func:`tree_key`), built once when missing."""
    key = tree_key()
    path = CACHE / f"{key}.json"
    if path.exists() and not rebuild:
        return CoverageMap.from_json(json.loads(path.read_text(encoding="utf-8")))
    log(f"mutation_coverage: building the coverage map {path.name} (one process per check)")
    cmap = build(key=key, log=log)
    CACHE.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(cmap.to_json()), encoding="utf-8")
    tmp.replace(path)
    log(f"mutation_coverage: map built in {sum(cmap.cpu_seconds.values()):.0f} CPU-s")
    return cmap


# -- the site of a mutant ---------------------------------------------------------------

def _extent(node: ast.AST) -> tuple[tuple[int, int], tuple[int, int]]:
    return (node.lineno, node.col_offset), (node.end_lineno, node.end_col_offset)


def _inside(outer: tuple, inner: tuple) -> bool:
    return outer[0] <= inner[0] and inner[1] <= outer[1]


@functools.cache
def _tree(path: Path) -> tuple[list[tuple], list[tuple]]:
    """(statements: (extent, first line, last line), function bodies: extents) of a file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    stmts, bodies = [], []
    for node in ast.walk(tree):
        if isinstance(node, ast.stmt):  # a decorated statement starts at its decorators
            start, end = _extent(node)
            start = min([start] + [(d.lineno, d.col_offset)
                                   for d in getattr(node, "decorator_list", ())])
            stmts.append(((start, end), start[0], node.end_lineno))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and node.body:
            bodies.append(((node.body[0].lineno, node.body[0].col_offset),
                           (node.body[-1].end_lineno, node.body[-1].end_col_offset)))
        elif isinstance(node, ast.Lambda):
            bodies.append(_extent(node.body))
    return stmts, bodies


@dataclasses.dataclass(frozen=True)
class Site:
    """Where a mutant is: ``lines`` of its innermost statement; ``deferred``: inside a
    function body (it runs when called, not at import)."""

    file: str
    lines: frozenset[int]
    deferred: bool


def site(m, package: Path = PACKAGE) -> Site:
    """The :class:`Site` of mutant ``m`` (a :class:`benchmarks.mutation.Mutant`)."""
    stmts, bodies = _tree((package / m.file).resolve())
    ext = ((m.line, m.col), (m.end_line or m.line, m.end_col if m.end_line else m.col))
    holding = [s for s in stmts if _inside(s[0], ext)]
    if not holding:
        raise ValueError(f"{m.key()}: no statement holds the mutant")
    # the innermost: the holder that every other holder holds
    inner = max(holding, key=lambda s: (s[0][0], tuple(-x for x in s[0][1])))
    return Site(m.file, frozenset(range(inner[1], inner[2] + 1)),
                any(_inside(b, ext) for b in bodies))


@dataclasses.dataclass(frozen=True)
class Selection:
    """The checks to run on a mutant: ``checks`` None for every check of the killer (an
    import-time site); ``()`` for none (not covered)."""

    checks: tuple[str, ...] | None
    why: str

    @property
    def not_covered(self) -> bool:
        return self.checks == ()


def select_for(m, cmap: CoverageMap, among: Sequence[str], package: Path = PACKAGE
               ) -> Selection:
    """The checks among ``among`` that execute a line of ``m``'s site (see the module)."""
    s = site(m, package)
    if not s.deferred or s.lines & cmap.imported.get(s.file, frozenset()):
        return Selection(None, "import time")
    missing = [c for c in among if c not in cmap.checks]
    if missing:
        raise KeyError(f"the coverage map has no check {missing[0]!r} (rebuild it)")
    names = tuple(c for c in among if s.lines & cmap.checks[c].get(s.file, frozenset()))
    return Selection(names, "covered" if names else "not covered")


def restrict(killer: Sequence[str], sel: Selection) -> tuple[str, ...]:
    """``killer`` running only ``sel``'s checks (its ``--only`` items replaced); the
    killer itself for an import-time selection."""
    if sel.checks is None:
        return tuple(killer)
    if not sel.checks:
        raise ValueError("a not-covered mutant has no killer")
    out: list[str] = []
    skip = False
    for a in killer:
        if skip:
            skip = False
            continue
        if a == "--only":
            skip = True
            continue
        out.append(a)
    return (*out, "--only", ",".join(sel.checks))


class Selector:
    """``selector(m) -> Selection`` for the mutants judged by ``killer`` (the map built or
    loaded on first use)."""

    def __init__(self, killer: Sequence[str], package: Path = PACKAGE, log=print):
        self.among = checks_of(killer)
        self.package, self.log = package, log
        self._map: CoverageMap | None = None

    @property
    def map(self) -> CoverageMap:
        if self._map is None:
            self._map = coverage_map(log=self.log)
        return self._map

    def __call__(self, m) -> Selection:
        return select_for(m, self.map, self.among, self.package)


# -- the command line --------------------------------------------------------------------

def _rows(path: str) -> dict[str, dict]:
    from benchmarks import mutation  # the drivers' own reader (a torn last line dropped)

    return {r["key"]: r for r in mutation.load_rows(path)}


def compare(full: str, selected: str) -> int:
    """Print, per mutant in both runs, the two statuses and CPU-seconds side by side, and
    the agreement (killed = killed or timeout; survived = survived or not covered)."""
    a, b = _rows(full), _rows(selected)
    both = sorted(a.keys() & b.keys(), key=lambda k: a[k]["id"])

    def kind(r: dict) -> str:
        return "killed" if r["status"] in ("killed", "timeout") else "survived"

    agree = sum(kind(a[k]) == kind(b[k]) for k in both)
    cpu_a = [a[k].get("cpu_seconds", a[k]["seconds"]) for k in both]
    cpu_b = [b[k].get("cpu_seconds", b[k]["seconds"]) for k in both]
    for k, x, y in zip(both, cpu_a, cpu_b, strict=True):
        mark = "" if kind(a[k]) == kind(b[k]) else "  DIFFER"
        print(f"{a[k]['id']:5d} {a[k]['status']:11s} {x:6.1f} | {b[k]['status']:11s} "
              f"{y:6.1f}  {k}{mark}")
    for cls in ("killed", "survived"):
        ks = [i for i, k in enumerate(both) if kind(a[k]) == cls]
        if ks:
            sa, sb = sum(cpu_a[i] for i in ks), sum(cpu_b[i] for i in ks)
            print(f"{cls}: {len(ks)} mutants, full {sa:.1f} CPU-s ({sa / len(ks):.2f} each), "
                  f"selected {sb:.1f} CPU-s ({sb / len(ks):.2f} each), ratio "
                  f"{sb / sa if sa else float('nan'):.3f}")
    print(f"agreement: {agree}/{len(both)}; full {sum(cpu_a):.1f} CPU-s, selected "
          f"{sum(cpu_b):.1f} CPU-s")
    return 0 if agree == len(both) else 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("build", help="(re)build the coverage map of this tree")
    b.add_argument("--checks", help="only these checks (comma-separated; not cached)")
    s = sub.add_parser("show", help="print the selection of mutants by id")
    s.add_argument("--profile", choices=("functions", "render"), default="functions")
    s.add_argument("ids", nargs="+", type=int)
    c = sub.add_parser("compare", help="statuses and CPU-s of two runs side by side")
    c.add_argument("full")
    c.add_argument("selected")
    args = ap.parse_args(argv)
    if args.cmd == "build":
        if args.checks:
            cmap = build(args.checks.split(","))
        else:
            cmap = coverage_map(rebuild=True)
        print(f"key {cmap.key}: {len(cmap.checks)} checks, "
              f"{sum(cmap.cpu_seconds.values()):.1f} CPU-s")
        return 0
    if args.cmd == "compare":
        return compare(args.full, args.selected)
    from benchmarks import mutation, mutation_render

    if args.profile == "functions":
        mutants, killer = mutation.enumerate_mutants(), mutation.FUNCTIONS.killer
    else:
        mutants, killer = mutation_render.enumerate_mutants(), mutation_render.KILLER
    sel = Selector(killer)
    by_id = {m.id: m for m in mutants}
    for i in args.ids:
        m = by_id[i]
        got = sel(m)
        print(f"{i} {m.key()}: {got.why}: "
              f"{'every check' if got.checks is None else ','.join(got.checks) or '-'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
