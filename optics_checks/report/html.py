"""``DIR/index.html`` of a run: one self-contained page (inline CSS, images beside it).

Layout: a summary (implementation, dtype, conventions, versions, the command that
reproduces the run), one table row per check (``<tr data-check=… data-status=…>``:
status, worst error, bound and its kind, ratio, cases, seconds, message), then a section
per check with its counterexample, per-case details and pictures (:mod:`.figures`). No
URL outside the folder is referenced, so the folder can be archived as a CI artefact.
"""

from __future__ import annotations

import html
import json
import math
import shlex
from pathlib import Path
from typing import Any

from . import figures as figs
from .atomic import write_atomic
from .images import FLIP_MISSING, flip_available
from .run import RecordedRun

CSS = """
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:0;color:#1d2330;
background:#f6f7f9}
header{padding:18px 28px;background:#1d2330;color:#fff}
header h1{margin:0;font-size:20px;font-weight:600}
header .verdict{display:inline-block;margin-left:12px;padding:2px 10px;border-radius:4px;
font-size:14px}
main{padding:12px 28px 40px;max-width:1400px}
h2{font-size:17px;margin:26px 0 8px}
h3{font-size:15px;margin:0 0 6px}
table{border-collapse:collapse;background:#fff;font-size:13px}
th,td{border:1px solid #d8dce3;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#eceff4;font-weight:600}
td.num{text-align:right;font-variant-numeric:tabular-nums;font-family:ui-monospace,monospace;
white-space:nowrap}
td.msg{max-width:560px;color:#444}
.passed{background:#1e7d32;color:#fff}.failed{background:#c62828;color:#fff}
.error{background:#6a1b9a;color:#fff}.skipped{background:#9e9e9e;color:#fff}
.status{padding:1px 7px;border-radius:3px;font-weight:600;font-size:12px}
tr.row-failed td,tr.row-error td{background:#fdecec}
code,pre{font-family:ui-monospace,monospace;font-size:12px}
pre{background:#fff;border:1px solid #d8dce3;padding:8px;overflow-x:auto}
section.check{background:#fff;border:1px solid #d8dce3;border-radius:6px;padding:12px 16px;
margin:14px 0}
.figrow{display:flex;flex-wrap:wrap;gap:12px;margin:8px 0}
figure{margin:0}
figure img{image-rendering:pixelated;width:240px;border:1px solid #ccc;background:#000}
figure.plot img{width:720px;image-rendering:auto;background:#fff}
figcaption{font-size:12px;color:#555;max-width:240px}
.note{color:#7a5b00}
dl.summary{display:grid;grid-template-columns:max-content auto;gap:2px 16px;margin:0}
dl.summary dt{font-weight:600}
dl.summary dd{margin:0}
"""


def _num(x: Any) -> str:
    if x is None:
        return "–"
    if isinstance(x, str):
        return html.escape(x)
    return f"{x:.3g}"


def _ratio(r: dict[str, Any]) -> str:
    e, b = r["worst_error"], r["bound"]
    if not isinstance(e, int | float) or not isinstance(b, int | float) or not b:
        return "–"
    return f"{e / b:.3g}" if math.isfinite(e / b) else "inf"


def _value(v: Any) -> str:
    """A counterexample value, laid out: vectors inline, matrices one row a line."""
    if isinstance(v, list) and v and all(isinstance(x, list) for x in v):
        return "<br>".join(_value(x) for x in v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, float):
        return html.escape(repr(v))
    if isinstance(v, dict):
        return html.escape(json.dumps(v, ensure_ascii=False))
    return html.escape(str(v))


def _headline(message: str, limit: int = 160) -> str:
    """The first clause of a check's message (the whole one is in its section)."""
    first = message.split("; ")[0]
    return first if len(first) <= limit else first[: limit - 1] + "…"


def _counterexample(cex: dict[str, Any]) -> str:
    rows = "".join(f"<tr><th>{html.escape(k)}</th><td><code>{_value(v)}</code></td></tr>"
                   for k, v in cex.items())
    return f'<table class="counterexample">{rows}</table>'


def _details(details: list[dict[str, Any]]) -> str:
    keys: list[str] = []
    for d in details:
        keys += [k for k in d if k not in keys]
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    body = "".join("<tr>" + "".join(f"<td>{_value(d.get(k, ''))}</td>" for k in keys) + "</tr>"
                   for d in details)
    return f'<table class="details"><tr>{head}</tr>{body}</table>'


def _figure(f: figs.Figure) -> str:
    cls = ' class="plot"' if f.title.startswith("sphere sampling") else ""
    panels = "".join(f'<figure{cls}><img src="{html.escape(p.src)}" alt="{html.escape(p.caption)}">'
                     f"<figcaption>{html.escape(p.caption)}</figcaption></figure>"
                     for p in f.panels)
    note = f'<p class="note">{html.escape(f.note)}</p>' if f.note else ""
    tag = "h2" if cls else "h3"
    return f"<{tag}>{html.escape(f.title)}</{tag}><div class=\"figrow\">{panels}</div>{note}"


