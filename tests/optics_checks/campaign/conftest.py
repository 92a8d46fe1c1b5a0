"""A campaign over well-behaved and badly-behaved implementations, and Dask processes."""

from __future__ import annotations

import contextlib
import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

# Looked up, not imported: importing Dask's distributed costs ~0.7 CPU-s in every process that
# collects this directory (each xdist worker of the quick loop, whose tests here need none of
# it); the tests that use it import it themselves.
if importlib.util.find_spec("distributed") is None:
    pytest.skip("campaigns need pip install 'reference-tracer[campaign]'", allow_module_level=True)

HERE = Path(__file__).resolve().parent

#: Two fast groups: the Schlick control fails ``energy``; the bad adapters misbehave in
#: reflect (crash, hang, leak) or fresnel (sys.exit), so each has one group that completes.
CAMPAIGN = """
[campaign]
name = "test campaign"
only = ["reflection", "energy"]
timeout = 20
memory_limit = "300 MiB"

[[implementation]]
name = "reference"
impl = "reference"

[[implementation]]
name = "schlick (negative control)"
impl = "optics_checks.controls:SchlickFresnel"

[[adapters]]
directory = "{adapters}"
object = "Adapter"
"""

#: The same campaign without the badly-behaved adapters.
GOOD_ONLY = CAMPAIGN[: CAMPAIGN.index("[[adapters]]")]


@pytest.fixture(scope="session")
def campaign_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("campaign")
    shutil.copytree(HERE / "adapters", d / "adapters")
    (d / "c.toml").write_text(CAMPAIGN.format(adapters="adapters"), encoding="utf-8")
    (d / "good.toml").write_text(GOOD_ONLY, encoding="utf-8")
    return d / "c.toml"


@pytest.fixture(scope="session")
def local_run(campaign_file, tmp_path_factory):
    """The campaign on a 2-worker LocalCluster."""
    from optics_checks.campaign.config import load_campaign
    from optics_checks.campaign.runner import run_campaign

    out = tmp_path_factory.mktemp("local")
    summary = run_campaign(load_campaign(campaign_file), out, workers=2, log=lambda s: None)
    return out, summary


def _wait_for(path: Path, procs: list, seconds: float = 60.0) -> None:
    end = time.monotonic() + seconds
    while not path.exists():
        if any(p.poll() is not None for p in procs):
            raise RuntimeError("a dask process exited early")
        if time.monotonic() > end:
            raise TimeoutError(f"{path} did not appear")
        time.sleep(0.2)


@contextlib.contextmanager
def dask_cluster(d: Path, workers: int = 2) -> Iterator[tuple[str, list]]:
    """A real ``dask scheduler`` and ``workers`` ``dask worker`` processes on 127.0.0.1
    (TCP), each in its own session: ``(address, [scheduler, worker, ...] Popen objects)``."""
    exe = Path(sys.executable).with_name("dask")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "dask"]
    env = {**os.environ,
           # as the campaign docs ask of a cluster: no retries of a task that killed a
           # worker, and no task queued on a worker behind another
           "DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0",
           "DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION": "1.0"}
    sched_file = d / "scheduler.json"
    procs, logs = [], []
    try:
        logs.append(open(d / "scheduler.log", "w"))
        procs.append(subprocess.Popen(
            [*cmd, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(sched_file)], env=env, stdout=subprocess.DEVNULL,
            stderr=logs[-1], start_new_session=True))
        _wait_for(sched_file, procs)
        for k in range(workers):
            logs.append(open(d / f"worker{k}.log", "w"))
            procs.append(subprocess.Popen(
                [*cmd, "worker", "--scheduler-file", str(sched_file), "--nthreads", "1",
                 "--nworkers", "1", "--host", "127.0.0.1", "--no-dashboard",
                 "--memory-limit", "3GiB"], env=env, stdout=subprocess.DEVNULL,
                stderr=logs[-1], start_new_session=True))
        import json

        from distributed import Client

        address = json.loads(sched_file.read_text())["address"]
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(workers, timeout=90)
        yield address, procs
    finally:
        for p in reversed(procs):  # only the processes this fixture started
            if p.poll() is None:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        for f in logs:
            f.close()


@pytest.fixture
def external_cluster(tmp_path_factory):
    """A real ``dask scheduler`` and two ``dask worker`` processes, for one test: idle, the
    five processes still burn ~0.12 CPU cores (heartbeats, system monitors; measured 4.75
    CPU-s in 40 s), so a session-wide one cost ~165 CPU-s of a 26-minute run (docs/test-time.md)."""
    with dask_cluster(tmp_path_factory.mktemp("dask")) as (address, _):
        yield address
