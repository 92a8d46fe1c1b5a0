"""The check registry: one list of checks behind both front doors (CLI and pytest plugin).

A check is a function ``f(subject) -> Outcome``, or ``f(subject, ctx) -> Outcome`` when
it needs the run context (:class:`~optics_checks.context.RunContext`), registered with
:func:`check`, which records its name, groups, required capabilities, a one-line
description and, for a statistical check, its number of p-values and default seed set.
Checks are found by their declaration: :func:`all_checks` imports every module of the
:data:`CHECK_PACKAGES` (nothing to list by hand); :data:`CHECK_MODULES` only fixes the
report order of the modules it names (the others follow in name order).
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import inspect
import pkgutil
import shlex
import signal
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from .context import RunContext, SeedError, context_of
from .messages import one_line
from .protocol import CAPABILITIES, ProtocolError, SkipCheck, Subject  # SkipCheck: the protocol's
from .results import BOUND_KINDS, CheckResult, Outcome, plain

#: Seconds one check may run before it is reported as a failure (``--timeout``): the
#: slowest built-in check takes about a minute on a loaded 2-core machine.
DEFAULT_TIMEOUT = 600.0

#: Packages whose every module is imported to register checks (discovery).
CHECK_PACKAGES = ("optics_checks.checks", "optics_checks.stability")

#: Report order of the check modules (modules not named here follow, in name order).
CHECK_MODULES = (
    "optics_checks.checks.reflection",
    "optics_checks.checks.refraction",
    "optics_checks.checks.energy",
    "optics_checks.checks.sampling",
    "optics_checks.checks.light_points",
    "optics_checks.checks.roots",
    "optics_checks.checks.intersections",
    "optics_checks.checks.shadow_segments",
    "optics_checks.checks.batches",
    "optics_checks.checks.mirrors",
    "optics_checks.checks.render",
    "optics_checks.checks.render_shadow",
    "optics_checks.checks.render_falloff",
    "optics_checks.checks.render_attenuation_mixed",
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
    "optics_checks.checks.render_caustics",
    "optics_checks.checks.render_lobe",
    "optics_checks.checks.render_weights",
    "optics_checks.checks.render_combined",
    "optics_checks.checks.render_area_light",
    "optics_checks.checks.render_camera_in_glass",
    "optics_checks.checks.render_grid_light",
    "optics_checks.checks.render_media_overlap",
    "optics_checks.checks.render_generations",
    "optics_checks.checks.render_solid_parts",
    "optics_checks.checks.render_image_sizes",
    "optics_checks.checks.render_half_vector",
    "optics_checks.checks.render_grid_tangent",
    "optics_checks.checks.render_branching_tree",
    "optics_checks.checks.render_light_defaults",
    "optics_checks.checks.render_eye_inner_solid",
    "optics_checks.checks.render_grid_remainder",
    "optics_checks.checks.render_tir_medium",
    "optics_checks.checks.render_nested_nine",
    "optics_checks.checks.render_pixel_tree",
    "optics_checks.checks.render_background_row",
    "optics_checks.checks.render_lone_leaving",
    "optics_checks.checks.render_image_output",
    "optics_checks.checks.render_torus_inside",
    "optics_checks.checks.render_parallel_faces",
    "optics_checks.checks.render_torus_shadow",
    "optics_checks.checks.render_torus_outline",
    "optics_checks.checks.render_refuses_forbidden",
    "optics_checks.checks.render_oracle",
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
        ``func(subject) -> Outcome`` or ``func(subject, ctx) -> Outcome``.
    statistical_tests : int
        Number of p-values it computes; the Šidák correction is taken over the sum of
        these over *all registered* checks, so the threshold does not depend on
        ``--only``.
    seeds : tuple of int or None
        Default seed set of a statistical check (``--seeds`` replaces it, same length).
    """

    name: str
    groups: tuple[str, ...]
    requires: frozenset[str]
    description: str
    func: Callable[..., Outcome]
    statistical_tests: int = 0
    seeds: tuple[int, ...] | None = None

    @property
    def group(self) -> str:
        return self.groups[0]

    @property
    def wants_context(self) -> bool:
        """True when ``func`` declares a ``ctx`` parameter."""
        return "ctx" in inspect.signature(self.func).parameters

    def result_fields(self, ctx: RunContext) -> dict[str, Any]:
        """The result keys a runner fills from the declaration (before the check runs)."""
        return {"groups": list(self.groups), "reproduce": self.reproduce(ctx.spec, ctx.seeds),
                "bound_kind": "statistical" if self.statistical_tests else "forward"}

    def reproduce(self, spec: str | None, seeds: tuple[int, ...] | None = None) -> str:
        """The command that reruns this check alone (with ``seeds`` if it uses them)."""
        if not spec:
            return ""
        cmd = ["optics-checks", "run", "--impl", spec, "--only", self.name]
        if seeds is not None and self.seeds is not None:
            cmd += ["--seeds", ",".join(map(str, seeds))]
        return shlex.join(cmd)


