"""The check registry: one list of checks behind both front doors (CLI and pytest plugin).

A check is a function ``f(subject) -> Outcome`` registered with :func:`check`, which
records its name, groups, required capabilities and a one-line description. New groups
(for example a later ``stability`` catalogue needing an ``intersect`` capability) are
new modules in :mod:`optics_checks.checks` listed in :data:`CHECK_MODULES`.
"""

from __future__ import annotations

import dataclasses
import importlib
import time
import traceback
from collections.abc import Callable, Iterable, Sequence

from .protocol import Subject
from .results import CheckResult, Outcome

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
    "optics_checks.checks.render_energy_bound",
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


def run_check(chk: Check, subject: Subject) -> CheckResult:
    """Run one check; missing capabilities skip, exceptions become status ``error``."""
    missing = sorted(chk.requires - subject.capabilities)
    if missing:
        return CheckResult(chk.name, chk.group, "skipped",
                           message=f"implementation lacks {', '.join(missing)}")
    start = time.perf_counter()
    try:
        out = chk.func(subject)
    except SkipCheck as exc:
        return CheckResult(chk.name, chk.group, "skipped", message=str(exc),
                           seconds=time.perf_counter() - start)
    except Exception as exc:
        where = traceback.extract_tb(exc.__traceback__)[-1]
        return CheckResult(chk.name, chk.group, "error", seconds=time.perf_counter() - start,
                           message=f"{type(exc).__name__}: {exc} (at {where.filename}:"
                                   f"{where.lineno})")
    return CheckResult(chk.name, chk.group, "passed" if out.passed else "failed",
                       out.worst_error, out.bound, out.counterexample, out.cases,
                       time.perf_counter() - start, out.message, out.details)


def run_checks(impl: object, only: Iterable[str] | None = None,
               name: str | None = None) -> list[CheckResult]:
    """Run the selected checks (all by default) on ``impl``; never prints.

    Parameters
    ----------
    impl : object or Subject
        The implementation.
    only : iterable of str, optional
        Group or check names.
    name : str, optional
        Name for reports.
    """
    subject = impl if isinstance(impl, Subject) else Subject(impl, name)
    return [run_check(c, subject) for c in select(only)]


class SkipCheck(Exception):
    """Raised by a check that cannot run on this implementation (message = reason)."""
