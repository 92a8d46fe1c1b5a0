"""The check registry: one list of checks behind both front doors (CLI and pytest plugin).

A check is a function ``f(subject) -> Outcome`` registered with :func:`check`, which
records its name, groups, required capabilities and a one-line description. New groups
(for example a later ``stability`` catalogue needing an ``intersect`` capability) are
new modules in :mod:`optics_checks.checks` listed in :data:`CHECK_MODULES`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import signal
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence

from .messages import one_line
from .protocol import ProtocolError, SkipCheck, Subject  # SkipCheck: defined by the protocol
from .results import CheckResult, Outcome

#: Seconds one check may run before it is reported as a failure (``--timeout``): the
#: slowest built-in check takes about a minute on a loaded 2-core machine.
DEFAULT_TIMEOUT = 600.0

#: Modules whose import registers checks, in report order.
CHECK_MODULES = (
    "optics_checks.checks.reflection",
    "optics_checks.checks.refraction",
    "optics_checks.checks.energy",
    "optics_checks.checks.sampling",
    "optics_checks.checks.roots",
    "optics_checks.checks.intersections",
    "optics_checks.checks.mirrors",
    "optics_checks.checks.render",
    "optics_checks.checks.render_shadow",
    "optics_checks.checks.render_falloff",
    "optics_checks.checks.render_spot",
    "optics_checks.checks.render_penumbra",
    "optics_checks.checks.render_tir",
    "optics_checks.checks.render_pixel_sampling",
    "optics_checks.checks.render_refraction_index",
    "optics_checks.checks.render_reflection_direction",
    "optics_checks.checks.render_recursion_depth",
    "optics_checks.checks.render_highlight",
    "optics_checks.checks.render_tir_edge",
    "optics_checks.checks.render_energy_bound",
    "optics_checks.checks.render_lobe",
    "optics_checks.checks.render_weights",
    "optics_checks.checks.render_combined",
    "optics_checks.checks.render_area_light",
    "optics_checks.stability.checks",
)


@dataclasses.dataclass(frozen=True)
class Check:
    """A registered check.

    Attributes
    ----------
    name : str
        Unique name, usable with ``--only``.
    groups : tuple of str
        Groups it belongs to; the first is its primary group.
    requires : frozenset of str
        Capabilities it needs (see :data:`optics_checks.protocol.CAPABILITIES`).
    description : str
        One line for ``optics-checks list``.
    func : callable
        ``func(subject) -> Outcome``.
    statistical_tests : int
        Number of p-values it computes; the Šidák correction is taken over the sum of
        these over *all registered* checks, so the threshold does not depend on
        ``--only``.
    """

    name: str
    groups: tuple[str, ...]
    requires: frozenset[str]
    description: str
    func: Callable[[Subject], Outcome]
    statistical_tests: int = 0

    @property
    def group(self) -> str:
        return self.groups[0]


_REGISTRY: dict[str, Check] = {}

#: Groups run only when named (``--only robustness``): they test inputs outside the
#: protocol's domain, which a conforming implementation may reject.
OPT_IN_GROUPS = frozenset({"robustness"})


def check(name: str, groups: str | Sequence[str], requires: Iterable[str], description: str,
          statistical_tests: int = 0) -> Callable[[Callable[[Subject], Outcome]],
                                                  Callable[[Subject], Outcome]]:
    """Decorator registering ``func(subject) -> Outcome`` as a check."""
    groups = (groups,) if isinstance(groups, str) else tuple(groups)

    def register(func: Callable[[Subject], Outcome]) -> Callable[[Subject], Outcome]:
        if name in _REGISTRY and _REGISTRY[name].func.__qualname__ != func.__qualname__:
            raise ValueError(f"duplicate check name {name!r}")
        _REGISTRY[name] = Check(name, groups, frozenset(requires), description, func,
                                statistical_tests)
        return func

    return register


def all_checks() -> list[Check]:
    """Every registered check, in report order."""
    for mod in CHECK_MODULES:
        importlib.import_module(mod)
    rank = {m: i for i, m in enumerate(CHECK_MODULES)}
    # Report order is module order, whatever order the modules were first imported in.
    return sorted(_REGISTRY.values(), key=lambda c: rank.get(c.func.__module__, len(rank)))


def groups() -> list[str]:
    """Group names in order of first appearance."""
    seen: dict[str, None] = {}
    for c in all_checks():
        for g in c.groups:
            seen.setdefault(g, None)
    return list(seen)


def select(only: Iterable[str] | None = None) -> list[Check]:
    """Checks named by group or check names (comma-separated items allowed).

    Without names: every check outside :data:`OPT_IN_GROUPS`.

    Raises
    ------
    KeyError
        For a name that is neither a group nor a check; the message lists valid names.
    """
    checks = all_checks()
    if not only:
        return [c for c in checks if not OPT_IN_GROUPS.intersection(c.groups)]
    wanted = {w.strip() for item in only for w in item.split(",") if w.strip()}
    known = {c.name for c in checks} | set(groups())
    unknown = sorted(wanted - known)
    if unknown:
        raise KeyError(f"unknown check or group {', '.join(map(repr, unknown))}; groups: "
                       f"{', '.join(groups())}; checks: {', '.join(c.name for c in checks)}")
    return [c for c in checks if c.name in wanted or wanted.intersection(c.groups)]


def statistical_test_count() -> int:
    """Total number of p-values over all registered checks (the Šidák ``m``)."""
    return max(1, sum(c.statistical_tests for c in all_checks()))


class CheckTimeout(BaseException):
    """Raised in a check that ran past its timeout. A BaseException, so that a check's
    own ``except Exception`` cannot swallow it."""


@contextlib.contextmanager
def _deadline(seconds: float | None) -> Iterator[None]:
    """Raise :class:`CheckTimeout` in this thread after ``seconds`` (SIGALRM; only in
    the main thread: elsewhere :func:`run_check` runs the check on a watched thread)."""
    if not seconds:
        yield
        return

    def fire(signum, frame):
        raise CheckTimeout()

    previous = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _call(func: Callable[[Subject], Outcome], subject: Subject, timeout: float | None
          ) -> Outcome:
    """``func(subject)`` within ``timeout`` seconds, or :class:`CheckTimeout`."""
    if (not timeout or threading.current_thread() is threading.main_thread()) \
            and hasattr(signal, "setitimer"):
        with _deadline(timeout):
            return func(subject)
    box: dict = {}

    def target():
        try:
            box["out"] = func(subject)
        except BaseException as exc:  # noqa: BLE001 - handed to the caller
            box["exc"] = exc

    worker = threading.Thread(target=target, daemon=True, name="optics-check")
    worker.start()
    worker.join(timeout)
    if worker.is_alive():  # abandoned: a daemon thread cannot be stopped from outside
        raise CheckTimeout()
    if "exc" in box:
        raise box["exc"]
    return box["out"]


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    if not frames:
        return ""
    user = [f for f in frames if "optics_checks" not in f.filename.replace("\\", "/")]
    f = (user or frames)[-1]
    return f" (at {f.filename}:{f.lineno})"


def run_check(chk: Check, subject: Subject, timeout: float | None = DEFAULT_TIMEOUT
              ) -> CheckResult:
    """Run one check; missing capabilities skip.

    Whatever the implementation does, the run goes on and this check reports it as
    status ``error`` (a failure) with a one-line message: an exception it raised
    (``SystemExit`` included), a result of the wrong shape or type
    (:class:`~optics_checks.protocol.ProtocolError`), or running past ``timeout``
    seconds. Values it returns that are NaN fail the comparison that meets them.
    Ctrl-C (``KeyboardInterrupt``) still stops the whole run.
    """
    missing = sorted(chk.requires - subject.capabilities)
    if missing:
        return CheckResult(chk.name, chk.group, "skipped",
                           message=f"implementation lacks {', '.join(missing)}")
    start = time.perf_counter()

    def error(message: str) -> CheckResult:
        return CheckResult(chk.name, chk.group, "error", seconds=time.perf_counter() - start,
                           message=one_line(message))

    try:
        out = _call(chk.func, subject, timeout)
    except SkipCheck as exc:
        return CheckResult(chk.name, chk.group, "skipped", message=str(exc),
                           seconds=time.perf_counter() - start)
    except CheckTimeout:
        return error(f"timed out after {timeout:g} s: the implementation did not return "
                     "(raise --timeout if it is only slow)")
    except ProtocolError as exc:
        return error(f"the implementation broke the protocol: {exc}")
    except (Exception, SystemExit) as exc:
        return error(f"{type(exc).__name__}: {exc}{_where(exc)}")
    if not isinstance(out, Outcome):  # pragma: no cover - a check's own bug
        return error(f"check returned {type(out).__name__}, not an Outcome")
    return CheckResult(chk.name, chk.group, "passed" if out.passed else "failed",
                       out.worst_error, out.bound, out.counterexample, out.cases,
                       time.perf_counter() - start, out.message, out.details)


def run_checks(impl: object, only: Iterable[str] | None = None,
               name: str | None = None, timeout: float | None = DEFAULT_TIMEOUT
               ) -> list[CheckResult]:
    """Run the selected checks (all by default) on ``impl``; never prints.

    Parameters
    ----------
    impl : object or Subject
        The implementation.
    only : iterable of str, optional
        Group or check names.
    name : str, optional
        Name for reports.
    timeout : float or None
        Seconds each check may take (None: no limit).
    """
    subject = impl if isinstance(impl, Subject) else Subject(impl, name)
    return [run_check(c, subject, timeout) for c in select(only)]
