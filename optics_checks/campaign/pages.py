"""The HTML of a campaign: the grid (implementations × groups) and a page per implementation.

An implementation's page is the run report's page (:func:`optics_checks.report.html.render_page`)
over all its tasks; checks of a task that timed out, crashed, ran out of memory or exited
appear with status ``error`` and the task's outcome as message.
"""

from __future__ import annotations

import html
import shlex
from typing import Any

from ..report.html import CSS, render_page
from ..results import SCHEMA, SCHEMA_VERSION, STATUSES
from .config import Campaign, ImplSpec
from .runner import COUNT_COLUMNS, TASK_FAILURES


def slug(name: str) -> str:
    """A file name for an implementation's page."""
    s = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
    return s or "_"


def reproduce(impl: ImplSpec, check: str, seeds: list[int] | None) -> str:
    """The command that reruns one check of a task (with the task's seed set)."""
    cmd = ["optics-checks", "run", "--impl", impl.describe(), "--only", check]
    if seeds:
        cmd += ["--seeds", ",".join(map(str, seeds))]
    return shlex.join(cmd)


def implementation_page(impl: ImplSpec, rows: list[dict[str, Any]]) -> str:
    """The report page of one implementation over its campaign tasks."""
    results, base = [], None
    for row in rows:
        suffix = "" if row["seed_set"] is None else f" [seeds {row['seeds']}]"
        if row["status"] == "done":
            base = base or row["record"]
            for r in row["record"]["results"]:
                results.append({"reproduce": reproduce(impl, r["name"], row["seeds"]), **r,
                                "name": r["name"] + suffix})
        else:
            for name in row["checks"]:
                results.append({"name": name + suffix, "group": row["group"],
                                "groups": [row["group"]], "status": "error",
                                "worst_error": None, "bound": None, "bound_kind": "forward",
                                "counterexample": None, "cases": 0, "seconds": 0.0,
                                "message": f"{row['status']}: {row['message']}",
                                "details": None,
                                "reproduce": reproduce(impl, name, row["seeds"])})
    counts = {s: sum(r["status"] == s for r in results) for s in STATUSES}
    record = {"schema": SCHEMA, "schema_version": SCHEMA_VERSION, "implementation": impl.name,
              "spec": impl.describe(), "dtype": base["dtype"] if base else "unknown",
              "capabilities": base["capabilities"] if base else [],
              "conventions": base["conventions"] if base else {},
              "versions": base["versions"] if base else {},
              "command": ["optics-checks", "run", "--impl", impl.describe()],
              "started": base["started"] if base else "",
              "seconds": sum(r["seconds"] or 0.0 for r in rows), "counts": counts,
              "ok": counts["failed"] == 0 and counts["error"] == 0, "results": results}
    return render_page(record, {}, [], [])


def _cell(entry: dict[str, Any]) -> tuple[str, str]:
    """(css class, text) of a grid cell."""
    for col in TASK_FAILURES:
        if entry[col]:
            return "error", col
    if entry["error"]:
        return "error", f"{entry['error']} error"
    if entry["failed"]:
        return "failed", f"{entry['failed']} failed"
    total = entry["passed"] + entry["skipped"]
    if entry["passed"] == 0:
        return "skipped", "skipped"
    return "passed", f"{entry['passed']}/{total}"


def _column_head(campaign: Campaign, group: str, seed_set: Any) -> str:
    if seed_set == "":
        return f"<th>{html.escape(group)}</th>"
    seeds = campaign.seeds[seed_set] if campaign.seeds and seed_set < len(campaign.seeds) \
        else ()
    return (f"<th>{html.escape(group)}<br><small>seeds #{seed_set} "
            f"{html.escape(str(list(seeds)))}</small></th>")


def grid_page(campaign: Campaign, summary: list[dict[str, Any]]) -> str:
    """``index.html``: one row per implementation, one column per group and seed set (a
    failed seed set never hides a passing one)."""
    cols = list(dict.fromkeys((e["group"], e.get("seed_set", "")) for e in summary))
    groups = list(dict.fromkeys(g for g, _ in cols))
    by = {(e["implementation"], e["group"], e.get("seed_set", "")): e for e in summary}
    head = "".join(_column_head(campaign, g, k) for g, k in cols)
    body = []
    for impl in campaign.implementations:
        cells = []
        for g, k in cols:
            e = by.get((impl.name, g, k))
            if e is None:
                cells.append("<td>–</td>")
                continue
            cls, text = _cell(e)
            title = ", ".join(f"{c} {e[c]}" for c in COUNT_COLUMNS if e[c])
            seed_attr = "" if k == "" else f' data-seed-set="{k}"'
            cells.append(f'<td data-group="{html.escape(g)}"{seed_attr} data-status="{cls}" '
                         f'title="{html.escape(title)}"><span class="status {cls}">'
                         f"{html.escape(text)}</span></td>")
        name = html.escape(impl.name)
        body.append(f'<tr data-implementation="{name}"><td><a href="impl/{slug(impl.name)}.html">'
                    f"{name}</a></td>{''.join(cells)}</tr>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>campaign {html.escape(campaign.name)}</title><style>{CSS}</style></head>
<body><header><h1>campaign: {html.escape(campaign.name)}</h1>
<div>{len(campaign.implementations)} implementations × {len(groups)} groups
({len(cols)} columns: one per seed set of a statistical group);
cells count checks (passed/total), or name the task's failure</div></header>
<main><h2>Results</h2>
<table id="grid"><thead><tr><th>implementation</th>{head}</tr></thead><tbody>
{chr(10).join(body)}
</tbody></table>
<p>Machine-readable: <a href="summary.csv">summary.csv</a>,
<a href="results.jsonl">results.jsonl</a>.</p>
</main></body></html>
"""
