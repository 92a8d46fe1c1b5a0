"""Parameter coverage of the render checks: every scene field that can change an image,
perturbed in the reference renderer, must make some render check fail.

The fields come from the scene format's own documentation, docs/scene-format.md (the key
column of the ``[camera]``, ``[image]``, ``[shading]`` and ``[materials.NAME]`` tables,
the keys of each ``[[lights]]`` type; a row ending in ``…`` has the remaining keys of the
row above; ``attenuation`` is three fields, one per constant). Each field is read wrong by
:class:`optics_checks.adapters.reference_perturbed.FieldPerturbed` in every scene the
checks render, by δ = 0.1 %, then 1 %, then a gross amount (δ = 50 %, an integer
doubled, ``max_depth`` one less, ``samples`` a quarter, a switch flipped), stopping at the
first amount caught, and the ``render`` checks whose scenes the change touches are run on
it (the others render the unperturbed images; renders are shared through one cache).

A field no check catches at any amount is **uncovered**. Fields that cannot change an
image through the protocol are listed in :data:`NOT_IMAGE_FIELDS` with the reason; object
geometry (the ``[[objects]]`` shape parameters) is measured by the function-level
intersection checks and is not part of this matrix.

Usage::

    nice -n 10 python benchmarks/render_coverage.py [--fields materials.kr,camera.fov]
        [--json out.json] [--write-docs]     # regenerates the table in docs/render-checks.md

With ``--fields``, ``--write-docs`` replaces only the selected rows of the published table
(the others are kept, the order is the full run's).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.registry import select

ROOT = Path(__file__).resolve().parents[1]
FORMAT_DOC = ROOT / "docs" / "scene-format.md"
CHECKS_DOC = ROOT / "docs" / "render-checks.md"

#: Fields that cannot change an image rendered through the protocol, and why.
NOT_IMAGE_FIELDS = {
    "image.width": "the protocol's render(scene, width, height) sets the size",
    "image.height": "the protocol's render(scene, width, height) sets the size",
}

#: Fields every value of which is correct: they choose one of equally good estimates of the
#: same image (a different seed places a multi-point light's points elsewhere, with the
#: same expectation and error bound), so no verifier can tell one value from another.
#: ``render_area_light`` holds any seed to the same bound.
ANY_VALUE_CORRECT = {
    f"lights.{kind}.seed": "the seed picks one of equally correct point sets"
    for kind in ("sphere", "tube", "window")}

#: Sections whose table lists keys in its first column.
KEY_TABLES = {"[camera]": "camera", "[image]": "image", "[shading]": "shading",
              "[materials.NAME]": "materials"}

#: Amounts: (label, δ, gross).
AMOUNTS = (("0.1 %", 0.001, False), ("1 %", 0.01, False), ("gross", 0.5, True))

_TICK = re.compile(r"`([A-Za-z_][A-Za-z0-9_]*)[^`]*`")


def _cells(line: str) -> list[str]:
    # a Markdown table escapes a pipe inside a cell as \| (e.g. |axis1 × axis2|)
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def documented_fields(text: str | None = None) -> list[tuple[str, str, int | None]]:
    """``(section, key, index)`` of every documented field (index: attenuation constant)."""
    text = FORMAT_DOC.read_text(encoding="utf-8") if text is None else text
    out: list[tuple[str, str, int | None]] = []
    section = None
    prev: list[str] = []
    for line in text.splitlines():
        if line.startswith("## "):
            head = line[3:].strip().strip("`")
            section = KEY_TABLES.get(head, "lights" if head == "[[lights]]" else None)
            continue
        if section is None or not line.startswith("| `"):
            continue
        cells = _cells(line)
        if section == "lights":
            kind = cells[0].strip("`")
            # the keys, minus parenthesised remarks (which may quote values)
            keys = [k for k in _TICK.findall(re.sub(r"\([^)]*\)", "", cells[1]))]
            if cells[1].rstrip().endswith("…") and prev:
                shared = [k for k in keys if k in prev]
                rest = prev[prev.index(shared[-1]) + 1:] if shared else prev
                keys += [k for k in rest if k not in keys]
            prev = keys
            for k in keys:
                if k == "attenuation":
                    out += [(f"lights.{kind}", k, i) for i in range(3)]
                else:
                    out.append((f"lights.{kind}", k, None))
        else:
            for k in _TICK.findall(cells[0]):
                out.append((section, k, None))
    return list(dict.fromkeys(out))


def field_name(section: str, key: str, index: int | None) -> str:
    return f"{section}.{key}" + ("" if index is None else f"[{index}]")


def image_fields() -> list[tuple[str, str, int | None]]:
    """The documented fields that can change an image (:data:`NOT_IMAGE_FIELDS` out)."""
    return [f for f in documented_fields()
            if field_name(*f) not in NOT_IMAGE_FIELDS | ANY_VALUE_CORRECT.keys()]


def _cached(impl, cache: dict):
    """``impl`` whose reference renders go through ``cache`` (scene text → image)."""
    inner = impl._inner

    def cached(path, width, height):
        text = Path(path).read_text(encoding="utf-8")
        k = (text, width, height)
        if k not in cache:
            cache[k] = inner(path, width, height)
        return cache[k]

    impl._inner = cached
    return impl


def scenes_of_checks(checks: list[str], cache: dict) -> dict[str, list[dict]]:
    """The scenes (as dicts) each check renders on the unperturbed reference, each check
    run on its own (so images shared between checks are counted for each); warms
    ``cache``. Raises if the reference fails a check."""
    import tomllib

    out: dict[str, list[dict]] = {}
    for name in checks:
        seen: list[dict] = []
        impl = _cached(rp.Perturbed(), cache)
        inner = impl._inner

        def record(path, width, height, inner=inner, seen=seen):
            seen.append(tomllib.loads(Path(path).read_text(encoding="utf-8")))
            return inner(path, width, height)

        impl._inner = record
        (res,) = run_checks(impl, [name])
        if not res.ok:
            raise RuntimeError(f"the unperturbed reference fails {name}: {res.message}")
        out[name] = seen
    return out


def affected(impl: rp.FieldPerturbed, scenes: dict[str, list[dict]]) -> list[str]:
    """Checks with at least one scene the perturbation changes (the others render exactly
    the unperturbed images and pass as the reference does)."""
    return [c for c, scs in scenes.items() if any(impl.edit(sc) != sc for sc in scs)]


def caught_by(section: str, key: str, index: int | None, delta: float, gross: bool,
              cache: dict, checks: list[str] | dict[str, list[dict]]
              ) -> tuple[list[str], list[str]]:
    """Checks failing and erroring with the field perturbed (``cache`` shared); with
    ``checks`` a mapping from :func:`scenes_of_checks`, only the affected ones are run."""
    impl = _cached(rp.FieldPerturbed(section, key, delta, index, gross), cache)
    run = affected(impl, checks) if isinstance(checks, dict) else list(checks)
    if not run:
        return [], []
    res = run_checks(impl, run)
    return ([r.name for r in res if r.status == "failed"],
            [r.name for r in res if r.status == "error"])


def matrix(fields=None, amounts=AMOUNTS, verbose: bool = True, every: bool = False,
           log: str | None = None) -> list[dict]:
    """One row per field: the checks catching it at each amount, from the smallest; the
    larger amounts are run only until one is caught (all of them with ``every``); each
    row is appended to the JSON-lines file ``log`` as it is done."""
    cache: dict = {}
    checks = scenes_of_checks([c.name for c in select(["render"])], cache)
    rows = []
    for section, key, index in fields or image_fields():
        row = {"field": field_name(section, key, index), "by_amount": {}, "errors": {}}
        t = time.perf_counter()
        for label, delta, gross in amounts:
            failed, errors = caught_by(section, key, index, delta, gross, cache, checks)
            row["by_amount"][label] = failed
            if errors:
                row["errors"][label] = errors
            if failed and not every:
                break
        row["seconds"] = round(time.perf_counter() - t, 1)
        caught = [lab for lab, _, _ in amounts if row["by_amount"].get(lab)]
        row["smallest"] = caught[0] if caught else None
        rows.append(row)
        if log is not None:
            with open(log, "a", encoding="utf-8") as f:
                f.write(json.dumps(row) + "\n")
        if verbose:
            print(f"{row['field']:28s} smallest {row['smallest']!s:6s} "
                  + " | ".join(f"{lab}: {','.join(v) or '-'}"
                               for lab, v in row["by_amount"].items())
                  + (f"  ERRORS {row['errors']}" if row["errors"] else ""), flush=True)
    return rows


#: Fields whose perturbation is the same at every amount (an integer +1, a switch or a
#: boolean flipped): their "smallest" is the change itself.
#: Fields that no check catches, each with the reason (the test requires exactly these).
KNOWN_UNCOVERED: dict[str, str] = {}

DISCRETE = {"max_depth": "+1", "samples": "+1", "seed": "+1", "grid": "+1 cell",
            "filter": "flipped", "depth_convention": "flipped", "strategy": "flipped",
            "profile": "flipped", "shadows": "flipped"}


def _amount(field: str, label: str | None) -> str:
    key = field.split(".")[-1].split("[")[0]
    if label is None:
        return "**uncovered**"
    if key in DISCRETE:
        gross = {"max_depth": "−1", "samples": "a quarter"}.get(key, "×2")
        return DISCRETE[key] if label != "gross" else f"gross ({gross})"
    return label


def table(rows: list[dict]) -> str:
    """The markdown matrix: field × smallest amount detected × the checks that catch it."""
    lines = ["| field | smallest detected | caught at that amount by | not caught at |",
             "|---|---|---|---|"]
    for r in rows:
        small = r["smallest"]
        first = ", ".join(f"`{c}`" for c in r["by_amount"].get(small, [])) if small else ""
        missed = ", ".join(lab for lab, v in r["by_amount"].items() if not v)
        if r["field"].split(".")[-1].split("[")[0] in DISCRETE:
            missed = ""
        lines.append(f"| `{r['field']}` | {_amount(r['field'], small)} | {first} | {missed} |")
    return "\n".join(lines)


BEGIN, END = "<!-- render-coverage:begin -->", "<!-- render-coverage:end -->"


_ROW = re.compile(r"^\| `([^`]+)` \|")


def splice(published: str, rows: list[dict], order: list[str]) -> str:
    """The published matrix ``published`` with the rows of ``rows`` put in: a field's
    new row replaces its published one, and the rows are ordered as ``order`` (the full
    run's field order); published rows of fields not in ``order`` are dropped."""
    old = {m.group(1): line for line in published.splitlines() if (m := _ROW.match(line))}
    new = {r["field"]: line for r, line in zip(rows, table(rows).splitlines()[2:],
                                                strict=True)}
    unknown = new.keys() - set(order)
    if unknown:
        raise ValueError(f"rows of fields not in the order: {sorted(unknown)}")
    head = table([]).splitlines()
    return "\n".join(head + [new.get(f) or old[f] for f in order if f in new or f in old])


def write_docs(rows: list[dict], order: list[str] | None = None,
               path: Path | None = None) -> None:
    """Write the matrix between the markers of docs/render-checks.md: the whole table
    from ``rows``, or, with ``order`` (every field, in the full run's order), ``rows``
    spliced into the published table (:func:`splice`), the other rows kept."""
    path = CHECKS_DOC if path is None else path
    text = path.read_text(encoding="utf-8")
    a, b = text.index(BEGIN) + len(BEGIN), text.index(END)
    body = table(rows) if order is None else splice(text[a:b], rows, order)
    path.write_text(text[:a] + "\n" + body + "\n" + text[b:], encoding="utf-8")


def read_logs(paths: list[str]) -> dict[str, dict]:
    """The rows of ``--from-log`` files (JSON lines, e.g. docs/data/render-coverage.jsonl) by
    field, later files winning. A line that is not a JSON object with a ``field`` raises
    :class:`ValueError` naming the file and line."""
    done = {}
    for name in paths:
        text = Path(name).read_text(encoding="utf-8")
        for n, line in enumerate(text.splitlines(), 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                raise ValueError(f"{name}: line {n}: not JSON ({e.msg})") from None
            if not isinstance(row, dict) or not isinstance(row.get("field"), str):
                raise ValueError(f"{name}: line {n}: not a coverage row (needs a 'field')")
            done[row["field"]] = row
    return done


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fields", help="comma-separated fields, e.g. materials.kr,camera.fov")
    ap.add_argument("--json", metavar="FILE")
    ap.add_argument("--write-docs", action="store_true",
                    help="write the matrix into docs/render-checks.md (with --fields: "
                         "only the selected rows, spliced into the published table)")
    ap.add_argument("--log", metavar="FILE", help="append each row as a JSON line")
    ap.add_argument("--from-log", metavar="FILE", action="append", default=[],
                    help="rows already done (JSON lines): not rerun, merged in order")
    ap.add_argument("--every", action="store_true",
                    help="run every amount (default: stop at the first one caught)")
    args = ap.parse_args(argv)
    fields = image_fields()
    if args.fields:
        want = {f.strip() for f in args.fields.split(",") if f.strip()}
        unknown = want - {field_name(*f) for f in fields}
        if unknown:
            print(f"render_coverage.py: --fields: unknown field(s) {sorted(unknown)}",
                  file=sys.stderr)
            return 2
        fields = [f for f in fields if field_name(*f) in want]
    from safe_io import PathClash, atomic_write, refuse_clashes

    try:  # --json never replaces a log read or written (--log only appends: a resume
        # may append to the log it reads)
        refuse_clashes([("--from-log", f) for f in args.from_log] + [("--log", args.log)],
                       [("--json", args.json)])
        done = read_logs(args.from_log)
    except (PathClash, ValueError, OSError) as e:
        print(f"render_coverage.py: {e}", file=sys.stderr)
        return 2
    todo = [f for f in fields if field_name(*f) not in done]
    new = {r["field"]: r for r in matrix(todo, every=args.every, log=args.log)} if todo else {}
    rows = [done.get(field_name(*f)) or new[field_name(*f)] for f in fields]
    if args.json:  # written whole or not at all
        atomic_write(args.json, lambda f: f.write(json.dumps(rows, indent=1)), "w")
    print(table(rows))
    uncovered = [r["field"] for r in rows if r["smallest"] is None]
    print(f"\n{len(rows) - len(uncovered)} of {len(rows)} fields covered; uncovered: "
          f"{', '.join(uncovered) or 'none'}")
    if args.write_docs:  # with --fields, only the selected rows are replaced
        write_docs(rows, [field_name(*f) for f in image_fields()] if args.fields else None)
    return 0


if __name__ == "__main__":
    sys.exit(main())