def render_page(record: dict[str, Any], figures: dict[str, list[figs.Figure]],
                extra: list[figs.Figure], notes: list[str]) -> str:
    """The HTML text of a report (no I/O)."""
    c = record["counts"]
    verdict = "passed" if record["ok"] else "failed"
    conv = record["conventions"]
    summary = [("implementation", html.escape(record["implementation"])),
               ("--impl", f"<code>{html.escape(str(record['spec']))}</code>"),
               ("dtype", html.escape(record["dtype"])),
               ("capabilities", html.escape(", ".join(record["capabilities"]))),
               ("conventions", "<br>".join(f"<code>{html.escape(k)} = "
                                           f"{html.escape(json.dumps(v))}</code>"
                                           for k, v in conv.items())
                or "none declared (the physical defaults)"),
               ("versions", html.escape(", ".join(f"{k} {v}"
                                                  for k, v in record["versions"].items()))),
               ("started", html.escape(record["started"])),
               ("wall time", f"{record['seconds']:.2f} s"),
               ("reproduce", f"<code>{html.escape(shlex.join(record['command']))}</code>"),
               ("schema", f"{html.escape(record['schema'])} v{record['schema_version']}")]
    rows = []
    for r in record["results"]:
        name = html.escape(r["name"])
        link = f'<a href="#check-{name}">{name}</a>'
        rows.append(
            f'<tr class="row-{r["status"]}" data-check="{name}" data-status="{r["status"]}">'
            f"<td>{link}</td><td>{html.escape(', '.join(r['groups']))}</td>"
            f'<td><span class="status {r["status"]}">{r["status"]}</span></td>'
            f'<td class="num">{_num(r["worst_error"])}</td><td class="num">{_num(r["bound"])}'
            f'</td><td>{r["bound_kind"]}</td><td class="num">{_ratio(r)}</td>'
            f'<td class="num">{r["cases"]}</td><td class="num">{r["seconds"]:.2f}</td>'
            f'<td class="msg" title="{html.escape(r["message"])}">'
            f'{html.escape(_headline(r["message"]))}</td></tr>')
    sections = []
    failing_first = sorted(record["results"], key=lambda r: r["status"] not in ("failed", "error"))
    for r in failing_first:
        parts = []
        if r["counterexample"]:
            label = "counterexample" if r["status"] in ("failed", "error") else "worst case"
            parts.append(f"<h3>{label}</h3>{_counterexample(r['counterexample'])}")
        if r["details"]:
            parts.append(f"<h3>cases</h3>{_details(r['details'])}")
        parts += [_figure(f) for f in figures.get(r["name"], [])]
        if not parts and r["status"] == "passed":
            continue
        name = html.escape(r["name"])
        is_open = " open" if r["status"] in ("failed", "error") or name in figures else ""
        sections.append(
            f'<section class="check" id="check-{name}"><details{is_open}><summary><h2 '
            f'style="display:inline">{name} <span class="status {r["status"]}">{r["status"]}'
            f'</span></h2></summary><p>{html.escape(r["message"])}</p>{"".join(parts)}'
            f"</details></section>")
    note_html = "".join(f'<p class="note">{html.escape(n)}</p>' for n in notes)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>optics-checks: {html.escape(record['implementation'])}</title>
<style>{CSS}</style></head>
<body><header><h1>optics-checks: {html.escape(record['implementation'])}
<span class="verdict {verdict}" id="verdict">{verdict}</span></h1>
<div>{c['passed']} passed, {c['failed']} failed, {c['error']} errors, {c['skipped']} skipped
</div></header>
<main>
<h2>Summary</h2>
<dl class="summary">{''.join(f'<dt>{k}</dt><dd>{v}</dd>' for k, v in summary)}</dl>
{note_html}
<h2>Checks</h2>
<table id="checks"><thead><tr><th>check</th><th>groups</th><th>status</th><th>worst error</th>
<th>bound</th><th>bound kind</th><th>error / bound</th><th>cases</th><th>seconds</th>
<th>message</th></tr></thead><tbody>
{chr(10).join(rows)}
</tbody></table>
{''.join(_figure(f) for f in extra)}
<h2>Details (failures first)</h2>
{''.join(sections)}
</main></body></html>
"""


def write_report(out: str | Path, run: RecordedRun, record: dict[str, Any]) -> Path:
    """Write ``out/index.html`` (and ``out/img/``, ``out/artifacts/``) for a recorded run.

    The page is written last, to a temporary file renamed into place, so a report folder
    never holds a partial ``index.html``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    notes = []
    with_flip = flip_available()
    if not with_flip and run.subject.rendered:
        notes.append(FLIP_MISSING)
    per_check = figs.render_figures(run, out, with_flip)
    extra = [f for f in [figs.sampling_figure(run, out)] if f is not None]
    return write_atomic(out / "index.html", render_page(record, per_check, extra, notes))
