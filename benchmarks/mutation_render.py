"""Rule coverage of the render checks: mutate the tracer's shading and visibility code, let
``optics-checks run --impl reference --only render`` alone kill the mutants.

A profile (:data:`PROFILE`) of the engine in :mod:`benchmarks.mutation`: its operators,
enumeration (each node once, identified by its extent), stratified sample of distinct
mutants (duplicate and no-op mutants dropped), killer run and score. Each mutant is one
change written into a temporary copy of ``reference_tracer`` (with a snapshot of
``optics_checks``); the worktree is never modified.

* targets: ``integrator.py``, ``shadows.py``, ``lights/*.py``, ``media.py``,
  ``camera.py`` and ``image.py``, whole (module constants and class bodies included),
  except the lights' POV-Ray export (:data:`EXCLUDED`);
* killer: one fresh process per mutant running the render group on the reference adapter
  (killed: non-zero exit or timeout; survived: exit 0). By default it stops at the first
  check that does not pass (:data:`KILLER`, ``run --fail-fast``, the dearest checks last): the same
  kill/survive answer as ``python -m optics_checks run --impl reference --only render``
  (``--full``), cheaper for a killed mutant;
* sample: stratified by file, ``--max`` distinct mutants in all, each file's share
  proportional to its mutation points (largest remainders, at least one), drawn with
  ``--seed``;
* reach: one in-process run of the render group under ``sys.settrace`` records which
  lines of the targets execute; a mutant on a line never executed is reported as
  **unreached** (the render checks never run that code: it survives without a verdict).

The score is killed / (sampled − argued equivalent), with a Clopper–Pearson 95 %
interval (:func:`benchmarks.mutation.score`); ``--equivalent ID,ID`` names mutants argued
equivalent after reading them (docs/render-checks.md lists each with its argument). Every
result row carries the mutant's stable :meth:`~benchmarks.mutation.Mutant.key` beside its id.

Usage::

    nice -n 10 python benchmarks/mutation_render.py [--max 80] [--seed 23] [--timeout 120]
        [--json out.json] [--list] [--ids 3,17] [--equivalent 5,9] [--accuracy 4] [--full]
        [--checks NAME,NAME] [--measure]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import random
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation  # noqa: E402
from benchmarks.mutation import Mutant  # noqa: E402
from optics_checks.registry import select  # noqa: E402

PACKAGE = ROOT / "reference_tracer"

#: Target files (relative to the package), mutated whole but for :data:`EXCLUDED`.
TARGETS = ("integrator.py", "shadows.py", "media.py", "camera.py", "image.py",
           *sorted(f"lights/{p.name}" for p in (PACKAGE / "lights").glob("*.py")
                   if p.name != "__init__.py"))

#: Functions left out: the POV-Ray export of each light (SDL text, judged by the golden
#: POV-Ray comparisons, never called by a reference render).
EXCLUDED = frozenset({"povray", "_povray_grid"})

#: The full killer: the command line a user runs (a child process per check, the table).
FULL_KILLER = (*mutation.KILLER, "--only", "render")

#: The dearest checks (seconds, quiet machine), run last by :data:`KILLER`.
LAST = ("render_tir_edge", "mirrors_image_count", "render_area_light",
        "render_refraction_index", "render_reflection_direction")

#: The default killer: the user's command with ``--fail-fast``, the cheap checks named
#: ``--first`` so the dearest run last. Its exit status is the full killer's (non-zero iff
#: some render check fails or errors; a crash or a hang kills either way); only the time
#: differs, and the list of failing checks is the first one only.
CHEAP_FIRST = tuple(c.name for c in select(["render"]) if c.name not in LAST)
KILLER = (*FULL_KILLER, "--fail-fast", "--first", ",".join(CHEAP_FIRST))

PROFILE = mutation.Profile("render", PACKAGE, TARGETS, killer=KILLER, exclude=EXCLUDED)


def enumerate_mutants() -> list[Mutant]:
    """Every distinct mutation point of :data:`PROFILE`, stable order, numbered."""
    return mutation.enumerate_mutants(PROFILE)


def stratified(mutants: list[Mutant], total: int, seed: int) -> list[Mutant]:
    """``total`` distinct mutants, each file's share proportional to its points (at
    least one)."""
    return mutation.stratified_sample(mutants, total, seed, PACKAGE, minimum=1)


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


def score(results: list[dict], equivalent: set[int], accuracy: frozenset[int] = frozenset()
          ) -> dict:
    """The engine's score with the survivors whose ids are in ``equivalent`` argued
    equivalent, those in ``accuracy`` accuracy-only (they stay in the denominator), every
    other survivor live; ``non_equivalent`` is the denominator, and the score is None
    (valid JSON) when that is 0."""
    def verdict(r: dict) -> str:
        if r["status"] != "survived":
            return ""
        return ("equivalent" if r["id"] in equivalent else
                "accuracy" if r["id"] in accuracy else "live")

    rows = [{**r, "verdict": verdict(r)} for r in results]
    sc = mutation.score(rows)
    return {**sc, "score": sc["score"] if sc["denominator"] else None,
            "non_equivalent": sc["denominator"]}


def _judge(work: Path, m: Mutant, timeout: float, killer: tuple[str, ...] = KILLER
           ) -> tuple[str, float, list[str]]:
    target = work / PACKAGE.name / m.file
    original = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        return mutation.run_killer(work, timeout, killer)
    finally:
        target.write_text(original, encoding="utf-8")


#: The child of :func:`measure`: the render group on a reference adapter that saves every
#: image it renders (``render``: the linear float image), named by the scene text and size.
_RECORDER = """
import hashlib, sys
from pathlib import Path
import numpy as np
from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
out = Path(sys.argv[1])
class Recording(ReferenceAdapter):
    def render(self, scene_path, width, height):
        img = super().render(scene_path, width, height)
        key = hashlib.sha256(Path(scene_path).read_bytes() + f"|{width}x{height}".encode())
        np.save(out / f"{key.hexdigest()[:24]}.npy", img)
        return img
