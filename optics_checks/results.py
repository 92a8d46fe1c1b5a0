"""Check results: a JSON-serialisable dataclass, a worst-case helper, a text table, and the
versioned run record behind ``--json``, ``--junit``, ``--report`` and campaigns.

The run record (:func:`run_record`) is the one stable machine-readable form of a run; its
layout is :data:`SCHEMA` at version :data:`SCHEMA_VERSION` (documented in
``docs/reports.md``). Adding a key is compatible; renaming or removing one bumps the
version.
"""

from __future__ import annotations

import dataclasses
import math
import platform
import sys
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
    groups : list of str
        Every group the check belongs to (the first is ``group``).
    bound_kind : str or None
        How ``bound`` is to be read (one of :data:`BOUND_KINDS`).
    reproduce : str
        The command that reruns this check alone (``optics-checks run --impl X --only
        CHECK [--seeds …]``); empty when the run has no ``--impl`` string.
    scenes : list of dict or None
        Per scene of a render check: ``{"scene", "status", "worst_error", "bound",
        "message"}``; None for checks that render nothing.
    artefacts : list of str
        Files the check saved, relative to the run's artefact directory.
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
    groups: list[str] = dataclasses.field(default_factory=list)
    bound_kind: str | None = None
    reproduce: str = ""
    scenes: list[dict[str, Any]] | None = None
    artefacts: list[str] = dataclasses.field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.groups:
            self.groups = [self.group]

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
    #: How ``bound`` is to be read (:data:`BOUND_KINDS`); None: the check's default.
    bound_kind: str | None = None
    #: Per-scene results of a render check (see :attr:`CheckResult.scenes`).
    scenes: list[dict[str, Any]] | None = None


def plain(x: Any, *, finite: bool = False) -> Any:
    """Numpy scalars and arrays (recursively) as plain Python numbers, bools and lists, so
    that their ``repr`` pastes back into Python; ``finite=True`` also writes non-finite
    floats as strings (``"nan"``, ``"inf"``: JSON-compatible, see :func:`jsonable`)."""
    if isinstance(x, Mapping):
        return {str(k): plain(v, finite=finite) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return plain(x.tolist(), finite=finite)
    if isinstance(x, list | tuple):
        return [plain(v, finite=finite) for v in x]
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating | float):
        v = float(x)
        return repr(v) if finite and not math.isfinite(v) else v
    if isinstance(x, np.str_):
        return str(x)
    return x


def python_literal(x: Any) -> str:
    """``x`` (plain data) written as a Python expression: ``float('nan')`` and
    ``float('inf')`` for non-finite floats, the ``repr`` of everything else."""
    x = plain(x)
    if isinstance(x, float) and not math.isfinite(x):
        return f"float({repr(x)!r})"
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k!r}: {python_literal(v)}" for k, v in x.items()) + "}"
    if isinstance(x, list):
        return "[" + ", ".join(python_literal(v) for v in x) + "]"
    return repr(x)


def jsonable(x: Any) -> Any:
    """Convert numpy scalars and arrays (recursively) to JSON-compatible Python data."""
    return plain(x, finite=True)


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


def combine(*outcomes: Outcome, notes: Iterable[str] = ()) -> Outcome:
    """One outcome from several partial ones: fails if any fails; worst is the worst ratio.

    ``notes`` (what each part measured) are appended to the message, ``"; "``-separated;
    the parts' per-scene results (:attr:`Outcome.scenes`), where any has them, are
    concatenated in order.
    """
    def ratio(o: Outcome) -> float:
        if o.worst_error is None or not o.bound:
            return 0.0 if o.passed else math.inf
        return o.worst_error / o.bound if math.isfinite(o.worst_error) else math.inf

    failing = [o for o in outcomes if not o.passed]
    pick = max(failing or outcomes, key=ratio)
    cases = sum(o.cases for o in outcomes)
    msgs = "; ".join(o.message for o in failing) if failing else pick.message
    notes = list(notes)
    if notes:
        msgs += "; " + "; ".join(notes)
    scenes = [r for o in outcomes for r in (o.scenes or ())]
    return dataclasses.replace(pick, passed=not failing, cases=cases, message=msgs,
                               scenes=scenes or pick.scenes)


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
        kind = f", {r.bound_kind} bound" if r.bound is not None and r.bound_kind else ""
        lines.append(f"{r.name} ({r.status}{kind}): {r.message}")
        if not r.ok and r.counterexample:
            lines.append(f"    counterexample: {python_literal(r.counterexample)}")
        if not r.ok and r.reproduce:
            lines.append(f"    reproduce: {r.reproduce}")
    return "\n".join(lines)


