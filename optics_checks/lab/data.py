"""Reading and validating lab CSV files.

A file is a header row naming the columns, then one measurement per row. Blank lines
and lines starting with ``#`` are skipped and not counted; "row k" in a message is the
k-th data row (1-based), followed by its line number in the file. Column names are
matched case-insensitively after stripping spaces. The separator is ``,``; a header
with ``;`` and no ``,`` selects ``;`` with decimal commas (``30,5``), as spreadsheet
programs write CSV in French and other locales.

Every problem raises :class:`LabDataError` with a one-line message naming the file, the
row and the column, e.g. ``DATA.csv row 3: refraction_deg 'abc' is not a number``.
Values are echoed with control characters escaped and long cells elided.

Ranges are those a bench can produce and the fits can honour: angles that must be
positive are at least :data:`MIN_ANGLE_DEG` (a critical angle of 1e-200° would mean
n = 1/sin θc ≈ 1e202, past what the fit's float64 arithmetic survives), uncertainties lie
in [:data:`MIN_ERR_DEG`, :data:`MAX_ERR_DEG`] (their inverse squares are fit weights),
counts are at most :data:`MAX_COUNT`, and a file has at most :data:`MAX_ROWS` data rows.
"""

from __future__ import annotations

import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import safe_io

from ..messages import one_line, show

#: Smallest angle accepted where an angle must be > 0 (degrees): a hundredth of the
#: finest protractor reading, and n = 1/sin θc stays below 6e4.
MIN_ANGLE_DEG = 1e-3

#: Uncertainties (degrees): at least a micro-degree (1/σ² weights stay below 4e16 rad⁻²)
#: and at most 90° (no angle of the bench is less certain than its whole range).
MIN_ERR_DEG = 1e-6
MAX_ERR_DEG = 90.0

#: Largest count (images between mirrors): a hinge angle of MIN_ANGLE_DEG gives 360000.
MAX_COUNT = 10**6

#: Most data rows in one file: a 10⁶-row file is read, fitted and reported in under a
#: minute with about 1.5 GB of memory (rows are kept as dicts for the report).
MAX_ROWS = 10**6

#: Largest CSV file read (a 10⁶-row Snell file with uncertainties is 25 MB).
MAX_CSV_BYTES = 64 << 20


