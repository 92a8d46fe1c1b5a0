"""Check results: a JSON-serialisable dataclass, a worst-case helper, and a text table."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

#: Statuses a check can end with; only "passed" and "skipped" count as success.
STATUSES = ("passed", "failed", "skipped", "error")


@dataclasses.dataclass
class CheckResult:
    """Outcome of one check on one implementation.

    Attributes
    ----------
    name, group : str
        Check name and primary group.
    status : str
        One of :data:`STATUSES`. ``error`` means the implementation raised or broke the
        protocol (wrong shapes); it counts as a failure.
    worst_error : float or None
        Measured error of the worst case (largest ratio of error to its bound).
    bound : float or None
        The bound that case was held to (scaled by the implementation's unit roundoff
        and, where relevant, by the conditioning of the case).
    counterexample : dict or None
        Inputs and outputs of the worst case, as plain lists and floats.
    cases : int
        Number of cases evaluated.
    seconds : float
        Wall time of the check.
    message : str
        One-line summary (why it failed, why it was skipped).
    details : list of dict or None
        Per-case records of checks that evaluate named cases (the ``stability`` catalogue:
        id, error, bound, ratio, status); None for the others.
    """

    name: str
    group: str
    status: str
    worst_error: float | None = None
    bound: float | None = None
    counterexample: dict[str, Any] | None = None
    cases: int = 0
    seconds: float = 0.0
    message: str = ""
    details: list[dict[str, Any]] | None = None

    @property
    def ok(self) -> bool:
        """True when the check passed or was skipped."""
        return self.status in ("passed", "skipped")

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (``json.dumps`` works on it)."""
        return jsonable(dataclasses.asdict(self))


@dataclasses.dataclass
class Outcome:
    """What a check function returns; the runner adds name, group and timing."""

    passed: bool
    worst_error: float | None = None
    bound: float | None = None
    counterexample: dict[str, Any] | None = None
    cases: int = 0
    message: str = ""
    details: list[dict[str, Any]] | None = None


def jsonable(x: Any) -> Any:
    """Convert numpy scalars and arrays (recursively) to JSON-compatible Python data."""
    if isinstance(x, Mapping):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating | float):
        v = float(x)
        return v if math.isfinite(v) else repr(v)
    return x


def worst_case(errors: np.ndarray, bounds: np.ndarray | float,
               inputs: Mapping[str, np.ndarray], what: str = "error") -> Outcome:
    """Outcome of a per-case comparison ``errors <= bounds`` (NaN errors fail).

    Parameters
    ----------
    errors : ndarray, shape (N,)
        Measured error per case.
    bounds : float or ndarray, shape (N,)
        Allowed error per case (> 0).
    inputs : mapping of str to ndarray with first axis N
        Inputs and outputs per case; the worst row becomes the counterexample.
    what : str
        Name of the measured quantity for the message.
    """
    errors = np.asarray(errors, dtype=np.float64)
    bounds = np.broadcast_to(np.asarray(bounds, dtype=np.float64), errors.shape)
    if errors.size == 0:
        return Outcome(False, message="no cases were evaluated")
    ratio = np.where(np.isnan(errors), np.inf, errors / bounds)
    i = int(np.argmax(ratio))
    bad = int(np.count_nonzero(ratio > 1.0))
    passed = bad == 0
    cex = {k: np.asarray(v)[i] for k, v in inputs.items()}
    msg = (f"worst {what} {errors[i]:.3g} = {ratio[i]:.3g} x bound" if passed else
           f"{bad} of {errors.size} cases exceed the bound; worst {what} {errors[i]:.3g} "
           f"= {ratio[i]:.3g} x bound")
    return Outcome(passed, float(errors[i]), float(bounds[i]), jsonable(cex), int(errors.size), msg)


def combine(*outcomes: Outcome) -> Outcome:
    """One outcome from several partial ones: fails if any fails; worst is the worst ratio."""
    def ratio(o: Outcome) -> float:
        if o.worst_error is None or not o.bound:
            return 0.0 if o.passed else math.inf
        return o.worst_error / o.bound if math.isfinite(o.worst_error) else math.inf

    failing = [o for o in outcomes if not o.passed]
    pick = max(failing or outcomes, key=ratio)
    cases = sum(o.cases for o in outcomes)
    msgs = "; ".join(o.message for o in failing) if failing else pick.message
    return dataclasses.replace(pick, passed=not failing, cases=cases, message=msgs)


def _fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3g}"


def format_table(results: Iterable[CheckResult], title: str = "") -> str:
    """A plain-text table of results plus a summary line (and failure details)."""
    results = list(results)
    head = ("check", "status", "worst error", "bound", "cases", "seconds")
    rows = [(r.name, r.status.upper() if r.status in ("failed", "error") else r.status,
             _fmt(r.worst_error), _fmt(r.bound), str(r.cases), f"{r.seconds:.2f}")
            for r in results]
    widths = [max(len(h), *(len(row[i]) for row in rows)) if rows else len(h)
              for i, h in enumerate(head)]
    lines = [title] if title else []
    lines.append("  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)))
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) if j < 2 else c.rjust(w)
                        for j, (c, w) in enumerate(zip(row, widths, strict=True)))
              for row in rows]
    counts = {s: sum(r.status == s for r in results) for s in STATUSES}
    total = sum(r.seconds for r in results)
    lines.append(f"{counts['passed']} passed, {counts['failed']} failed, {counts['error']} errors, "
                 f"{counts['skipped']} skipped in {total:.2f} s")
    details = [r for r in results if not r.ok or r.status == "skipped"]
    if details:
        lines.append("")
    for r in details:
        lines.append(f"{r.name} ({r.status}): {r.message}")
        if not r.ok and r.counterexample:
            lines.append(f"    counterexample: {r.counterexample}")
    return "\n".join(lines)