_REGISTRY: dict[str, Check] = {}

#: Groups run only when named (``--only robustness``): robustness tests inputs outside the
#: protocol's domain, which a conforming implementation may reject; caustics renders
#: photon maps of millions of photons (minutes, docs/caustics.md §7).
OPT_IN_GROUPS = frozenset({"robustness", "caustics"})


def check(name: str, groups: str | Sequence[str], requires: Iterable[str], description: str,
          statistical_tests: int = 0, seeds: Sequence[int] | None = None
          ) -> Callable[[Callable[..., Outcome]], Callable[..., Outcome]]:
    """Decorator registering ``func(subject[, ctx]) -> Outcome`` as a check.

    ``seeds`` is a statistical check's default seed set; it reads the run's set with
    ``ctx.seeds_for(default)``.
    """
    groups = (groups,) if isinstance(groups, str) else tuple(groups)

    def register(func: Callable[..., Outcome]) -> Callable[..., Outcome]:
        if name in _REGISTRY and _REGISTRY[name].func.__qualname__ != func.__qualname__:
            raise ValueError(f"duplicate check name {name!r}")
        _REGISTRY[name] = Check(name, groups, frozenset(requires), description, func,
                                statistical_tests, tuple(seeds) if seeds is not None else None)
        return func

    return register


def check_modules() -> list[str]:
    """Every module of :data:`CHECK_PACKAGES`, in report order (imported by :func:`all_checks`)."""
    found = set(CHECK_MODULES)
    for pkg_name in CHECK_PACKAGES:
        pkg = importlib.import_module(pkg_name)
        for info in pkgutil.iter_modules(pkg.__path__, pkg_name + "."):
            if not info.ispkg:
                found.add(info.name)
    rank = {m: i for i, m in enumerate(CHECK_MODULES)}
    return sorted(found, key=lambda m: (rank.get(m, len(rank)), m))


def all_checks() -> list[Check]:
    """Every registered check, in report order."""
    modules = check_modules()
    for mod in modules:
        importlib.import_module(mod)
    rank = {m: i for i, m in enumerate(modules)}
    # Report order is module order, whatever order the modules were first imported in.
    return sorted(_REGISTRY.values(), key=lambda c: rank.get(c.func.__module__, len(rank)))


def groups() -> list[str]:
    """Group names in order of first appearance."""
    seen: dict[str, None] = {}
    for c in all_checks():
        for g in c.groups:
            seen.setdefault(g, None)
    return list(seen)


class EmptySelection(KeyError):
    """``--only`` given, but naming no check (``--only ""``, ``--only ,``)."""


def select(only: Iterable[str] | None = None) -> list[Check]:
    """Checks named by group or check names (comma-separated items allowed).

    Without names (None or an empty list): every check outside :data:`OPT_IN_GROUPS`. A
    group name selects the checks whose *primary* group it is (``energy`` is the Fresnel
    checks, not the render checks that also carry ``energy``); a name that is no check's
    primary group (``geometry``) selects the checks carrying it.

    Raises
    ------
    EmptySelection
        When names are given but all are blank.
    KeyError
        For a name that is neither a group nor a check; the message lists valid names.
    """
    checks = all_checks()
    items = list(only) if only is not None else []
    if not items:
        return [c for c in checks if not OPT_IN_GROUPS.intersection(c.groups)]
    wanted = {w.strip() for item in items for w in item.split(",") if w.strip()}
    if not wanted:
        raise EmptySelection(f"--only {', '.join(map(repr, items))} names no check or group; "
                             f"groups: {', '.join(groups())}")
    known = {c.name for c in checks} | set(groups())
    unknown = sorted(wanted - known)
    if unknown:
        from .messages import did_you_mean

        hint = did_you_mean(unknown[0], sorted(known))
        raise KeyError(f"unknown check or group {', '.join(map(repr, unknown))}{hint}; groups: "
                       f"{', '.join(groups())}; checks: {', '.join(c.name for c in checks)}")
    primary = {c.group for c in checks}
    return [c for c in checks if c.name in wanted or c.group in wanted
            or wanted.intersection(set(c.groups) - primary)]


