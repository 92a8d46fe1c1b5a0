"""Checks run in a child process, so that the implementation under test cannot end the verdict.

``optics-checks run`` never imports the implementation itself. A :class:`ChildRunner`
forks one long-lived child (the parent has imported the checks, so a fork costs
milliseconds), which imports the implementation and runs the checks it is sent, one at
a time, with its own run context (render cache, artefact directory, seeds). The parent
owns the verdict, the outputs and the exit status:

* a child that exits (``os._exit(0)``, ``sys.exit`` outside a check's reach, status 3
  or 137), crashes (a signal), or closes its end of the channel ends the running check
  as ``error`` with the reason; the next check runs in a fresh child;
* the timeout is the parent's: past ``timeout`` seconds without an answer the child is
  killed (``SIGKILL``: nothing the implementation blocks or catches stops it) and the
  check is an ``error``;
* the child's standard output goes to the parent's standard error, so that nothing the
  implementation prints lands in the results table.

Campaign workers contain an implementation the same way, one level up (a Dask worker
per task, :mod:`optics_checks.campaign.task`); both load it with
:func:`optics_checks.protocol.load_implementation` and run it with
:func:`optics_checks.registry.run_check`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import multiprocessing
import os
import secrets
import signal
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from .context import RunContext
from .messages import one_line
from .results import CheckResult, jsonable

#: Seconds the child may take to import the implementation when no timeout is given.
LOAD_TIMEOUT = 600.0
#: Seconds a child that closed its channel is given to exit before it is killed.
GRACE = 2.0


class LoadError(Exception):
    """The implementation could not be loaded in the child (one-line message)."""


@dataclasses.dataclass
class ChildInfo:
    """What the child says about the implementation once it is loaded."""

    name: str
    dtype: str
    capabilities: frozenset[str]
    conventions: dict[str, Any]
    is_reference: bool


class RemoteSubject:
    """The parent's view of the implementation in the child: what reports and run records
    read (name, dtype, capabilities, conventions, renders), with ``sample_sphere``
    forwarded to the child."""

    def __init__(self, info: ChildInfo, runner: ChildRunner):
        self.name = info.name
        self.dtype = np.dtype(info.dtype)
        self.capabilities = info.capabilities
        self.conventions = info.conventions
        self.is_reference = info.is_reference
        self.rendered: list[Any] = []
        self._runner = runner

    def exact(self, a: Any) -> np.ndarray:
        from .protocol import round_to

        return round_to(self.dtype, a)

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        return self._runner.call("sample_sphere", u)


def _describe_exit(code: int | None) -> str:
    if code is None:
        return "it closed its result channel"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"it was killed by {name}"
    return f"it exited with status {code}"


def _child_main(conn: Any, spec: str, ctx_kwargs: dict[str, Any], record: bool,
                parent_end: Any = None) -> None:
    """The child: load the implementation, then answer the parent's requests until told
    to stop (or until the implementation ends the process)."""
    if parent_end is not None:  # the fork's copy of the parent's end: held, it would keep
        parent_end.close()      # the channel open after the parent died (no EOF, an orphan)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    with contextlib.suppress(OSError):
        os.dup2(2, 1)  # what the implementation prints stays out of the results table
    from .protocol import ImplementationError, Subject, load_implementation
    from .registry import all_checks, run_check

    try:
        impl = load_implementation(spec)
        if record:
            from .report.run import RecordingSubject

            subject: Subject = RecordingSubject(impl)
        else:
            subject = Subject(impl)
    except (Exception, SystemExit) as exc:  # user code: whatever it raises, one line
        why = str(exc) if isinstance(exc, ImplementationError) else \
            f"{type(exc).__name__}: {exc}"
        conn.send(("load_error", one_line(why)))
        return
    conv = getattr(impl, "conventions", None) or {}
    kind = (type(impl).__module__, type(impl).__qualname__)
    is_reference = kind == ("optics_checks.adapters.reference", "ReferenceAdapter")
    conn.send(("hello", ChildInfo(subject.name, subject.dtype.name,
                                  frozenset(subject.capabilities), jsonable(dict(conv)),
                                  is_reference)))
    ctx = RunContext(**ctx_kwargs)
    by_name = {c.name: c for c in all_checks()}
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg[0] == "run":
            chk = by_name[msg[1]]
            if record:
                subject.current = chk.name  # type: ignore[attr-defined]
            result = run_check(chk, subject, None, ctx)  # the parent holds the timeout
            rendered = []
            if record:
                rendered, subject.rendered = subject.rendered, []  # type: ignore[attr-defined]
            conn.send(("result", result, rendered))
        elif msg[0] == "call":
            try:
                value = getattr(subject, msg[1])(*msg[2])
            except (Exception, SystemExit) as exc:
                conn.send(("raised", f"{type(exc).__name__}: {one_line(exc)}"))
            else:
                conn.send(("value", value))
        else:
            return


@dataclasses.dataclass
class Pending:
    """A check sent to a child: what its result needs if the child cannot give one."""

    name: str
    group: str
    base: dict[str, Any]
    start: float
    result: CheckResult | None = None

    def error(self, message: str) -> CheckResult:
        return CheckResult(self.name, self.group, "error",
                           seconds=time.perf_counter() - self.start,
                           message=one_line(message), **self.base)


class ChildRunner:
    """Runs checks on the implementation ``spec`` in a child process (see the module).

    Parameters
    ----------
    spec : str
        The ``--impl`` string.
    ctx : RunContext
        The parent's context: its artefact directory, seeds and spec go to the child; its
        timeout is enforced here and its progress callback called here.
    record : bool
        Keep every render (for ``--report``): they come back with each result and are
        collected in :attr:`subject` ``.rendered``.
    """

    def __init__(self, spec: str, ctx: RunContext, record: bool = False):
        self.spec, self.ctx, self.record = spec, ctx, record
        self._proc: Any = None
        self._conn: Any = None
        self.subject: RemoteSubject | None = None
        self.children = 0  # how many were started (1 unless some died)

    # -- the child's life ------------------------------------------------------------

    def start(self) -> RemoteSubject:
        """Start a child and wait until it has loaded the implementation.

        Raises
        ------
        LoadError
            When the implementation cannot be loaded (its exception, or the child's end).
        """
        mp = multiprocessing.get_context("fork")
        parent, child = mp.Pipe(duplex=True)
        if self.ctx.artifacts is None:  # one directory for every child, made on first use
            self.ctx.artifacts = Path(tempfile.gettempdir()) / \
                f"optics_checks_artifacts_{secrets.token_hex(4)}"
        kwargs = {"artifacts": self.ctx.artifacts, "seeds": self.ctx.seeds,
                  "spec": self.ctx.spec, "shown_artifacts": self.ctx.shown_artifacts}
        # not a daemon: an implementation may start processes of its own (a render pool);
        # stop() ends the child, and an orphaned one ends at EOF on its channel
        proc = mp.Process(target=_child_main,
                          args=(child, self.spec, kwargs, self.record, parent),
                          name="optics-checks-child", daemon=False)
        proc.start()
        child.close()
        self._proc, self._conn = proc, parent
        self.children += 1
        limit = self.ctx.timeout or LOAD_TIMEOUT
        reply = self._receive(limit)
        if reply is None or reply[0] != "hello":
            why = reply[1] if reply is not None and reply[0] == "load_error" else (
                f"the implementation ended its process while it was imported "
                f"({self._end()})" if reply is None or reply[0] == "dead" else
                f"importing it took more than {limit:g} s")
            self.stop()
            raise LoadError(why)
        info: ChildInfo = reply[1]
        if self.subject is None:
            self.subject = RemoteSubject(info, self)
        return self.subject

    def _receive(self, timeout: float | None) -> tuple | None:
        """The child's next message; ``("dead",)`` if its channel closed, None past
        ``timeout`` seconds."""
        try:
            if not self._conn.poll(timeout):
                return None
            return self._conn.recv()
        except (EOFError, OSError):
            return ("dead",)

    def _end(self) -> str:
        """Reap the child (killing it if it lingers) and say how it ended."""
        proc, self._proc = self._proc, None
        if proc is None:
            return "it was not running"
        proc.join(GRACE)
        if proc.is_alive():
            proc.kill()
            proc.join()
            return _describe_exit(None)
        return _describe_exit(proc.exitcode)

    def stop(self) -> None:
        """End the child (if any) at once."""
        if self._conn is not None:
            with contextlib.suppress(OSError):
                self._conn.close()
            self._conn = None
        if self._proc is not None:
            with contextlib.suppress(OSError, ValueError):
                self._proc.kill()
            self._proc.join()
            self._proc = None

    def __enter__(self) -> ChildRunner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- requests --------------------------------------------------------------------

    def _ensure(self) -> None:
        if self._proc is None:
            self.start()

    def run(self, chk: Any) -> CheckResult:
        """Run one check in the child; whatever becomes of the child, a result."""
        pending = self.submit(chk)
        if pending.result is None:
            pending.result, rendered = self.settle(pending, self._receive(self.ctx.timeout))
            if self.subject is not None:
                self.subject.rendered.extend(rendered)
        if self.ctx.progress is not None:
            self.ctx.progress(pending.result)
        return pending.result

    def submit(self, chk: Any) -> Pending:
        """Send ``chk`` to the child (started if need be) and return at once: its
        :class:`Pending`, with ``result`` already set when it could not be sent."""
        pending = Pending(chk.name, chk.group, chk.result_fields(self.ctx), time.perf_counter())
        try:
            self._ensure()
        except LoadError as exc:
            pending.result = pending.error(
                f"a fresh process could not load the implementation: {exc}")
            return pending
        try:
            self._conn.send(("run", chk.name))
        except OSError:
            pending.result = pending.error(
                f"the implementation's process is gone ({self._end()})")
        return pending

    def settle(self, pending: Pending, reply: tuple | None) -> tuple[CheckResult, list]:
        """The result of the check ``pending`` from the child's ``reply`` (None: it did not
        answer within the timeout, and is killed), and the renders it recorded."""
        if reply is None:
            self.stop()
            return pending.error(
                f"timed out after {self.ctx.timeout:g} s: the implementation did not return; "
                "its process was killed (raise --timeout if it is only slow)"), []
        if reply[0] == "dead":
            self._conn = None
            return pending.error(f"the implementation ended the check's process: "
                                 f"{self._end()}; the run goes on in a fresh one"), []
        _, result, rendered = reply
        return result, rendered

    def call(self, method: str, *args: Any) -> Any:
        """``subject.method(*args)`` in the child (for the report's pictures).

        Raises
        ------
        RuntimeError
            When it raises, times out or ends the child.
        """
        self._ensure()
        self._conn.send(("call", method, args))
        reply = self._receive(self.ctx.timeout)
        if reply is None or reply[0] == "dead":
            self.stop()
            raise RuntimeError(f"{method} did not return (its process was ended)")
        if reply[0] == "raised":
            raise RuntimeError(reply[1])
        return reply[1]


def run_parallel(runners: list[ChildRunner], checks: list[Any], fail_fast: bool = False
                 ) -> list[CheckResult]:
    """Run ``checks`` over the children of ``runners`` (``optics-checks run``: one, or
    ``--jobs`` of them at once), each child one check at a time, as :meth:`ChildRunner.run`
    runs them one by one (the pytest plugin's way): the same
    timeout per check, a fresh child after one that died, progress as each finishes.

    The checks are deterministic functions of their seeds and of what the implementation
    answers, so the results are those of one child; they come back in the order of
    ``checks`` (the renders recorded for a report too, in the first runner's subject).
    With ``fail_fast`` no check is sent after the first that fails or errors, and those
    already running finish.
    """
    from multiprocessing.connection import wait

    results: list[CheckResult | None] = [None] * len(checks)
    rendered: list[list] = [[] for _ in checks]
    todo = list(range(len(checks)))
    free, busy = list(runners), {}  # busy: runner -> (index, pending, deadline)
    stopped = False

    def finish(i: int, result: CheckResult, recorded: list) -> None:
        nonlocal stopped
        results[i], rendered[i] = result, recorded
        stopped = stopped or (fail_fast and not result.ok)
        progress = runners[0].ctx.progress
        if progress is not None:
            progress(result)

    while busy or (todo and not stopped):
        while free and todo and not stopped:
            runner, i = free.pop(0), todo.pop(0)
            pending = runner.submit(checks[i])
            if pending.result is not None:
                finish(i, pending.result, [])
                free.append(runner)
                continue
            limit = runner.ctx.timeout
            busy[runner] = (i, pending, None if limit is None else pending.start + limit)
        if not busy:
            break
        deadlines = [d for _, _, d in busy.values() if d is not None]
        left = max(0.0, min(deadlines) - time.perf_counter()) if deadlines else None
        ready = wait([r._conn for r in busy], left)
        for runner in list(busy):
            i, pending, deadline = busy[runner]
            if runner._conn in ready:
                reply = runner._receive(None)  # ready: an answer, or EOF
            elif deadline is not None and time.perf_counter() >= deadline:
                reply = None
            else:
                continue
            del busy[runner]
            finish(i, *runner.settle(pending, reply))
            free.append(runner)
    subject = runners[0].subject
    if subject is not None:
        for recorded in rendered:
            subject.rendered.extend(recorded)
    return [r for r in results if r is not None]
