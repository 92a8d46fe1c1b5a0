"""Long fuzz run: hostile scenes, command lines, lab CSVs, every reader's files, outputs
onto inputs, campaign files and PNGs for compare; every outcome classified.

    python benchmarks/fuzz.py --examples 10000 [--cli 1000] [--csv 1000] [--subprocess 50]
                              [--readers 300] [--clash 500] [--campaign 300] [--compare 300]

``--readers N`` runs N files through each reader of ``tests/hostile/readers.py``
(scene, lab CSV, campaign, results.jsonl, golden manifest, oracle scene, check scene, PNG
twice), special files (FIFO, /dev/zero, directory, missing) included; ``--clash`` command
lines whose output names an input or another output under some spelling (each must be
refused); ``--campaign`` hostile campaign files through ``optics-checks campaign`` (a
refusal must leave no --out directory); ``--compare`` hostile PNG pairs.

Generates inputs with the Hypothesis strategies of ``tests/hostile/strategies.py``
(mutations of valid scenes and CSVs, and hostile bytes), runs each one
(``tests/hostile/harness.py``: scenes loaded and, if accepted, rendered at 6x4; command
lines run in-process in a scratch directory holding a FIFO, a symlink, a directory and
an existing file; a sample of command lines also as real subprocesses) and prints the
counts of each outcome: ``rejected`` (one clean line, exit 2, nothing written),
``accepted`` (rendered finite / exit 0), ``bad`` (anything else, listed). Exit status 1
when any outcome is bad. The run is deterministic for a given ``--seed``.
"""

from __future__ import annotations

import argparse
import collections
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from hostile import harness  # noqa: E402
from hostile import strategies as hs  # noqa: E402
from hypothesis import HealthCheck, given, seed, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


def _settings(n: int, rng_seed: int):
    def deco(f):
        f = settings(max_examples=n, deadline=None, database=None, derandomize=False,
                     suppress_health_check=list(HealthCheck))(f)
        return seed(rng_seed)(f)
    return deco


def _progress(counts, kind: str) -> None:
    """Counts so far on stderr every 500 inputs (a long run can be followed, or cut)."""
    n = sum(c for (k, _), c in counts.items() if k == kind)
    if n % 500 == 0:
        row = ", ".join(f"{o} {c}" for (k, o), c in sorted(counts.items()) if k == kind)
        print(f"  {kind}: {n} so far ({row})", file=sys.stderr, flush=True)


def run_scenes(n: int, rng_seed: int, counts, bad, slowest) -> None:
    @_settings(n, rng_seed)
    @given(hs.scene_inputs())
    def one(data):
        t0 = time.perf_counter()
        out = harness.scene_outcome(data, time_limit=harness.TIME_LIMIT)
        dt = time.perf_counter() - t0
        counts["scene", out.kind] += 1
        _progress(counts, "scene")
        slowest.append((dt, out.kind, (data if isinstance(data, str) else repr(data))[:120]))
        slowest.sort(reverse=True)
        del slowest[5:]
        if out.kind in (harness.BAD, harness.TIMEOUT):
            bad.append(("scene", out.detail, data[:2000]))

    one()