bad = [r.name for r in run_checks(Recording(), ["render"], timeout=None) if not r.ok]
print(" ".join(bad))
"""


def _record(work: Path, out: Path) -> list[str]:
    """Run the render group on the tracer copy in ``work``, saving its images in ``out``;
    the checks that did not pass."""
    import os
    import subprocess

    out.mkdir(parents=True)
    env = dict(os.environ, PYTHONPATH=str(work), PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run([sys.executable, "-c", _RECORDER, str(out)], env=env, cwd=work,
                          capture_output=True, text=True, check=True)
    return proc.stdout.split()


def measure(m: Mutant) -> dict:
    """The size of an accuracy-only mutant: over every image the render group renders
    (through ``render``), the largest difference between the mutant and the unmutated
    tracer, absolute and relative to the image's largest value, and how many images
    differ at all."""
    with tempfile.TemporaryDirectory(prefix="mutation_render_measure_") as tmp:
        work = mutation._workdir(PROFILE, Path(tmp) / "w0")
        failing_ref = _record(work, Path(tmp) / "ref")
        target = work / PACKAGE.name / m.file
        target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
        failing = _record(work, Path(tmp) / "mut")
        ref = {p.name: p for p in (Path(tmp) / "ref").glob("*.npy")}
        mut = {p.name: p for p in (Path(tmp) / "mut").glob("*.npy")}
        worst_abs = worst_rel = 0.0
        differ = 0
        import numpy as np

        for name in sorted(ref.keys() & mut.keys()):
            a, b = np.load(ref[name]), np.load(mut[name])
            if a.shape != b.shape:
                differ += 1
                worst_abs = worst_rel = float("inf")
                continue
            d = float(np.max(np.abs(a - b), initial=0.0))
            differ += d > 0
            worst_abs = max(worst_abs, d)
            worst_rel = max(worst_rel, d / max(float(np.max(np.abs(a), initial=0.0)), 1e-300))
        return {"id": m.id, "key": m.key(), "images": len(ref.keys() & mut.keys()),
                "only_reference": len(ref.keys() - mut.keys()),
                "only_mutant": len(mut.keys() - ref.keys()), "differ": int(differ),
                "max_abs": worst_abs, "max_rel": worst_rel,
                "failing_reference": failing_ref, "failing_mutant": failing}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--ids", help="comma-separated mutant ids (overrides --max)")
    ap.add_argument("--equivalent", default="", help="ids argued equivalent")
    ap.add_argument("--accuracy", default="",
                    help="ids argued accuracy-only (a change of roundings only)")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--json", metavar="FILE",
                    help="write the results to FILE (rewritten after every mutant) and append "
                         "each row to FILE + \"l\" (FILE.jsonl) as it comes")
    ap.add_argument("--measure", action="store_true",
                    help="for each --ids mutant (accuracy-only), print the largest difference "
                         "from the unmutated tracer over every image the render group renders")
    ap.add_argument("--checks", metavar="NAMES",
                    help="a killer of only these checks (comma-separated, as --only takes "
                         "them): the delta run of checks added since a whole run")
    ap.add_argument("--full", action="store_true",
                    help="judge with the whole `optics-checks run` (every failing check named) "
                         "instead of stopping at the first failing check")
    args = ap.parse_args(argv)
    killer = FULL_KILLER if args.full else KILLER
    if args.checks:
        killer = (*mutation.KILLER, "--only", args.checks)
    try:
        want = {int(i) for i in args.ids.split(",") if i.strip()} if args.ids else None
        equivalent = {int(i) for i in args.equivalent.split(",") if i.strip()}
        accuracy = frozenset(int(i) for i in args.accuracy.split(",") if i.strip())
    except ValueError:
        print("mutation_render.py: --ids and --equivalent must be integers, as must "
              "--accuracy", file=sys.stderr)
        return 2
    mutants = enumerate_mutants()
    chosen = ([m for m in mutants if m.id in want] if want is not None
              else stratified(mutants, args.max, args.seed))
    if args.list:
        mutation.print_list(chosen, len(mutants))
        return 0
    if args.measure:
        rows = []
        for m in chosen:
            rows.append(measure(m))
            print(json.dumps(rows[-1]), flush=True)
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=1), encoding="utf-8")
        return 0
    lines = executed_lines()
    # run in a seeded random order: any prefix of the run is a stratified-looking sample
    order = list(chosen)
    random.Random(args.seed + 1).shuffle(order)
    results = []
    with tempfile.TemporaryDirectory(prefix="mutation_render_") as tmp:
        work = mutation._workdir(PROFILE, Path(tmp) / "w0")
        status, secs, failing = mutation.run_killer(work, args.timeout, killer)
        print(f"baseline (unmutated copy): {status} in {secs:.1f} s", flush=True)
        if status != "survived":
            print(f"mutation_render.py: the unmutated tracer fails ({failing})", file=sys.stderr)
            return 2
        for m in order:
            row = {**dataclasses.asdict(m), "key": m.key(), "reached": reached(m, lines)}
            if not row["reached"]:
                row.update(status="survived", seconds=0.0, killed_by=[], note="unreached")
            else:
                status, secs, failing = _judge(work, m, args.timeout, killer)
                row.update(status=status, seconds=round(secs, 1), killed_by=failing)
            results.append(row)
            print(f"{m.id:4d} {row['status']:8s} {row['seconds']:5.1f}s {m.file}:{m.line} "
                  f"{m.function} {m.kind} {m.before} -> {m.after}"
                  f"{'  (unreached)' if not row['reached'] else ''}  "
                  f"{' '.join(row['killed_by'][:4])}", flush=True)
            if args.json:  # after every mutant: a stopped run keeps its results
                with open(f"{args.json}l", "a", encoding="utf-8") as fh:  # FILE.jsonl
                    fh.write(json.dumps(row) + "\n")
                _write(args.json, len(mutants), results, equivalent, accuracy)
    summary = score(results, equivalent, accuracy)
    reached_only = score([r for r in results if r["reached"]], equivalent, accuracy)
    print(f"\n{len(chosen)} sampled of {len(mutants)} mutation points; all sampled: "
          f"{summary}; reached only: {reached_only}")
    for r in results:
        if r["status"] == "survived":
            tag = ("equivalent" if r["id"] in equivalent else
                   "accuracy" if r["id"] in accuracy else "live")
            print(f"  survived {r['id']} [{tag}]: {r['file']}:{r['line']} {r['function']} "
                  f"{r['kind']} {r['before']} -> {r['after']}"
                  f"{' (unreached)' if not r['reached'] else ''}")
    if args.json:
        _write(args.json, len(mutants), results, equivalent, accuracy)
    return 0


def _write(path: str, points: int, results: list[dict], equivalent: set[int],
           accuracy: frozenset[int]) -> None:
    Path(path).write_text(json.dumps({
        "profile": PROFILE.name, "points": points,
        "summary": score(results, equivalent, accuracy),
        "reached_summary": score([r for r in results if r["reached"]], equivalent, accuracy),
        "results": results}, indent=1), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
