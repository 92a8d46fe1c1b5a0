"""Running a campaign on Dask distributed and writing its outputs.

* :func:`connect`: ``Client(address)`` when ``--scheduler`` or ``DASK_SCHEDULER_ADDRESS``
  (Dask's ``scheduler-address`` setting) names a cluster, else a ``LocalCluster`` of
  worker *processes* (one thread each: the checks are Python-bound, and the seed sets are
  set per process).
* :func:`run_campaign`: tasks not already in ``DIR/results.jsonl`` are submitted; each
  outcome is appended to it as soon as it arrives (a rerun skips finished tasks, but runs
  ``lost`` ones and those whose status ``retry`` names), then ``DIR/summary.csv``,
  ``DIR/index.html`` and ``DIR/impl/<name>.html`` are written. A task whose worker dies
  under it runs once more elsewhere before it is the implementation's ``crash``; Ctrl-C
  closes everything within about a second.

The summary holds no timings and no worker names, so the same campaign with the same
seeds gives the same ``summary.csv`` on one worker, on two, or on an external cluster.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import signal
import uuid
from collections import Counter
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from ..report.atomic import write_atomic
from . import DASK_MISSING
from .config import Campaign, CampaignError
from .task import EVENT_TOPIC, build_tasks, run_task

#: Task outcomes, in summary order; ``done`` tasks contribute their checks' statuses.
#: ``lost``: the task's workers were killed or went away (not the implementation's
#: doing); a resume runs it again.
TASK_FAILURES = ("timeout", "crash", "memory", "exit", "lost")
#: Columns of ``summary.csv`` after implementation and group (counts of checks).
COUNT_COLUMNS = ("passed", "failed", "skipped", "error", *TASK_FAILURES)
#: Resubmissions of a task that lost its worker before it started (to another task's crash).
MAX_REQUEUE = 3
#: Workers a task may see die under it before it is recorded as the implementation's
#: ``crash``: the first death may be the cluster's (a killed or lost worker), so the task
#: runs once more, elsewhere.
CRASH_ATTEMPTS = 2
#: Environment of LocalCluster workers: one BLAS/OpenMP thread (one task per worker), and
#: glibc's own malloc trimming.
WORKER_ENVIRON = {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1}
#: Memory a worker process needs besides a task's growth (Python, numpy, scipy, Dask).
WORKER_BASE_MEMORY = 2 * 2**30


class DaskMissing(RuntimeError):
    """Dask distributed is not installed."""


def connect(scheduler: str | None, workers: int | None, campaign: Campaign):
    """``(client, cluster)``: a client of ``scheduler`` (or Dask's ``scheduler-address``),
    else of a new LocalCluster with ``workers`` processes (cluster is None when external)."""
    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError:
        raise DaskMissing(DASK_MISSING) from None
    # the variable is read here too: Dask reads its environment once, when it is imported
    address = (scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
               or dask.config.get("scheduler-address", None))
    if address:
        return Client(address, timeout="30s"), None
    import logging

    # A worker that died on a task is not retried elsewhere: the task was the cause (and one
    # that never started there is resubmitted by the client). Saturation 1: a worker holds
    # only the task it runs, so a crash loses nothing else.
    # Dask's nanny also sets MALLOC_TRIM_THRESHOLD_ in workers, which makes glibc hand every
    # large numpy temporary back to the system and fault it in again: measured here, the
    # render and sampling checks ran up to 2x slower in a worker than in a plain process.
    with dask.config.set({"distributed.scheduler.allowed-failures": 0,
                          "distributed.scheduler.worker-saturation": 1.0,
                          "distributed.nanny.pre-spawn-environ": WORKER_ENVIRON}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               memory_limit=campaign.memory_limit + WORKER_BASE_MEMORY,
                               host="127.0.0.1", dashboard_address=":0",  # any free port
                               silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


#: Largest ``results.jsonl`` resumed from (a row is about 1 kB).
MAX_RESULTS_BYTES = 256 << 20


def read_results(path: Path) -> dict[str, dict[str, Any]]:
    """Rows of ``results.jsonl`` by task id; a torn last line (a run killed mid-write) is
    ignored, so its task runs again."""
    rows: dict[str, dict[str, Any]] = {}
    if not path.exists():
        return rows
    import safe_io

    text = safe_io.read_text(path, str(path), max_bytes=MAX_RESULTS_BYTES, error=CampaignError)
    for line in text.splitlines():
        try:
            row = safe_io.parse_json(line, "results.jsonl")
        except safe_io.ReadError:
            continue
        if isinstance(row, dict) and "task" in row:
            rows[row["task"]] = row
    return rows


def _append(path: Path, row: dict[str, Any]) -> None:
    with open(path, "a", encoding="utf-8") as f:
        f.write(json.dumps(row, ensure_ascii=False) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _lost(task: dict[str, Any], status: str, message: str) -> dict[str, Any]:
    """The row of a task that did not return."""
    return {"task": task["id"], "implementation": task["implementation"]["name"],
            "spec": task["spec"], "group": task["group"], "seed_set": task["seed_set"],
            "seeds": task["seeds"], "checks": task["checks"], "status": status,
            "message": message, "seconds": None}


def _events(client, run: str, task: str, attempt: int) -> dict[str, dict[str, Any]]:
    """The task's and the watchdog's events of one attempt of a task: status -> event."""
    out = {}
    for _, msg in client.get_events(EVENT_TOPIC):
        if (isinstance(msg, dict) and msg.get("run") == run and msg.get("task") == task
                and msg.get("attempt") == attempt):
            out[msg["status"]] = msg
    return out


def run_campaign(campaign: Campaign, out: Path, scheduler: str | None = None,
                 workers: int | None = None, log: Callable[[str], None] = print,
                 retry: Iterable[str] = ()) -> list[dict[str, Any]]:
    """Run (or resume) a campaign into ``out``; return the summary rows.

    Tasks already in ``out/results.jsonl`` are skipped, except those recorded ``lost``
    (not a verdict on the implementation) and those whose status is in ``retry`` (e.g.
    ``("crash", "timeout")``), which run again; their new row supersedes the old one.
    Ctrl-C (``KeyboardInterrupt``) cancels what is left, closes the client and the
    cluster within about a second, and is raised again; the rows already written stay.
    """
    tasks = build_tasks(campaign)  # validates the seed sets: nothing is created on an error
    retry = frozenset(retry) | {"lost"}
    out.mkdir(parents=True, exist_ok=True)
    results_path = out / "results.jsonl"
    done = read_results(results_path)
    again = [t for t in tasks if t["id"] in done and done[t["id"]]["status"] in retry]
    todo = [t for t in tasks if t["id"] not in done] + again
    head = f"campaign {campaign.name}: {len(tasks)} tasks, {len(tasks) - len(todo)} already done"
    if again:
        by = Counter(done[t["id"]]["status"] for t in again)
        head += ", " + ", ".join(f"{n} {s}" for s, n in sorted(by.items())) + " to run again"
    log(head)
    if todo:
        client, cluster = connect(scheduler, workers, campaign)
        interrupted = False
        finished: dict[str, dict[str, Any]] = {}
        live: dict[Any, tuple[dict[str, Any], int]] = {}  # future -> (task, attempt)
        try:
            log(f"dask: {len(client.scheduler_info()['workers'])} workers at "
                f"{client.scheduler.address}")
            _submit(client, todo, results_path, log, finished, live)
            done.update(finished)
        except KeyboardInterrupt:
            interrupted = True
            log(f"interrupted: {len(todo) - len(finished)} of {len(todo)} tasks not done; "
                f"the same command resumes")
            raise
        finally:
            _close(client, cluster, list(live) if interrupted else None)
    rows = [done[t["id"]] for t in tasks]
    summary = summarise(campaign, rows)
    write_outputs(campaign, out, rows, summary)
    return summary


def _close(client, cluster, cancel: list | None) -> None:
    """Close the client and the LocalCluster. After Ctrl-C (``cancel``: the futures still
    pending), within about a second: the scheduler drops those tasks, and the LocalCluster's
    worker processes, busy in Python calls, are killed rather than waited for."""
    if cancel is None:
        client.close()
        if cluster is not None:
            cluster.close()
        return
    with contextlib.suppress(Exception):
        client.cancel(cancel, force=True)
    with contextlib.suppress(Exception):
        client.close(timeout=1)
    if cluster is not None:  # the worker processes this command started, and only those
        for nanny in list(cluster.workers.values()):
            with contextlib.suppress(Exception):
                os.kill(nanny.process.process.pid, signal.SIGKILL)
        with contextlib.suppress(Exception):
            cluster.close(timeout=1)


def _workers_but(client, avoid: str | None) -> dict[str, Any]:
    """``submit`` keywords that prefer any worker other than ``avoid``."""
    if not avoid:
        return {}
    others = [w for w in client.scheduler_info()["workers"] if w != avoid]
    return {"workers": others, "allow_other_workers": True} if others else {}


def _submit(client, todo: list[dict[str, Any]], results_path: Path,
            log: Callable[[str], None], finished: dict[str, dict[str, Any]],
            futures: dict[Any, tuple[dict[str, Any], int]]) -> None:
    """Run ``todo``; a task whose worker died under it runs once more on another worker
    (:data:`CRASH_ATTEMPTS`), and is the implementation's ``crash`` only if it dies
    again; one lost before it started is resubmitted (:data:`MAX_REQUEUE`), then ``lost``."""
    from distributed import KilledWorker, as_completed

    run = uuid.uuid4().hex

    def submit(t: dict[str, Any], attempt: int, avoid: str | None = None):
        return client.submit(run_task, t, run, True, attempt, pure=False,
                             key=f"optics-{t['id']}-{run[:8]}-{attempt}",
                             **_workers_but(client, avoid))

    futures.update({submit(t, 0): (t, 0) for t in todo})
    died: dict[str, list[str]] = {}  # task id -> workers that died while running it
    requeued: Counter[str] = Counter()  # task id -> losses before it started
    pending = as_completed(list(futures))
    for fut in pending:
        t, attempt = futures.pop(fut)
        try:
            row = fut.result()
        except KilledWorker:
            ev = _events(client, run, t["id"], attempt)
            ended = [s for s in ("timeout", "memory") if s in ev]
            if ended:
                row = _lost(t, ended[0], ev[ended[0]]["message"])
            else:
                if "started" in ev:
                    died.setdefault(t["id"], []).append(ev["started"].get("worker") or "?")
                else:
                    requeued[t["id"]] += 1
                deaths = died.get(t["id"], [])
                if len(deaths) < CRASH_ATTEMPTS and requeued[t["id"]] <= MAX_REQUEUE:
                    if "started" in ev:
                        log(f"  {t['implementation']['name']:<28} {t['group']:<10} lost its "
                            f"worker {deaths[-1]} mid-task; running it once more elsewhere")
                    nxt = submit(t, attempt + 1, deaths[-1] if deaths else None)
                    futures[nxt] = (t, attempt + 1)
                    pending.add(nxt)
                    fut.release()
                    continue
                if len(deaths) >= CRASH_ATTEMPTS:
                    row = _lost(t, "crash", f"the implementation crashed its worker process "
                                            f"on {len(deaths)} workers in turn (segfault, abort "
                                            f"or os._exit); the nanny restarted them")
                else:
                    row = _lost(t, "lost", f"lost with its worker {requeued[t['id']]} times "
                                           f"before it started (workers killed or gone: not "
                                           f"the implementation's doing); a resume runs it")
        except Exception as exc:  # the task function itself raised: a bug of this package
            row = _lost(t, "error", f"{type(exc).__name__}: {exc}")
        if died.get(t["id"]) and row["status"] != "crash":
            row["lost_workers"] = died[t["id"]]  # killed under it once, then done elsewhere
        fut.release()
        _append(results_path, row)
        finished[t["id"]] = row
        seeds = "" if row["seed_set"] is None else f"seeds #{row['seed_set']} "
        log(f"  {row['implementation']:<28} {row['group']:<10} {seeds}{row['status']}")


def summarise(campaign: Campaign, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``implementation × group × seed set`` counts of checks by status (a timed-out task
    counts each of its checks as ``timeout``, and so on), in campaign order. ``seed_set``
    is the index of the campaign's seed set, or ``""`` for a task without one."""
    table: dict[tuple[str, str, Any], dict[str, Any]] = {}
    for row in rows:
        seed_set = "" if row.get("seed_set") is None else row["seed_set"]
        key = (row["implementation"], row["group"], seed_set)
        entry = table.setdefault(key, {"implementation": key[0], "group": key[1],
                                       "seed_set": seed_set, **{c: 0 for c in COUNT_COLUMNS}})
        if row["status"] == "done":
            for r in row["record"]["results"]:
                entry[r["status"]] += 1
        else:
            col = row["status"] if row["status"] in TASK_FAILURES else "error"
            entry[col] += len(row["checks"])
    return list(table.values())


def summary_csv(summary: list[dict[str, Any]]) -> str:
    """The text of ``summary.csv``."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["implementation", "group", "seed_set", *COUNT_COLUMNS],
                       lineterminator="\n")
    w.writeheader()
    w.writerows(summary)
    return buf.getvalue()


def write_outputs(campaign: Campaign, out: Path, rows: list[dict[str, Any]],
                  summary: list[dict[str, Any]]) -> None:
    """``summary.csv``, the grid ``index.html`` and one page per implementation."""
    from .pages import grid_page, implementation_page, slug

    write_atomic(out / "summary.csv", summary_csv(summary))
    (out / "impl").mkdir(exist_ok=True)
    for impl in campaign.implementations:
        mine = [r for r in rows if r["implementation"] == impl.name]
        write_atomic(out / "impl" / f"{slug(impl.name)}.html", implementation_page(impl, mine))
    write_atomic(out / "index.html", grid_page(campaign, summary))
