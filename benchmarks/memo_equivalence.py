"""The verdict memo gives the same results as no memo, on every render control of the tests.

Runs the whole render group on the reference and on every control the test suite runs over
that group, twice each: without a memo, then with one :class:`~optics_checks.memo.VerdictMemo`
shared by all of them, as the tests share theirs. Every field of every result but ``seconds``
must be equal (the artefact directory's name aside). Prints a line per implementation with the
CPU seconds of both runs, then the totals and the memo's counters; exits 1 if any result
differs.

Usage::

    python benchmarks/memo_equivalence.py          # ~60 implementations, ~10 min of one core
"""

from __future__ import annotations

import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from optics_checks import controls, run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.context import RunContext
from optics_checks.memo import VerdictMemo


def implementations() -> list[Any]:
    """The reference, then each render control the tests run over the whole render group."""
    makers: list[Any] = [ReferenceAdapter, *controls.RENDER_NEGATIVE_CONTROLS,
                         *controls.TORUS_INSIDE_NEGATIVE_CONTROLS,
                         *controls.TORUS_SHADOW_NEGATIVE_CONTROLS,
                         *controls.FACE_NEGATIVE_CONTROLS, *controls.FLAT_FACE_NEGATIVE_CONTROLS]
    for family in (rp.controls, rp.shading_controls, rp.coverage_controls, rp.defaults_controls,
                   rp.inner_solid_controls, rp.reach_controls, rp.heldout_controls,
                   rp.oracle_controls, rp.oracle_class_controls, rp.area_class_controls):
        makers += family()
    return makers


def _fields(results: list, directory: str, instead: str) -> list[dict]:
    """Every field but ``seconds``, as JSON, with ``directory`` written as ``instead``."""
    rows = [{k: v for k, v in dataclasses.asdict(r).items() if k != "seconds"} for r in results]
    return json.loads(json.dumps(rows, default=str).replace(directory, instead))


def main() -> int:
    memo = VerdictMemo()
    differ = 0
    total = [0.0, 0.0]
    makers = implementations()
    for make in makers:
        with (tempfile.TemporaryDirectory() as d1, tempfile.TemporaryDirectory() as d2,
              np.errstate(all="ignore")):
            impl = make() if isinstance(make, type) else make
            t0 = time.process_time()
            plain = run_checks(impl, ["render"], ctx=RunContext(artifacts=Path(d1)))
            t1 = time.process_time()
            impl = make() if isinstance(make, type) else make
            memoized = run_checks(impl, ["render"], ctx=RunContext(artifacts=Path(d2), memo=memo))
            t2 = time.process_time()
            a, b = _fields(plain, d1, "DIR"), _fields(memoized, d2, "DIR")
        total[0] += t1 - t0
        total[1] += t2 - t1
        name = getattr(impl, "name", type(impl).__name__)
        print(f"{name[:60]:60s} {'same' if a == b else 'DIFFERENT'}  "
              f"CPU-s without {t1 - t0:.2f}, with {t2 - t1:.2f}", flush=True)
        if a != b:
            differ += 1
            for x, y in zip(a, b, strict=True):
                for k in x:
                    if x[k] != y[k]:
                        print(f"    {x['name']} {k}: {x[k]!r:.160} | {y[k]!r:.160}")
    print(f"{len(makers)} implementations, {differ} different; CPU-s without the memo "
          f"{total[0]:.1f}, with it {total[1]:.1f} ({total[1] / total[0]:.3f}); {memo.stats}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
