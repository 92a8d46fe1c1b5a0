"""Campaigns on real Dask: a LocalCluster of 2 processes, 1 process, and an external cluster."""

from __future__ import annotations

import csv
import io
import json
from html.parser import HTMLParser

import pytest

from optics_checks.campaign.config import load_campaign
from optics_checks.campaign.runner import read_results, run_campaign

pytestmark = pytest.mark.slow


def _expected() -> dict:
    """(implementation, group) -> the non-zero columns of summary.csv, from the registry."""
    from optics_checks.registry import select

    n: dict[str, int] = {}
    for c in select(["reflection", "energy"]):
        n[c.group] = n.get(c.group, 0) + 1
    ok = {g: {"passed": k} for g, k in n.items()}
    out = {}
    for impl in ("reference", "schlick (negative control)", "crashing", "exiting", "hanging",
                 "leaking"):
        out.update({(impl, g): dict(v) for g, v in ok.items()})
    # Schlick fails every exact-Fresnel check of the energy group (its caught_by)
    from optics_checks.controls import SchlickFresnel

    caught = len(SchlickFresnel.caught_by & {c.name for c in select(["energy"])
                                              if c.group == "energy"})
    out[("schlick (negative control)", "energy")] = {"failed": caught, "passed": n["energy"]
                                                     - caught}
    out = {k: {c: v for c, v in d.items() if v} for k, d in out.items()}
    out[("crashing", "reflection")] = {"crash": n["reflection"]}  # aborts in reflect
    out[("hanging", "reflection")] = {"timeout": n["reflection"]}  # loops in reflect
    out[("leaking", "reflection")] = {"memory": n["reflection"]}  # leaks in reflect
    out.update({("exiting", g): {"exit": k} for g, k in n.items()})  # sys.exit at import
    return out


EXPECTED = _expected()


def _table(out):
    rows = list(csv.DictReader(io.StringIO((out / "summary.csv").read_text())))
    return {(r["implementation"], r["group"]): {k: int(v) for k, v in r.items()
                                                if k not in ("implementation", "group",
                                                             "seed_set")
                                                and int(v)} for r in rows}


def test_local_cluster_records_crash_hang_exit_and_leak_and_loses_nothing(local_run):
    out, _ = local_run
    assert _table(out) == EXPECTED
    rows = read_results(out / "results.jsonl")
    assert len(rows) == len(EXPECTED)  # one row per task, none lost
    by = {(r["implementation"], r["group"]): r for r in rows.values()}
    assert "crashed its worker" in by[("crashing", "reflection")]["message"]
    assert "after 20 s" in by[("hanging", "reflection")]["message"]
    assert "memory_limit" in by[("leaking", "reflection")]["message"]
    assert "sys.exit(3)" in by[("exiting", "energy")]["message"]
    assert "sys.exit(3)" in by[("exiting", "reflection")]["message"]
    record = by[("schlick (negative control)", "energy")]["record"]
    assert record["schema_version"] == 1 and record["counts"]["failed"] >= 3


def test_external_cluster_gives_the_same_summary(local_run, campaign_file, external_cluster,
                                                 tmp_path, monkeypatch):
    # the cluster named the way a CI job would: DASK_SCHEDULER_ADDRESS, no --scheduler
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", external_cluster)
    logs = []
    summary = run_campaign(load_campaign(campaign_file), tmp_path, log=logs.append)
    assert f"at {external_cluster}" in logs[1]
    assert (tmp_path / "summary.csv").read_text() == (local_run[0] / "summary.csv").read_text()
    assert summary == local_run[1]


def test_one_worker_gives_the_same_summary_rows(local_run, campaign_file, tmp_path):
    run_campaign(load_campaign(campaign_file.with_name("good.toml")), tmp_path, workers=1,
                 log=lambda s: None)
    one = _table(tmp_path)
    assert one == {k: v for k, v in _table(local_run[0]).items()
                   if k[0] in ("reference", "schlick (negative control)")}


def test_rerun_skips_finished_tasks_and_redoes_a_torn_line(local_run, campaign_file, tmp_path):
    out, _ = local_run
    logs = []
    # every task is done: no cluster is needed (an unreachable address proves it)
    run_campaign(load_campaign(campaign_file), out, scheduler="tcp://127.0.0.1:9",
                 log=logs.append)
    assert logs == [f"campaign test campaign: {len(EXPECTED)} tasks, {len(EXPECTED)} already done"]
    lines = (out / "results.jsonl").read_text().splitlines()
    torn = tmp_path / "results.jsonl"
    keep = [ln for ln in lines if json.loads(ln)["implementation"] != "crashing"]
    torn.write_text("\n".join(keep) + "\n" + lines[0][: len(lines[0]) // 2])
    assert len(read_results(torn)) == len(keep)


def test_grid_links_every_implementation_page(local_run):
    out, _ = local_run

    class Links(HTMLParser):
        def __init__(self):
            super().__init__()
            self.links, self.cells = [], []

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "a":
                self.links.append(a["href"])
            if tag == "td" and "data-status" in a:
                self.cells.append(a["data-status"])

    p = Links()
    p.feed((out / "index.html").read_text())
    pages = [h for h in p.links if h.startswith("impl/")]
    assert len(pages) == 6 and all((out / h).is_file() for h in pages)
    bad = sum(1 for v in EXPECTED.values() if set(v) & {"crash", "timeout", "memory", "exit"})
    assert p.cells.count("error") == bad and p.cells.count("failed") == 1
    assert p.cells.count("passed") == len(EXPECTED) - bad - 1
    crash = (out / "impl" / "crashing.html").read_text()
    assert 'data-check="reflection_angle" data-status="error"' in crash
