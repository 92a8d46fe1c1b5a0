"""Every reader of the project held to one standard (docs/hostile-input.md, "One reader
standard"): on special files (a FIFO, /dev/zero, a directory, a missing file) and on
generated hostile contents, each reader either rejects with its own one-line error or
accepts; it never blocks, grows without bound, or raises anything else."""

from __future__ import annotations

import ast
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from . import harness
from . import readers as R

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("reader", R.READERS, ids=lambda r: r.name)
@pytest.mark.parametrize("special", R.SPECIAL)
def test_special_files_are_refused_at_once(tmp_path, reader, special):
    out = R.run_reader(reader, special, tmp_path)
    ok = harness.ACCEPTED if (special == "missing" and reader.missing_ok) else harness.REJECTED
    assert out.kind == ok, out.detail


@pytest.mark.parametrize("reader", R.READERS, ids=lambda r: r.name)
@pytest.mark.slow  # a real run of the example
def test_the_valid_example_is_accepted(tmp_path, reader):
    out = R.run_reader(reader, reader.valid(), tmp_path)
    assert out.kind == harness.ACCEPTED, out.detail


@pytest.mark.parametrize("reader", R.READERS, ids=lambda r: r.name)
@pytest.mark.slow
def test_generated_files(reader):
    @settings(max_examples=25, deadline=None, derandomize=True, database=None,
              suppress_health_check=list(HealthCheck))
    @given(R.reader_inputs(reader))
    def one(data):
        with tempfile.TemporaryDirectory(prefix="fuzz-read-") as d:
            out = R.run_reader(reader, data, Path(d))
            assert out.kind != harness.BAD, out.detail

    one()


def test_the_harness_flags_a_blocking_reader_as_bad(tmp_path):
    """Negative control: the old reader (a plain open of a FIFO) blocks and is caught."""
    fifo = R.make_special(tmp_path, "fifo")
    naive = R.Reader("naive", lambda p: open(p).read(), lambda: (ValueError,),
                     lambda: b"", "text")
    assert R.reader_outcome(naive, fifo, time_limit=0.5).kind == harness.BAD


def _reads(path: Path) -> list[str]:
    """``line: call`` for each direct file read in ``path`` (open, read_text, read_bytes,
    tomllib.load(s), json.load)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            mode = node.args[1].value if (name == "open" and len(node.args) > 1 and isinstance(
                node.args[1], ast.Constant)) else "r"
            if name in ("read_text", "read_bytes", "load", "loads") or (
                    name == "open" and "r" in str(mode)):
                owner = getattr(f.value, "id", "") if isinstance(f, ast.Attribute) else ""
                if name in ("load", "loads") and owner not in ("tomllib", "json"):
                    continue
                if owner == "safe_io" or (not isinstance(f, ast.Attribute)
                                          and name != "open"):
                    continue  # the reader layer, or a function of that name (not a Path's)
                if owner == "os" and node.args and ast.unparse(node.args[0]) == "os.devnull":
                    continue
                found.append(f"{node.lineno}: {owner + '.' if owner else ''}{name}")
    return found


#: Reads that stay outside the reader layer, each with its reason.
ALLOWED = {
    "safe_io/read.py": "the reader itself",
    "reference_tracer/scene.py": "builtin scenes: package resources, read_text of a resource",
}


@pytest.mark.parametrize("package", ["reference_tracer", "optics_checks", "safe_io"])
def test_every_file_read_goes_through_the_reader(package):
    """No module reads a file directly but the reader (new readers must be added to
    :data:`hostile.readers.READERS` and go through safe_io)."""
    offenders = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        rel = str(path.relative_to(ROOT))
        hits = [h for h in _reads(path) if not (rel in ALLOWED and ALLOWED[rel])]
        if hits:
            offenders[rel] = hits
    assert offenders == {}


def test_safe_io_imports_neither_package():
    """safe_io is shared: it may import neither reference_tracer nor optics_checks, so both
    can use it without reaching into each other (tests/test_architecture.py)."""
    found = []
    for path in sorted((ROOT / "safe_io").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 \
                else []
            found += [f"{path.name}: {n}" for n in names
                      if n.split(".")[0] in ("reference_tracer", "optics_checks")]
    assert found == []
