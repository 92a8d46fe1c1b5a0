"""One campaign task, run inside a Dask worker: import an implementation, run a group of checks.

The implementation is imported *in the worker*, so whatever it does happens there:

* an exception, a protocol violation, ``MemoryError`` or ``sys.exit`` in a call becomes
  the check's ``error`` status (as in any run); a failure to import it is the task's
  ``error``, and ``sys.exit`` while it is imported the task's ``exit``;
* a hang or a leak is caught by :class:`Watchdog`, a thread that polls the task's wall
  time and the worker's memory growth: past the campaign's ``timeout`` or
  ``memory_limit`` it logs a ``timeout``/``memory`` event to the scheduler and ends the
  worker process (there is no safe way to stop a running Python call in a thread); the
  nanny starts a new worker and the campaign goes on;
* a crash (segfault, ``os._exit``, ``abort``) ends the worker; the client sees
  ``KilledWorker``, runs the task once more on another worker (the first death may be the
  cluster's: a worker killed from outside looks the same) and records ``crash`` only if
  that worker dies too.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.util
import json
import os
import sys
import threading
import time
from typing import Any

from .config import Campaign, CampaignError

#: Scheduler event topic of the watchdog.
EVENT_TOPIC = "optics-checks-campaign"
#: Exit status of a worker ended by the watchdog.
WATCHDOG_EXIT = 70
#: Watchdog polling period, seconds.
POLL = 0.05


def build_tasks(c: Campaign) -> list[dict[str, Any]]:
    """Tasks of a campaign, in a fixed order: implementation × primary group (× seed set).

    A check runs once per implementation (in its primary group); a group holding a
    statistical check runs once per seed set when the campaign gives ``seeds``.
    """
    from ..registry import select

    checks = select(c.only)
    groups: dict[str, list[Any]] = {}
    for chk in checks:
        groups.setdefault(chk.group, []).append(chk)
    _validate_seeds(c)
    tasks = []
    for impl in c.implementations:
        for group, members in groups.items():
            statistical = any(m.statistical_tests for m in members)
            seed_sets = list(enumerate(c.seeds)) if c.seeds and statistical else [(None, None)]
            for k, seeds in seed_sets:
                task = {"implementation": {"name": impl.name, "impl": impl.impl,
                                           "file": impl.file, "object": impl.object},
                        "spec": impl.describe(), "group": group,
                        "checks": [m.name for m in members], "seed_set": k,
                        "seeds": list(seeds) if seeds else None,
                        "timeout": c.timeout, "memory_limit": c.memory_limit}
                key = json.dumps([task["implementation"], group, task["checks"], k, task["seeds"]],
                                 sort_keys=True)
                task["id"] = hashlib.sha256(key.encode()).hexdigest()[:16]
                tasks.append(task)
    return tasks


def _validate_seeds(c: Campaign) -> None:
    """Every seed set of the campaign usable by the statistical checks (the registry's
    rule, as for ``run --seeds``), before anything is created."""
    from ..context import SeedError
    from ..registry import validate_seeds

    for k, s in enumerate(c.seeds or ()):
        try:
            validate_seeds(s)
        except SeedError as exc:
            raise CampaignError(f"{c.path}: campaign.seeds[{k}]: {exc}") from None


def load(spec: dict[str, Any]) -> object:
    """The implementation of a task: ``module:object`` or an adapter file (+ object)."""
    from ..protocol import ImplementationError, load_implementation

    if spec.get("impl"):
        return load_implementation(spec["impl"])
    path = spec["file"]
    modname = "optics_campaign_" + hashlib.sha256(path.encode()).hexdigest()[:12]
    try:
        module_spec = importlib.util.spec_from_file_location(modname, path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[modname] = module
        module_spec.loader.exec_module(module)
    except Exception as exc:
        raise ImplementationError(f"importing {path!r} raised {type(exc).__name__}: "
                                  f"{exc}") from None
    obj: Any = module
    if spec.get("object"):
        if not hasattr(module, spec["object"]):
            raise ImplementationError(f"{path!r} has no attribute {spec['object']!r}")
        obj = getattr(module, spec["object"])
        if isinstance(obj, type):
            try:
                obj = obj()
            except Exception as exc:
                raise ImplementationError(f"instantiating {spec['object']!r} raised "
                                          f"{type(exc).__name__}: {exc}") from None
    return obj


class Watchdog(threading.Thread):
    """Ends this worker when the task runs past ``timeout`` or grows memory past ``limit``.

    Before ending it, it logs ``{"task", "run", "status", "message"}`` under
    :data:`EVENT_TOPIC` through the worker's client (a synchronous call, so the scheduler
    has the event before the worker is gone).
    """

    def __init__(self, task: dict[str, Any], run: str, client: Any, attempt: int = 0):
        super().__init__(daemon=True, name=f"optics-watchdog-{task['id']}")
        import psutil

        self.task, self.run_id, self.client, self.attempt = task, run, client, attempt
        self.proc = psutil.Process()
        self.base = self.proc.memory_info().rss
        self.start_time = time.monotonic()
        self.stop_event = threading.Event()
        self.peak = 0

    def run(self) -> None:
        timeout, limit = self.task["timeout"], self.task["memory_limit"]
        while not self.stop_event.wait(POLL):
            elapsed = time.monotonic() - self.start_time
            grown = self.proc.memory_info().rss - self.base
            self.peak = max(self.peak, grown)
            if elapsed > timeout:
                self._end("timeout", f"still running after {timeout:g} s (campaign timeout; "
                                     f"memory grown by {grown / 2**20:.0f} MiB)")
            elif grown > limit:
                self._end("memory", f"worker memory grew by {grown / 2**20:.0f} MiB, over the "
                                    f"campaign memory_limit of {limit / 2**20:.0f} MiB")

    def _end(self, status: str, message: str) -> None:
        with contextlib.suppress(Exception):
            self.client.log_event(EVENT_TOPIC, {"task": self.task["id"], "run": self.run_id,
                                                "attempt": self.attempt, "status": status,
                                                "message": message})
        os._exit(WATCHDOG_EXIT)


def run_task(task: dict[str, Any], run: str = "", watchdog: bool = True, attempt: int = 0
             ) -> dict[str, Any]:
    """Run one task; return its row for ``results.jsonl`` (see :mod:`.runner`).

    Parameters
    ----------
    task : dict
        From :func:`build_tasks`.
    run : str
        Identifier of this campaign run (tags the watchdog's events).
    attempt : int
        How many times the task was resubmitted after losing its worker to another task.
    watchdog : bool
        Guard the task with :class:`Watchdog` (needs a Dask worker); False runs it
        unguarded in this process (the single-process baseline of the benchmark).
    """
    from ..context import RunContext
    from ..protocol import ImplementationError, Subject
    from ..registry import all_checks, run_check
    from ..results import run_record

    by_name = {c.name: c for c in all_checks()}  # this package's imports: not the task's time
    dog = None
    if watchdog:
        from distributed import get_client, get_worker

        client = get_client()
        # "started": if this worker dies now, it died under this task (one thread per worker)
        client.log_event(EVENT_TOPIC, {"task": task["id"], "run": run, "attempt": attempt,
                                       "status": "started", "message": "",
                                       "worker": get_worker().address})
        dog = Watchdog(task, run, client, attempt)
        dog.start()
    start = time.perf_counter()
    row: dict[str, Any] = {"task": task["id"], "implementation": task["implementation"]["name"],
                           "spec": task["spec"], "group": task["group"],
                           "seed_set": task["seed_set"], "seeds": task["seeds"],
                           "checks": task["checks"]}
    try:
        subject = Subject(load(task["implementation"]), task["implementation"]["name"])
        # the seed set travels in the run context; no per-check limit: the watchdog holds
        # the whole task to the campaign's timeout
        ctx = RunContext(seeds=task["seeds"] or None, spec=task["spec"])
        results = [run_check(by_name[n], subject, None, ctx) for n in task["checks"]]
        record = run_record(subject, results, time.perf_counter() - start, spec=task["spec"],
                            command=["optics-checks", "run", "--impl", task["spec"], "--only",
                                     ",".join(task["checks"])])
        row.update(status="done", message="", record=record)
    except ImplementationError as exc:
        row.update(status="error", message=f"cannot load the implementation: {exc}")
    except SystemExit as exc:
        row.update(status="exit", message=f"the implementation called sys.exit({exc.code!r})")
    except Exception as exc:  # outside any check: loading, seeding
        row.update(status="error", message=f"{type(exc).__name__}: {exc}")
    finally:
        if dog is not None:
            dog.stop_event.set()
    row["seconds"] = time.perf_counter() - start
    if dog is not None:  # peak growth of the worker's memory: to choose memory_limit
        row["memory_growth_mib"] = round(dog.peak / 2**20, 1)
    return row