def seed_lengths() -> set[int]:
    """Lengths of the statistical checks' default seed sets (a run's set must have one)."""
    return {len(c.seeds) for c in all_checks() if c.seeds is not None}


def validate_seeds(seeds: Sequence[Any] | str) -> tuple[int, ...]:
    """``seeds`` as a tuple of ints usable by every statistical check.

    Raises
    ------
    SeedError
        With one line saying why (not integers, or not as many as the checks' own sets,
        so that their Šidák correction holds).
    """
    from .context import parse_seeds

    out = parse_seeds(seeds)
    lengths = seed_lengths()
    if lengths and len(out) not in lengths:
        raise SeedError(f"expected {' or '.join(map(str, sorted(lengths)))} seeds (as many as "
                        f"the statistical checks' own sets, so that their Šidák correction "
                        f"holds), got {len(out)}")
    return out


def statistical_test_count() -> int:
    """Total number of p-values over all registered checks (the Šidák ``m``)."""
    return max(1, sum(c.statistical_tests for c in all_checks()))


class SceneRefused(Exception):
    """Raised by the render checks' shared renderer (:func:`.checks._imaging.render_all`)
    when the implementation raised on scenes it was asked to render instead of returning
    an image: every scene a render check writes is legal (each field inside its documented
    range), and the render protocol asks for an image of every legal scene, so
    :func:`run_check` reports the check *failed* (not ``error``), naming the scenes and
    the exceptions (:meth:`outcome`). ``refused`` maps scene name to the exception."""

    def __init__(self, refused: dict[str, Exception]) -> None:
        self.refused = dict(refused)
        super().__init__(", ".join(f"{n}: {type(e).__name__}: {e}"
                                   for n, e in self.refused.items()))

    def outcome(self) -> Outcome:
        """The failed outcome: the first refused scene is the counterexample, and the
        per-scene results are the refused scenes only (the check judged no other)."""
        name, exc = next(iter(self.refused.items()))
        first = refused_part(name, exc)
        more = len(self.refused) - 1
        scenes = [{"scene": n, "status": "failed", "worst_error": None, "bound": None,
                   "message": f"refused: {type(e).__name__}: {e}"}
                  for n, e in self.refused.items()]
        return Outcome(False, None, None, first.counterexample, 0,
                       first.message + (f"; {more} more scene(s) refused: "
                                        f"{', '.join(list(self.refused)[1:])}" if more else ""),
                       scenes=scenes)


def refused_part(name: str, exc: Exception) -> Outcome:
    """The failed part of one legal scene the implementation raised on instead of
    rendering it (:class:`SceneRefused`; :func:`.checks.render_oracle.render_oracle` judges
    its other scenes beside it)."""
    return Outcome(False, None, None, {"scene": name, "raised": type(exc).__name__,
                                       "reason": str(exc)}, 0,
                   one_line(f"{name}: the implementation raised {type(exc).__name__} on a "
                            f"legal scene (every field inside its documented range) instead "
                            f"of rendering it: {exc}{_where(exc)}"))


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


def _call(func: Callable[[], Outcome], timeout: float | None) -> Outcome:
    """``func()`` within ``timeout`` seconds, or :class:`CheckTimeout`."""
    if (not timeout or threading.current_thread() is threading.main_thread()) \
            and hasattr(signal, "setitimer"):
        with _deadline(timeout):
            return func()
    box: dict = {}

    def target():
        try:
            box["out"] = func()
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
    """Where ``exc`` was raised: the protocol function the check called (the innermost
    :class:`~optics_checks.protocol.Subject` method named after a capability) and the
    innermost frame outside optics_checks."""
    frames = traceback.extract_tb(exc.__traceback__)
    if not frames:
        return ""
    user = [f for f in frames if "optics_checks" not in f.filename.replace("\\", "/")]
    f = (user or frames)[-1]
    called = [g.name for g in frames if g.name in CAPABILITIES
              and g.filename.replace("\\", "/").endswith("optics_checks/protocol.py")]
    return (f" (in the implementation's {called[-1]}," if called else " (") + \
        f" at {f.filename}:{f.lineno})"


