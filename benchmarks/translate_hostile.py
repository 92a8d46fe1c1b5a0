"""The peers' ``translate`` on hostile scenes the reference loader refuses: how each ends.

    python benchmarks/translate_hostile.py [--scenes 800] [--seed 0] [--physical]
                                           [--sources hostile,gate]

Draws scenes with the hostile fuzzer's edits of valid scenes (``tests/hostile/strategies.py``
``mutation``, on every base scene) and with the gate test's edits of the fields the gate
reads (``tests/optics_checks/adapters/test_scene_gate.py`` ``mutated``), half each
(``--sources``: one of them only), all written as TOML and read back as a peer's
``render`` reads them; keeps the first
``--scenes`` that ``reference_tracer.scene.parse_scene`` refuses, and runs
``scene_translation.translate`` on each at 6 × 4. Prints the counts of each outcome:

* ``value_error``: a one-line ``ValueError`` (the format's refusal), and how many of them
  are the loader's own message;
* ``inexpressible``: a skip, for a scene the format refuses (should be 0);
* ``returned``: a translation of a scene the format refuses (should be 0);
* any other exception by type (should be 0), with the first few listed.

Exit status 1 when any scene ends otherwise than ``value_error``. Deterministic for a
given ``--seed``. The scenes, the loader's verdict and the classification are those of
``tests/optics_checks/adapters/test_scene_gate.py`` (``hostile_scene``, ``loader``,
``outcome``), which asserts the same on derandomized draws.
"""

from __future__ import annotations

import argparse
import collections
import copy
import functools
import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from hypothesis import HealthCheck, Phase, given, seed, settings  # noqa: E402


@functools.cache
def gate_test():
    """tests/optics_checks/adapters/test_scene_gate.py as a module: its ``hostile_scene``
    strategy, ``loader`` and ``outcome``, the logic this script counts with."""
    path = ROOT / "tests" / "optics_checks" / "adapters" / "test_scene_gate.py"
    spec = importlib.util.spec_from_file_location("_test_scene_gate", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def refused_scenes(n: int, rng_seed: int,
                   sources: tuple[str, ...] = ("hostile", "gate")) -> list[tuple[dict, str]]:
    """The first ``n`` drawn scenes the loader refuses, with its message."""
    out: list[tuple[dict, str]] = []

    class Enough(Exception):
        pass

    @settings(max_examples=20 * n, deadline=None, database=None, derandomize=False,
              suppress_health_check=list(HealthCheck), phases=[Phase.generate])
    @seed(rng_seed)
    @given(gate_test().hostile_scene(sources))
    def collect(scene):
        if len(out) >= n:
            raise Enough  # stop drawing (no shrinking: the generate phase only)
        msg = gate_test().loader(scene)
        if msg is not None:
            out.append((copy.deepcopy(scene), msg))

    try:
        collect()
    except Enough:
        pass
    return out[:n]


#: Whose edits ``--sources`` may name.
SOURCES = ("hostile", "gate")
#: The most scenes a run keeps (each is drawn from at most 20 tries: a bounded run).
MAX_SCENES = 100_000


def _arguments(argv: list[str] | None) -> argparse.Namespace | str:
    """The parsed arguments, or the one-line complaint about the first bad one."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", default="800", help=f"1 to {MAX_SCENES:,}")
    ap.add_argument("--seed", default="0", help="a non-negative integer")
    ap.add_argument("--physical", action="store_true", help="translate(physical=True)")
    ap.add_argument("--sources", default="hostile,gate",
                    help="whose edits: hostile (the fuzzer's), gate (the gate test's), or both")
    a = ap.parse_args(argv)
    for name, lo, hi in (("scenes", 1, MAX_SCENES), ("seed", 0, 2**63 - 1)):
        text = getattr(a, name)
        try:
            value = int(text)
        except ValueError:
            return f"--{name} must be an integer (got {text!r})"
        if not lo <= value <= hi:
            return f"--{name} must be from {lo} to {hi:,} (got {value})"
        setattr(a, name, value)
    a.sources = tuple(a.sources.split(","))
    bad = [s for s in a.sources if s not in SOURCES]
    if bad:
        return f"--sources must be hostile, gate or both, comma-separated (got {bad[0]!r})"
    return a


def main(argv: list[str] | None = None) -> int:
    a = _arguments(argv)
    if isinstance(a, str):
        print(f"translate_hostile: {a}", file=sys.stderr)
        return 2
    scenes = refused_scenes(a.scenes, a.seed, a.sources)
    counts: collections.Counter = collections.Counter()
    same, examples = 0, collections.defaultdict(list)
    for scene, expected in scenes:
        kind, detail = gate_test().outcome(scene, a.physical)
        counts[kind] += 1
        if kind == "value_error":
            same += detail == expected
        elif len(examples[kind]) < 3:
            examples[kind].append(f"{detail[:120]}  (loader: {expected[:100]})")
    print(f"{len(scenes)} scenes the loader refuses ({','.join(a.sources)} edits, "
          f"seed {a.seed}), "
          f"translate(physical={a.physical}):")
    for kind, c in counts.most_common():
        extra = f" ({same} with the loader's message)" if kind == "value_error" else ""
        print(f"  {kind}: {c}{extra}")
        for ex in examples.get(kind, []):
            print(f"      {ex}")
    return 0 if counts["value_error"] == len(scenes) else 1


if __name__ == "__main__":
    raise SystemExit(main())