class LabDataError(ValueError):
    """Bad lab data or arguments; the message is one line, ready to print."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


@dataclass(frozen=True)
class Column:
    """One CSV column: its name, kind, whether required, and the allowed range.

    ``kind`` is ``"angle"`` (degrees in ``[lo, hi]``), ``"error"`` (an uncertainty in
    degrees, > 0), ``"number"`` (finite, in ``[lo, hi]``, ``lo`` exclusive when
    ``lo_open``), ``"count"`` (an integer ≥ 0) or ``"choice"`` (one of ``choices``).
    An empty cell is ``None`` when ``empty_ok``, an error otherwise.
    """

    name: str
    kind: str
    required: bool = True
    lo: float = 0.0
    hi: float = 90.0
    lo_open: bool = False
    empty_ok: bool = False
    choices: tuple[str, ...] = ()
    default: object = None


@dataclass
class Table:
    """Validated rows: ``rows[k][name]`` is the parsed value (None for an empty cell)."""

    path: str
    columns: list[str]
    rows: list[dict]
    lines: list[int]

    def where(self, k: int) -> str:
        """``'DATA.csv row 3 (line 5)'`` for data row index ``k`` (0-based)."""
        return f"{self.path} row {k + 1} (line {self.lines[k]})"


def _number(text: str, decimal_comma: bool) -> float:
    t = text.strip()
    if decimal_comma:
        t = t.replace(",", ".")
    return float(t)


def _fmt(x: float) -> str:
    return f"{x:g}"


def _cell(col: Column, text: str, where: str, decimal_comma: bool):
    """Parse one cell; raise :class:`LabDataError` naming ``where`` and the column."""
    raw = text.strip()
    if raw == "":
        if col.empty_ok:
            return col.default
        raise LabDataError(f"{where}: {col.name} is empty")
    if col.kind == "choice":
        v = raw.lower()
        if v not in col.choices:
            allowed = " or ".join(repr(c) for c in col.choices)
            raise LabDataError(f"{where}: {col.name} {show(raw)} must be {allowed}")
        return v
    try:
        x = _number(raw, decimal_comma)
    except ValueError:  # also a literal past Python's digit limit
        raise LabDataError(f"{where}: {col.name} {show(raw)} is not a number") from None
    if not math.isfinite(x):
        raise LabDataError(f"{where}: {col.name} {show(raw)} is not a finite number")
    if col.kind == "count":
        if x != int(x) or not 0 <= x <= MAX_COUNT:
            raise LabDataError(f"{where}: {col.name} {show(raw)} is not a whole number "
                               f"from 0 to {MAX_COUNT:,}")
        return int(x)
    if col.kind == "error":
        if not MIN_ERR_DEG <= x <= MAX_ERR_DEG:
            raise LabDataError(f"{where}: {col.name} {show(raw)} must be from {MIN_ERR_DEG:g} "
                               f"to {MAX_ERR_DEG:g} degrees (an uncertainty)")
        return x
    if col.kind == "angle" and not col.lo <= x <= col.hi:
        raise LabDataError(f"{where}: {col.name} {show(raw)[1:-1]} is outside "
                           f"[{_fmt(col.lo)}, {_fmt(col.hi)}] degrees")
    if col.kind == "number" and not ((col.lo < x if col.lo_open else col.lo <= x)
                                     and x <= col.hi):
        left = "(" if col.lo_open else "["
        raise LabDataError(f"{where}: {col.name} {show(raw)[1:-1]} is outside "
                           f"{left}{_fmt(col.lo)}, {_fmt(col.hi)}] degrees")
    return x


def read_text(path: str | Path) -> str:
    """The file's text (UTF-8, a byte-order mark allowed, no NUL), or :class:`LabDataError`.

    Only a regular file of at most :data:`MAX_CSV_BYTES` is read (safe_io's reader: a
    FIFO or a device is refused without blocking).
    """
    return safe_io.read_text(path, str(path), max_bytes=MAX_CSV_BYTES, error=LabDataError)


def _progress(rows, total: int, name: str):
    """``rows``, with a progress bar on standard error when it is a terminal and the
    reading lasts more than a second (a 10⁶-row file takes tens of seconds)."""
    if total < 10_000 or not sys.stderr.isatty():
        return rows
    from tqdm import tqdm

    return tqdm(rows, total=total, unit="row", unit_scale=True, delay=1.0, leave=False,
                desc=f"reading {Path(name).name}")


def read_table(path: str | Path, columns: list[Column], min_rows: int = 1) -> Table:
    """Read and validate a lab CSV file against its column specification.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    columns : list of Column
        The columns the command knows; others are rejected (a typo in an optional
        column's name would otherwise be silently ignored).
    min_rows : int
        Fewest data rows accepted.

    Returns
    -------
    Table

    Raises
    ------
    LabDataError
        Missing, unreadable or empty file; missing, duplicate or unknown header
        columns; a row with the wrong number of fields; a bad value (named by row and
        column); fewer than ``min_rows`` rows.
    """
    name = str(path)
    text = read_text(path)
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise LabDataError(f"{name}: empty file (expected a header row, then data rows)")
    header_line = lines[0][1]
    delim = ";" if ("," not in header_line and ";" in header_line) else ","
    decimal_comma = delim == ";"
    if len(lines) - 1 > MAX_ROWS:
        raise LabDataError(f"{name}: {len(lines) - 1:,} data rows, over the limit of "
                           f"{MAX_ROWS:,}")
    try:
        # One reader over all lines (each line is one record: a quoted field cannot
        # span lines here, since blank and comment lines were dropped first).
        parsed = list(csv.reader((line for _, line in lines), delimiter=delim, strict=True))
    except csv.Error as e:
        raise LabDataError(f"{name}: not a readable CSV file ({e})") from None
    if len(parsed) != len(lines):
        raise LabDataError(f"{name}: not a readable CSV file (a quoted field spans lines)")
    header = [h.strip().lower() for h in parsed[0]]
    known = {c.name: c for c in columns}
    seen: set[str] = set()
    for h in header:
        if h == "":
            raise LabDataError(f"{name} header: empty column name")
        if h in seen:
            raise LabDataError(f"{name} header: duplicate column {h!r}")
        if h not in known:
            allowed = ", ".join(c.name for c in columns)
            raise LabDataError(f"{name} header: unknown column {h!r} (known: {allowed})")
        seen.add(h)
    for c in columns:
        if c.required and c.name not in seen:
            raise LabDataError(f"{name} header: missing column {c.name!r} "
                               f"(found: {', '.join(header)})")
    rows, line_numbers = [], []
    data_rows = zip(parsed[1:], lines[1:], strict=True)
    for k, (fields, (line_no, _)) in enumerate(_progress(data_rows, len(parsed) - 1, name)):
        where = f"{name} row {k + 1} (line {line_no})"
        if len(fields) != len(header):
            got = f"{len(fields)} field{'s' if len(fields) != 1 else ''}"
            raise LabDataError(f"{where}: {got}, expected {len(header)} "
                               f"({', '.join(header)})")
        row = {c.name: c.default for c in columns if c.name not in seen}
        for h, f in zip(header, fields, strict=True):
            row[h] = _cell(known[h], f, where, decimal_comma)
        rows.append(row)
        line_numbers.append(line_no)
    if len(rows) < min_rows:
        raise LabDataError(f"{name}: {len(rows)} data row{'s' if len(rows) != 1 else ''}, "
                           f"need at least {min_rows}")
    return Table(name, header, rows, line_numbers)


# Column specifications of the three commands -------------------------------------------

SNELL_COLUMNS = [
    Column("incidence_deg", "angle"),
    Column("refraction_deg", "angle", empty_ok=True),
    Column("incidence_err_deg", "error", required=False),
    Column("refraction_err_deg", "error", required=False),
    Column("direction", "choice", required=False, empty_ok=True, choices=("in", "out"),
           default="in"),
]

CRITICAL_COLUMNS = [
    Column("critical_deg", "number", lo=MIN_ANGLE_DEG, hi=90.0),
    Column("critical_err_deg", "error", required=False),
]

MIRROR_COLUMNS = [
    Column("angle_deg", "number", lo=MIN_ANGLE_DEG, hi=180.0),
    Column("images", "count"),
    Column("object_angle_deg", "number", required=False, lo=MIN_ANGLE_DEG, hi=180.0,
           empty_ok=True),
]
