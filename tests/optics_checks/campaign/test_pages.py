"""The campaign grid from rows alone: one cell per seed set, failures never merged."""

from __future__ import annotations

from pathlib import Path

from optics_checks.campaign.config import Campaign, ImplSpec
from optics_checks.campaign.pages import grid_page, implementation_page
from optics_checks.campaign.runner import summarise, summary_csv


def _row(seed_set, status, checks=("sampling_chi2", "sampling_moments"), failed=0):
    row = {"task": f"t{seed_set}", "implementation": "alice", "spec": "alice:Adapter",
           "group": "sampling", "seed_set": seed_set, "seeds": [[1, 2, 3, 4], [5, 6, 7, 8]][
               seed_set], "checks": list(checks), "status": status, "message": "",
           "seconds": 1.0}
    if status == "done":
        results = [{"name": n, "group": "sampling", "groups": ["sampling"],
                    "status": "failed" if k < failed else "passed", "worst_error": 1.0,
                    "bound": 2.0, "bound_kind": "statistical", "counterexample": None,
                    "cases": 1, "seconds": 0.1, "message": "m", "details": None}
                   for k, n in enumerate(checks)]
        row["record"] = {"dtype": "float64", "capabilities": [], "conventions": {},
                         "versions": {}, "started": "", "results": results}
    return row


CAMPAIGN = Campaign("c", (ImplSpec("alice", impl="alice:Adapter"),), None,
                    ((1, 2, 3, 4), (5, 6, 7, 8)), 10.0, 2**30, Path("c.toml"))


def test_a_crashed_seed_set_does_not_hide_the_one_that_passed():
    rows = [_row(0, "done"), _row(1, "crash")]
    summary = summarise(CAMPAIGN, rows)
    assert [(e["seed_set"], e["passed"], e["crash"]) for e in summary] == [(0, 2, 0), (1, 0, 2)]
    assert summary_csv(summary).splitlines()[1:] == [
        "alice,sampling,0,2,0,0,0,0,0,0,0,0", "alice,sampling,1,0,0,0,0,0,2,0,0,0"]
    grid = grid_page(CAMPAIGN, summary)
    assert 'data-seed-set="0" data-status="passed"' in grid
    assert 'data-seed-set="1" data-status="error"' in grid and ">crash<" in grid
    page = implementation_page(CAMPAIGN.implementations[0], rows)
    assert "sampling_chi2 [seeds [1, 2, 3, 4]]" in page
    assert "crash: " in page
    # each failure says how to rerun it alone, with its seed set
    assert ("reproduce: <code>optics-checks run --impl alice:Adapter --only sampling_chi2 "
            "--seeds 5,6,7,8</code>") in page


def test_a_failed_seed_set_beside_a_passing_one():
    summary = summarise(CAMPAIGN, [_row(0, "done", failed=1), _row(1, "done")])
    grid = grid_page(CAMPAIGN, summary)
    assert 'data-seed-set="0" data-status="failed"' in grid
    assert 'data-seed-set="1" data-status="passed"' in grid
