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
import re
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
figure.map img{width:303px;image-rendering:pixelated}
figure.map .bar,figure.map .bar img{width:303px}
figure.map figcaption{max-width:303px}
figcaption{font-size:12px;color:#555;max-width:240px}
.note{color:#7a5b00}
dl.summary{display:grid;grid-template-columns:max-content auto;gap:2px 16px;margin:0}
dl.summary dt{font-weight:600}
dl.summary dd{margin:0}
.bar{position:relative;width:240px;height:24px;font-size:10px;color:#555}
.bar img{width:240px;height:8px;border:1px solid #ccc;image-rendering:auto;background:none}
.bar span{position:absolute;top:10px;transform:translateX(-50%);white-space:nowrap}
.bar span.lo{transform:none}.bar span.hi{transform:translateX(-100%)}
.ab input{display:none}.ab label{cursor:pointer;display:block}
.ab img.b,.ab input:checked+label img.a{display:none}
.ab input:checked+label img.b{display:block}
.ab .cb,.ab input:checked~figcaption .ca{display:none}
.ab input:checked~figcaption .cb{display:inline}
.scene-head{font-size:14px}
table.scenes td{max-width:560px}
ul.files{margin:4px 0;padding-left:18px;font-size:12px}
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


#: An absolute path in a message (the render checks name the files they saved).
_PATH = re.compile(r"(?<![\w.])(/[\w.+\-/]+)")
#: The clause :func:`optics_checks.checks._imaging.save_failure` appends to a message.
_SAVED = re.compile(r"^image and diagnostic saved as (\S+?\.png), (\S+?\.png)$")


def _short(text: str) -> str:
    """``text`` with every absolute path cut to its file name."""
    return _PATH.sub(lambda m: m.group(1).rstrip("/").rsplit("/", 1)[-1], text)


def _headline(message: str, limit: int = 160) -> str:
    """The first clause of a check's message, paths cut to file names (the whole message
    is in its section)."""
    first = _short(message.split("; ")[0])
    return first if len(first) <= limit else first[: limit - 1] + "…"


def _file_link(name: str, files: set[str]) -> str:
    if name in files:
        return f'<a href="artifacts/{html.escape(name)}">{html.escape(name)}</a>'
    return f"<code>{html.escape(name)}</code>"


def _message(message: str, files: set[str]) -> str:
    """A check's message as HTML: its clauses, with the files the check saved gathered
    into one list of links (into ``artifacts/`` when they are in the report folder)."""
    clauses, saved = [], []
    for clause in message.split("; "):
        m = _SAVED.match(clause.strip())
        if m:
            saved += [_short(m.group(1)), m.group(2)]
        else:
            clauses.append(html.escape(_short(clause)))
    text = f"<p>{'; '.join(clauses)}</p>"
    if saved:
        text += ('<p>files saved:</p><ul class="files">'
                 + "".join(f"<li>{_file_link(n, files)}</li>" for n in saved) + "</ul>")
    return text


def _reproduce(r: dict[str, Any], spec: Any) -> str:
    """The check's own paste-ready command: its ``reproduce`` entry, else built here."""
    cmd = r.get("reproduce")
    if not cmd:
        if not spec:
            return ""
        cmd = shlex.join(["optics-checks", "run", "--impl", str(spec), "--only",
                          r["name"].split(" ")[0]])
    return f'<p class="reproduce">reproduce: <code>{html.escape(str(cmd))}</code></p>'


#: Order of the checks table and of the sections: failures first.
_ORDER = {"failed": 0, "error": 1, "skipped": 3, "passed": 2}


def _scenes_table(figs: list[figs.Figure]) -> str:
    rows = [f for f in figs if f.scene]
    if not rows or not any(f.status for f in rows):
        return ""
    body = "".join(
        f'<tr data-scene="{html.escape(f.scene)}" data-scene-status="{html.escape(f.status)}">'
        f'<td><a href="#scene-{html.escape(f.scene)}">{html.escape(f.scene)}</a></td>'
        f'<td><span class="status {f.status}">{html.escape(f.status or "–")}</span></td>'
        f"<td>{html.escape(_short(f.why))}</td></tr>" for f in rows)
    return ('<h3>scenes</h3><table class="scenes"><tr><th>scene</th><th>status</th>'
            f"<th>why</th></tr>{body}</table>")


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


def _panel(p: figs.Panel, cls: str) -> str:
    cap = html.escape(p.caption)
    if p.alternate is not None:
        key = html.escape(p.src.rsplit("/", 1)[-1].replace(".", "_"))
        b_src, b_cap = p.alternate
        return (f'<figure class="ab"><input type="checkbox" id="ab-{key}">'
                f'<label for="ab-{key}"><img class="a" src="{html.escape(p.src)}" alt="{cap}">'
                f'<img class="b" src="{html.escape(b_src)}" alt="{html.escape(b_cap)}"></label>'
                f'<figcaption><span class="ca">{cap}</span><span class="cb">'
                f"{html.escape(b_cap)}</span></figcaption></figure>")
    bar = ""
    if p.ticks:
        spans = "".join(
            f'<span class="{"lo" if t == 0 else "hi" if t == 1 else ""}" '
            f'style="left:{100 * t:.1f}%">{html.escape(label)}</span>' for t, label in p.ticks)
        bar = (f'<div class="bar"><img src="{html.escape(p.bar)}" alt="colour bar">'
               f"{spans}</div>")
    return (f'<figure{cls}><img src="{html.escape(p.src)}" alt="{cap}">{bar}'
            f"<figcaption>{cap}</figcaption></figure>")


def _figure(f: figs.Figure) -> str:
    cls = ' class="plot"' if f.title.startswith("sphere sampling") else ""
    panels = "".join(_panel(p, ' class="map"' if "sampling-" in p.src else cls)
                     for p in f.panels)
    note = f'<p class="note">{html.escape(f.note)}</p>' if f.note else ""
    tag = "h2" if cls else "h3"
    head = html.escape(f.title)
    ident = ""
    if f.scene:
        ident = f' id="scene-{html.escape(f.scene)}"'
        if f.status:
            head += f' <span class="status {f.status}">{html.escape(f.status)}</span>'
    return (f'<{tag} class="scene-head"{ident}>{head}</{tag}>'
            f'<div class="figrow">{panels}</div>{note}')


def render_page(record: dict[str, Any], figures: dict[str, list[figs.Figure]],
                extra: list[figs.Figure], notes: list[str],
                files: set[str] | frozenset[str] = frozenset()) -> str:
    """The HTML text of a report (no I/O); ``files`` are the names in ``artifacts/``, which
    the messages link to."""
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
    ordered = sorted(record["results"], key=lambda r: _ORDER.get(r["status"], 4))
    for r in ordered:
        name = html.escape(r["name"])
        link = f'<a href="#check-{name}">{name}</a>'
        rows.append(
            f'<tr class="row-{r["status"]}" data-check="{name}" data-status="{r["status"]}">'
            f"<td>{link}</td><td>{html.escape(', '.join(r['groups']))}</td>"
            f'<td><span class="status {r["status"]}">{r["status"]}</span></td>'
            f'<td class="num">{_num(r["worst_error"])}</td><td class="num">{_num(r["bound"])}'
            f'</td><td>{r["bound_kind"]}</td><td class="num">{_ratio(r)}</td>'
            f'<td class="num">{r["cases"]}</td><td class="num">{r["seconds"]:.2f}</td>'
            f'<td class="msg" title="{html.escape(_short(r["message"]))}">'
            f'{html.escape(_headline(r["message"]))}</td></tr>')
    sections = []
    for r in ordered:
        parts = []
        if r["status"] in ("failed", "error"):
            parts.append(_reproduce(r, record.get("spec")))
        parts.append(_scenes_table(figures.get(r["name"], [])))
        if r["counterexample"]:
            label = "counterexample" if r["status"] in ("failed", "error") else "worst case"
            parts.append(f"<h3>{label}</h3>{_counterexample(r['counterexample'])}")
        if r["details"]:
            parts.append(f"<h3>cases</h3>{_details(r['details'])}")
        parts += [_figure(f) for f in figures.get(r["name"], [])]
        if not any(parts) and r["status"] == "passed":
            continue
        name = html.escape(r["name"])
        is_open = " open" if r["status"] in ("failed", "error") or name in figures else ""
        sections.append(
            f'<section class="check" id="check-{name}"><details{is_open}><summary><h2 '
            f'style="display:inline">{name} <span class="status {r["status"]}">{r["status"]}'
            f'</span></h2></summary>{_message(r["message"], files)}{"".join(parts)}'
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
    results = {r["name"]: r for r in record["results"]}
    per_check = figs.render_figures(run, out, with_flip, results)
    extra = [f for f in [figs.sampling_figure(run, out)] if f is not None]
    art = out / "artifacts"
    files = {p.name for p in art.iterdir()} if art.is_dir() else set()
    return write_atomic(out / "index.html", render_page(record, per_check, extra, notes, files))