#: Version of the run-record layout (``schema_version`` in ``--json`` files).
SCHEMA_VERSION = 1
#: Identifier of the layout (``schema`` in ``--json`` files).
SCHEMA = "optics-checks/run"

#: How a check's bound is to be read: ``forward`` (error of the output against the exact
#: answer, scaled by u and conditioning), ``backward`` (the smallest input perturbation
#: explaining the output), ``statistical`` (a test statistic against its Šidák-corrected
#: critical value).
BOUND_KINDS = ("forward", "backward", "statistical")

#: Keys of a run record and of each of its ``results`` entries, with their JSON types.
RECORD_KEYS = {"schema": "string", "schema_version": "integer", "implementation": "string",
               "spec": "string or null", "dtype": "string", "capabilities": "array of string",
               "conventions": "object", "versions": "object of string",
               "command": "array of string", "started": "string (ISO 8601, UTC)",
               "seconds": "number", "counts": "object of integer", "ok": "boolean",
               "results": "array of result",
               "check_seconds": "number (the checks alone)",
               "report_seconds": "number or null (writing --report)"}
RESULT_KEYS = {"name": "string", "group": "string", "groups": "array of string",
               "status": "string (passed|failed|skipped|error)",
               "worst_error": "number or null", "bound": "number or null",
               "bound_kind": "string (forward|backward|statistical)",
               "counterexample": "object or null", "cases": "integer", "seconds": "number",
               "message": "string", "details": "array of object or null",
               "reproduce": "string", "scenes": "array of object or null",
               "artefacts": "array of string"}


def versions() -> dict[str, str]:
    """Versions of Python, the platform, this package and its numerical dependencies."""
    from importlib import metadata

    import scipy

    out = {"python": sys.version.split()[0], "platform": platform.platform(),
           "numpy": np.__version__, "scipy": scipy.__version__}
    try:
        out["optics_checks"] = metadata.version("reference-tracer")
    except metadata.PackageNotFoundError:  # a source tree that is not installed
        out["optics_checks"] = "unknown"
    return out


def run_record(subject: Any, results: Iterable[CheckResult], seconds: float, *,
               spec: str | None = None, command: Iterable[str] | None = None,
               started: str | None = None) -> dict[str, Any]:
    """The versioned, JSON-ready record of one run (layout :data:`RECORD_KEYS`).

    Parameters
    ----------
    subject : optics_checks.protocol.Subject
        The implementation that was checked.
    results : iterable of CheckResult
        Its results, in report order.
    seconds : float
        Wall time of the run.
    spec : str, optional
        The ``--impl`` string it was loaded from.
    command : iterable of str, optional
        Command line that reproduces the run.
    started : str, optional
        ISO 8601 start time (default: now).
    """
    import datetime

    rows = []
    for r in results:
        d = r.to_dict()
        if d.get("bound_kind") not in BOUND_KINDS:
            d["bound_kind"] = "forward"
        rows.append({k: d.get(k) for k in RESULT_KEYS})
    counts = {s: sum(row["status"] == s for row in rows) for s in STATUSES}
    conventions = getattr(subject, "conventions", None)
    if conventions is None:  # a Subject: the implementation's declaration
        conventions = getattr(getattr(subject, "impl", None), "conventions", None) or {}
    return {
        "schema": SCHEMA, "schema_version": SCHEMA_VERSION,
        "implementation": subject.name, "spec": spec, "dtype": subject.dtype.name,
        "capabilities": sorted(subject.capabilities),
        "conventions": jsonable(dict(conventions)),
        "versions": versions(),
        "command": list(command) if command is not None else [],
        "started": started or datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "seconds": float(seconds), "counts": counts,
        "ok": counts["failed"] == 0 and counts["error"] == 0,
        "results": rows, "check_seconds": float(seconds), "report_seconds": None,
    }