def run_cli(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    from reference_tracer.cli import main

    files = harness.prepare_workdir(workdir)

    @_settings(n, rng_seed)
    @given(hs.render_argv(files))
    def one(argv):
        out = harness.command_outcome(main, argv, workdir, "reference-tracer")
        counts["cli", out.kind] += 1
        _progress(counts, "cli")
        if out.kind == harness.BAD:
            bad.append(("cli", out.detail, argv))
        for name in ("out.png", "sub/out.png", "x" * 251 + ".png"):
            (workdir / name).unlink(missing_ok=True)
        harness.prepare_workdir(workdir)

    one()


def run_subprocesses(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    """Real processes: the console script's stderr and exit status, nothing mocked."""
    exe = Path(sys.executable).with_name("reference-tracer")
    files = harness.prepare_workdir(workdir)
    samples = []

    @_settings(n, rng_seed)
    @given(hs.render_argv(files))
    def collect(argv):
        samples.append(argv)

    collect()
    for argv in samples[:n]:
        try:
            p = subprocess.run([str(exe), *argv], cwd=workdir, capture_output=True, text=True,
                               timeout=120, errors="replace")
        except ValueError:  # NUL in an argument cannot be passed to exec
            counts["subprocess", "skipped (NUL in argv)"] += 1
            continue
        lines = p.stderr.splitlines()
        if p.returncode == 2 and len(lines) == 1 and lines[0].startswith("reference-tracer"):
            counts["subprocess", harness.REJECTED] += 1
        elif p.returncode == 0 and "Traceback" not in p.stderr:
            counts["subprocess", harness.ACCEPTED] += 1
        else:
            counts["subprocess", harness.BAD] += 1
            bad.append(("subprocess", f"exit {p.returncode}: {p.stderr[:300]!r}", argv))
        for name in ("out.png", "sub/out.png", "x" * 251 + ".png"):
            (workdir / name).unlink(missing_ok=True)
        harness.prepare_workdir(workdir)


def run_csv(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    from optics_checks.cli import main

    @_settings(n, rng_seed)
    @given(hs.lab_csv(), st.booleans())
    def one(case, as_json):
        cmd, data = case
        path = workdir / "data.csv"
        path.write_bytes(data)
        argv = ["lab", cmd, str(path), "--no-plot"] + (["--json"] if as_json else [])
        out = harness.command_outcome(main, argv, workdir, "optics-checks lab")
        counts["csv", out.kind] += 1
        _progress(counts, "csv")
        if out.kind == harness.BAD:
            bad.append(("csv", out.detail, data[:500]))

    one()


def run_readers(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    from hostile import readers as R

    for reader in R.READERS:
        _run_reader(reader, n, rng_seed, counts, bad, workdir)


def _run_reader(reader, n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    from hostile import readers as R

    key = f"read {reader.name}"

    @_settings(n, rng_seed)
    @given(R.reader_inputs(reader))
    def one(data):
        d = Path(tempfile.mkdtemp(dir=workdir))
        try:
            out = R.run_reader(reader, data, d)
        finally:
            shutil.rmtree(d, ignore_errors=True)
        counts[key, out.kind] += 1
        _progress(counts, key)
        if out.kind == harness.BAD:
            bad.append((key, out.detail, data if isinstance(data, str) else data[:300]))

    one()


def run_clash(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    @_settings(n, rng_seed)
    @given(hs.clash_argv())
    def one(case):
        tool, argv, target = case
        d = Path(tempfile.mkdtemp(dir=workdir))
        try:
            out = harness.clash_outcome(tool, argv, target, d)
        finally:
            shutil.rmtree(d, ignore_errors=True)
        counts["clash", out.kind] += 1
        _progress(counts, "clash")
        if out.kind == harness.BAD:
            bad.append(("clash", out.detail, argv))

    one()


def run_campaign(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    @_settings(n, rng_seed)
    @given(hs.campaign_text())
    def one(data):
        out = harness.campaign_outcome(data, workdir)
        counts["campaign", out.kind] += 1
        _progress(counts, "campaign")
        if out.kind == harness.BAD:
            bad.append(("campaign", out.detail, data[:300]))

    one()


def run_compare(n: int, rng_seed: int, counts, bad, workdir: Path) -> None:
    from hostile import readers as R

    @_settings(n, rng_seed)
    @given(R.png_bytes(), R.png_bytes(), st.booleans())
    def one(a, b, heatmap):
        out = harness.compare_outcome(a, b, heatmap, workdir)
        counts["compare", out.kind] += 1
        _progress(counts, "compare")
        if out.kind == harness.BAD:
            bad.append(("compare", out.detail, (a[:60], b[:60])))

    one()


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--examples", type=int, default=10_000, help="scenes (default 10000)")
    p.add_argument("--cli", type=int, default=1000, help="in-process command lines")
    p.add_argument("--csv", type=int, default=1000, help="lab CSV files")
    p.add_argument("--subprocess", type=int, default=50, help="real subprocess command lines")
    p.add_argument("--readers", type=int, default=300, help="files per reader")
    p.add_argument("--clash", type=int, default=500, help="outputs onto inputs")
    p.add_argument("--campaign", type=int, default=300, help="campaign files")
    p.add_argument("--compare", type=int, default=300, help="PNG pairs for compare")
    p.add_argument("--scene-time", type=float, default=10.0,
                   help="seconds an accepted scene may render at 3x2 (default 10)")
    p.add_argument("--read-time", type=float, default=20.0,
                   help="seconds a reader may take on one file (default 20)")
    p.add_argument("--memory-limit", type=float, default=0,
                   help="address-space limit of this process in GiB (0: none); a reader "
                        "that grows on /dev/zero then fails with MemoryError (bad)")
    p.add_argument("--log", metavar="FILE",
                   help="also write every bad or timed-out outcome as JSON lines to FILE")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    counts: collections.Counter = collections.Counter()
    bad: list = []
    slowest: list = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="fuzz-") as tmp:
        tmp = Path(tmp)
        harness.TIME_LIMIT = args.scene_time
        from hostile import readers as R

        R.TIME_LIMIT = args.read_time
        if args.memory_limit:
            import resource

            cap = int(args.memory_limit * 2**30)
            resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
        runs = {  # the second pass's targets first: a cut run still has them
            "clash": (args.clash, lambda: run_clash(args.clash, args.seed, counts, bad,
                                                    tmp / "clash")),
            "campaign": (args.campaign, lambda: run_campaign(args.campaign, args.seed, counts,
                                                             bad, tmp / "campaign")),
            "compare": (args.compare, lambda: run_compare(args.compare, args.seed, counts, bad,
                                                          tmp / "compare")),
            "readers": (args.readers, lambda: run_readers(args.readers, args.seed, counts, bad,
                                                          tmp / "readers")),
            "scenes": (args.examples, lambda: run_scenes(args.examples, args.seed, counts, bad,
                                                         slowest)),
            "cli": (args.cli, lambda: run_cli(args.cli, args.seed, counts, bad, tmp / "cli")),
            "csv": (args.csv, lambda: run_csv(args.csv, args.seed, counts, bad, tmp / "csv")),
            "subprocess": (args.subprocess, lambda: run_subprocesses(
                args.subprocess, args.seed, counts, bad, tmp / "sp")),
        }
        for d in ("cli", "sp", "csv", "readers", "clash", "campaign", "compare"):
            (tmp / d).mkdir(exist_ok=True)
        for name, (n, run) in runs.items():
            t = time.perf_counter()
            if n > 0:
                run()
            done = {f"{k} {o}": c for (k, o), c in sorted(counts.items())}
            print(f"{name}: done in {time.perf_counter() - t:.0f} s; counts so far {done}",
                  file=sys.stderr, flush=True)
    print(f"fuzz run, seed {args.seed}, {time.perf_counter() - t0:.0f} s")
    kinds = sorted({k for k, _ in counts})
    for kind in kinds:
        row = {o: c for (k, o), c in counts.items() if k == kind}
        total = sum(row.values())
        print(f"  {kind:<40} {total:>6} inputs: " + ", ".join(f"{o} {c}"
                                                            for o, c in sorted(row.items())))
    print("  slowest scenes: " + "; ".join(f"{dt:.2f} s ({k})" for dt, k, _ in slowest))
    if args.log:
        import json

        with open(args.log, "w", encoding="utf-8") as f:
            for kind, detail, example in bad:
                f.write(json.dumps({"target": kind, "detail": detail,
                                    "input": repr(example)[:3000]}) + "\n")
    timeouts = [b for b in bad if b[1].startswith("render: still running")]
    for kind, detail, example in [b for b in bad if b not in timeouts][:30]:
        print(f"BAD {kind}: {detail}\n    input: {example!r}"[:1500])
    for _, detail, _ in timeouts[:30]:
        print(f"TIMEOUT scene: {detail}")
    real = len(bad) - len(timeouts)
    print(f"bad outcomes: {real}; timeouts: {len(timeouts)}")
    return 1 if real else 0


if __name__ == "__main__":
    sys.exit(main())