def run_check(chk: Check, subject: Subject, timeout: float | None = DEFAULT_TIMEOUT,
              ctx: RunContext | None = None) -> CheckResult:
    """Run one check; missing capabilities skip.

    Whatever the implementation does, the run goes on and this check reports it as
    status ``error`` (a failure) with a one-line message: an exception it raised
    (``SystemExit`` included), a result of the wrong shape or type
    (:class:`~optics_checks.protocol.ProtocolError`), or running past ``timeout``
    seconds. Values it returns that are NaN fail the comparison that meets them. One
    exception: a render check's legal scene the implementation raised on
    (:class:`SceneRefused`) is the check's failure, status ``failed``. Ctrl-C
    (``KeyboardInterrupt``) still stops the whole run. (Containing an implementation
    that ends or wedges the process takes a child process: :mod:`optics_checks.isolation`.)

    ``ctx`` is bound to ``subject`` (its render cache, artefact directory and seeds are
    the check's); without one the subject's own (or a fresh) context is used.
    """
    ctx = context_of(subject) if ctx is None else ctx.bind(subject)
    ctx.take_saved()
    ctx.take_scenes(None)
    base = chk.result_fields(ctx)
    missing = sorted(chk.requires - subject.capabilities)
    if missing:
        return _finish(ctx, CheckResult(chk.name, chk.group, "skipped", **base,
                                        message=f"implementation lacks {', '.join(missing)}"))
    start = time.perf_counter()

    def error(message: str) -> CheckResult:
        return CheckResult(chk.name, chk.group, "error", seconds=time.perf_counter() - start,
                           message=one_line(message), artefacts=ctx.take_saved(), **base)

    def check(s: Any) -> Outcome:
        return chk.func(s, ctx) if chk.wants_context else chk.func(s)

    def call() -> Outcome:  # a memo reuses an outcome whose whole exchange replays equal
        return check(subject) if ctx.memo is None else ctx.memo.run(chk.name, subject, ctx,
                                                                    timeout, check)

    try:
        out = _call(call, timeout)
    except SceneRefused as exc:  # a legal scene the implementation raised on: a failure
        out = exc.outcome()
    except SkipCheck as exc:
        return _finish(ctx, CheckResult(chk.name, chk.group, "skipped", message=str(exc),
                                        seconds=time.perf_counter() - start, **base))
    except CheckTimeout:
        return _finish(ctx, error(f"timed out after {timeout:g} s: the implementation did not "
                                  "return (raise --timeout if it is only slow)"))
    except SeedError as exc:
        return _finish(ctx, error(f"--seeds: {exc}"))
    except ProtocolError as exc:
        return _finish(ctx, error(f"the implementation broke the protocol: {exc}"))
    except (Exception, SystemExit) as exc:
        return _finish(ctx, error(f"{type(exc).__name__}: {exc}{_where(exc)}"))
    if not isinstance(out, Outcome):  # pragma: no cover - a check's own bug
        return _finish(ctx, error(f"check returned {type(out).__name__}, not an Outcome"))
    scenes = ctx.take_scenes(bool(out.passed))
    if out.scenes is not None:  # a check that builds its own list has the last word
        scenes = out.scenes
    cex = plain(out.counterexample) if out.counterexample is not None else None
    kind = out.bound_kind or (cex or {}).get("bound_kind")
    if kind in BOUND_KINDS:
        base["bound_kind"] = kind
    return _finish(ctx, CheckResult(
        chk.name, chk.group, "passed" if out.passed else "failed",
        plain(out.worst_error), plain(out.bound), cex, int(out.cases),
        time.perf_counter() - start, out.message, plain(out.details),
        scenes=plain(scenes), artefacts=ctx.take_saved(), **base))


def _finish(ctx: RunContext, result: CheckResult) -> CheckResult:
    if ctx.progress is not None:
        ctx.progress(result)
    return result


def run_checks(impl: object, only: Iterable[str] | None = None,
               name: str | None = None, timeout: float | None = DEFAULT_TIMEOUT,
               ctx: RunContext | None = None) -> list[CheckResult]:
    """Run the selected checks (all by default) on ``impl`` in this process; never prints.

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
    ctx : RunContext, optional
        The run context (artefacts, seeds, progress); default a fresh one.
    """
    subject = impl if isinstance(impl, Subject) else Subject(impl, name)
    ctx = ctx if ctx is not None else context_of(subject)
    return [run_check(c, subject, timeout, ctx) for c in select(only)]
