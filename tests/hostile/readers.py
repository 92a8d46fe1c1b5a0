"""Every reader of the project, and hostile files to hold each one to the standard.

:data:`READERS` lists each file the project reads, with the function that reads it and the
exception its one-line rejection raises. :func:`reader_outcome` classifies one (reader,
file) pair like :mod:`hostile.harness`: **rejected** (the reader's own exception, one
clean line), **accepted** (it returned) or **bad** (another exception, a message of
several lines, a read that blocks or takes over :data:`TIME_LIMIT` s). Used by
``tests/hostile/test_readers.py`` and ``benchmarks/fuzz.py --readers``.

The reader functions import the packages lazily, so the fuzzer's "before" run can use
another checkout's code (``PYTHONPATH=<that checkout>``).
"""

from __future__ import annotations

import copy
import os
import signal
import stat
import traceback
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w
from hypothesis import strategies as st

from .harness import ACCEPTED, BAD, REJECTED, Outcome, _one_clean_line
from .strategies import ROOT, hostile_values, mutation

#: Longest a reader may take on any one file (a FIFO must not block it).
TIME_LIMIT = 20.0


@dataclass(frozen=True)
class Reader:
    """One file the project reads: how it is read, what a rejection raises, and a valid
    example to mutate (bytes)."""

    name: str
    read: Callable[[Path], Any]
    errors: Callable[[], tuple[type[BaseException], ...]]
    valid: Callable[[], bytes]
    kind: str  # "toml", "json", "csv", "png", "text"
    missing_ok: bool = False  # a missing file is a legal input (nothing to resume)


def _scene(p):
    from reference_tracer.scene import load_scene

    return load_scene(p)


def _scene_err():
    from reference_tracer.fields import SceneError

    return (SceneError,)


def _csv(p):
    from optics_checks.lab.data import read_table
    from optics_checks.lab.snell import SNELL_COLUMNS

    return read_table(p, SNELL_COLUMNS)


def _csv_err():
    from optics_checks.lab.data import LabDataError

    return (LabDataError,)


def _campaign(p):
    from optics_checks.campaign.config import load_campaign
    from optics_checks.campaign.task import build_tasks

    return build_tasks(load_campaign(p))  # what runs before --out is created


def _campaign_err():
    from optics_checks.campaign.config import CampaignError

    return (CampaignError,)


def _results(p):
    from optics_checks.campaign.runner import read_results

    return read_results(p)


def _manifest(p):
    from reference_tracer.povray.golden import read_manifest

    # read_manifest reads root/manifest.toml: give it a directory holding the file
    d = p.parent / "manifest-root"
    d.mkdir(exist_ok=True)
    target = d / "manifest.toml"
    if target.exists() or target.is_symlink():
        target.unlink()
    os.symlink(p.resolve() if not p.is_symlink() else os.readlink(p), target)
    return read_manifest(d)


def _value_error():
    return (ValueError,)


def _png_tracer(p):
    from reference_tracer.image import read_png

    return read_png(p)


def _png_checks(p):
    from optics_checks.files import read_png

    return read_png(p)


def _png_err():
    try:
        from safe_io import ReadError

        return (ReadError,)
    except ImportError:  # another checkout (the "before" run) has no safe_io
        return ()


def _oracle(p):
    from reference_tracer.povray.golden_oracle import oracle_image

    return oracle_image(p, 2, 2)


def _oracle_err():
    from reference_tracer.fields import SceneError
    from reference_tracer.povray.golden_oracle import OracleError

    return (OracleError, SceneError)


def _check_scene(p):
    from optics_checks.scenes import read_scene

    return read_scene(p)


def _read(path: Path) -> bytes:
    return path.read_bytes()


CAMPAIGN = b"""[campaign]
name = "fuzz"
only = ["reflection", "sampling"]
seeds = [[1, 2, 3, 4]]
timeout = 30
memory_limit = "1 GiB"

[[implementation]]
name = "ref"
impl = "optics_checks.adapters.reference:ReferenceAdapter"
"""

RESULTS = b'{"task": "a", "status": "done"}\n{"task": "b", "status": "crash"}\n'


def _valid_png() -> bytes:
    return _read(ROOT / "optics_checks" / "lab" / "data" / "snell_acrylic.png")


READERS: tuple[Reader, ...] = (
    Reader("scene", _scene, _scene_err,
           lambda: _read(ROOT / "reference_tracer" / "scenes" / "reference.toml"), "toml"),
    Reader("lab csv", _csv, _csv_err,
           lambda: _read(ROOT / "optics_checks" / "lab" / "data" / "snell_acrylic.csv"), "csv"),
    Reader("campaign", _campaign, _campaign_err, lambda: CAMPAIGN, "toml"),
    Reader("campaign results.jsonl", _results, _campaign_err, lambda: RESULTS, "json",
           missing_ok=True),
    Reader("golden manifest", _manifest, _value_error,
           lambda: _read(ROOT / "golden" / "manifest.toml"), "toml"),
    Reader("golden oracle scene", _oracle, _oracle_err,
           lambda: _read(ROOT / "golden" / "scenes" / "shadow_one.toml"), "toml"),
    Reader("check scene", _check_scene, _png_err,
           lambda: _read(ROOT / "golden" / "scenes" / "shadow_one.toml"), "toml"),
    Reader("png (reference-tracer compare)", _png_tracer, _png_err, _valid_png, "png"),
    Reader("png (optics_checks)", _png_checks, _png_err, _valid_png, "png"),
)

#: Special files every reader meets (besides generated contents).
SPECIAL = ("fifo", "/dev/zero", "directory", "missing", "symlink to /dev/zero")


def make_special(d: Path, kind: str) -> Path:
    """A path in ``d`` of a special kind (see :data:`SPECIAL`)."""
    if kind == "/dev/zero":
        return Path("/dev/zero")
    p = d / f"special-{kind.replace(' ', '_').replace('/', '_')}"
    if kind == "fifo" and not p.exists():
        os.mkfifo(p)
    elif kind == "directory":
        p.mkdir(exist_ok=True)
    elif kind == "symlink to /dev/zero" and not p.is_symlink():
        os.symlink("/dev/zero", p)
    return p


class _Timeout(BaseException):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def reader_outcome(reader: Reader, path: Path, time_limit: float | None = None) -> Outcome:
    """Read ``path`` with ``reader`` and classify the outcome (within ``time_limit``
    seconds, default :data:`TIME_LIMIT`)."""
    time_limit = TIME_LIMIT if time_limit is None else time_limit
    errors = reader.errors()
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, time_limit)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            reader.read(path)
    except _Timeout:
        return Outcome(BAD, f"{reader.name}: no answer within {time_limit} s")
    except errors as e:
        msg = str(e)
        return Outcome(REJECTED, msg) if _one_clean_line(msg) else \
            Outcome(BAD, f"{reader.name}: message {msg[:300]!r}")
    except MemoryError:
        return Outcome(BAD, f"{reader.name}: MemoryError (read without a bound)")
    except Exception as e:  # noqa: BLE001 - classifying is the point
        frames = traceback.extract_tb(e.__traceback__)
        where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
        return Outcome(BAD, f"{reader.name}: {type(e).__name__}: {str(e)[:200]}{where}")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    return Outcome(ACCEPTED)


def _is_regular(p: Path) -> bool:
    try:
        return stat.S_ISREG(os.stat(p).st_mode)
    except OSError:
        return False


# Contents ---------------------------------------------------------------------------------

def _toml_mutation(valid: bytes):
    import tomllib

    data = tomllib.loads(valid.decode())

    @st.composite
    def mutate(draw) -> bytes:
        d = copy.deepcopy(data)
        for _ in range(draw(st.integers(1, 3))):
            draw(mutation(d))
        try:
            return tomli_w.dumps(d).encode()
        except (TypeError, ValueError):
            return valid
    return mutate()


@st.composite
def hostile_bytes(draw, valid: bytes, kind: str) -> bytes:
    """Contents built to break a reader of ``kind`` files, from its valid example."""
    op = draw(st.sampled_from(["bytes", "latin1", "deep", "deep_table", "digits", "nul",
                               "huge", "bom", "crlf", "truncate", "text", "big_array",
                               "valid"]))
    if op == "bytes":
        return draw(st.binary(max_size=300))
    if op == "latin1":
        at = draw(st.integers(0, len(valid)))
        return valid[:at] + draw(st.sampled_from([b"\xff", b"\xe9", b"\xc3"])) + valid[at:]
    if op in ("deep", "deep_table"):
        n = draw(st.sampled_from([33, 1000, 100_000]))
        if kind == "json":
            return (b'{"task": "x", "v": ' + b"[" * n + b"1" + b"]" * n + b"}\n")
        if op == "deep":
            return valid + b"\nzz = " + b"[" * n + b"1" + b"]" * n + b"\n"
        return valid + b"\nzz = " + b"{a = " * n + b"1" + b"}" * n + b"\n"
    if op == "digits":
        n = draw(st.sampled_from([20, 309, 4301, 100_000]))
        if kind == "json":
            return b'{"task": "x", "v": ' + b"9" * n + b"}\n"
        if kind == "csv":
            return valid + b"1" + b"0" * n + b",10\n"
        return valid + b"\nzz = " + b"9" * n + b"\n"
    if op == "nul":
        at = draw(st.integers(0, len(valid)))
        return valid[:at] + b"\x00" + valid[at:]
    if op == "huge":
        return valid + b"\n" + b" " * ((64 << 20) if kind == "csv" else (1 << 20)) + b"\n"
    if op == "bom":
        return b"\xef\xbb\xbf" + valid
    if op == "crlf":
        return valid.replace(b"\n", b"\r\n")
    if op == "truncate":
        return valid[: draw(st.integers(0, len(valid)))]
    if op == "big_array" and kind != "png":
        return valid + (b"\nzz = [" + b"1," * 200_000 + b"]\n" if kind == "toml"
                        else b'{"task": "y", "v": [' + b"1," * 200_000 + b"1]}\n")
    if op == "text":
        return draw(st.text(max_size=300)).encode("utf-8", "surrogatepass")
    return valid


def png_bytes() -> st.SearchStrategy[bytes]:
    """PNG files: valid small ones of every bit depth and channel count, truncated ones,
    and headers that declare a huge image."""
    import io
    import struct
    import zlib

    import png as pypng

    @st.composite
    def one(draw) -> bytes:
        w, h = draw(st.integers(1, 5)), draw(st.integers(1, 5))
        planes = draw(st.sampled_from([1, 2, 3, 4]))
        depth = draw(st.sampled_from([8, 16]))
        rows = [[draw(st.integers(0, (1 << depth) - 1)) for _ in range(w * planes)]
                for _ in range(h)]
        buf = io.BytesIO()
        pypng.Writer(w, h, greyscale=planes < 3, alpha=planes in (2, 4),
                     bitdepth=depth).write(buf, rows)
        data = buf.getvalue()
        op = draw(st.sampled_from(["valid", "truncate", "flip", "huge"]))
        if op == "truncate":
            return data[: draw(st.integers(0, len(data)))]
        if op == "flip":
            at = draw(st.integers(0, len(data) - 1))
            return data[:at] + bytes([data[at] ^ 0xFF]) + data[at + 1:]
        if op == "huge":  # a 65535 x 65535 header and a tiny compressed body
            ihdr = struct.pack(">IIBBBBB", 65535, 65535, 8, 2, 0, 0, 0)
            chunk = lambda t, b: (struct.pack(">I", len(b)) + t + b  # noqa: E731
                                  + struct.pack(">I", zlib.crc32(t + b)))
            body = zlib.compress(b"\x00" * 1000)
            return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", body)
                    + chunk(b"IEND", b""))
        return data
    return one()


def reader_inputs(reader: Reader) -> st.SearchStrategy[bytes | str]:
    """Contents for ``reader`` (bytes), or the name of a special file (str)."""
    valid = reader.valid()
    parts = [st.sampled_from(SPECIAL), hostile_bytes(valid, reader.kind)]
    if reader.kind == "toml":
        parts += [_toml_mutation(valid)] * 3
    elif reader.kind == "png":
        parts += [png_bytes()] * 2
    elif reader.kind == "json":
        parts.append(st.lists(hostile_values(), max_size=4).map(_json_rows))
    return st.one_of(*parts)


def _json_rows(values: list) -> bytes:
    """Rows ``{"task": …, "v": value}`` of results.jsonl (values JSON cannot hold are
    written as their repr, which a resume must skip as a torn line)."""
    import json

    out = []
    for k, v in enumerate(values):
        try:
            out.append(json.dumps({"task": f"t{k}", "status": v}))
        except (TypeError, ValueError):
            out.append(f'{{"task": "t{k}", "status": {v!r}}}')
    return "\n".join(out).encode("utf-8", "surrogatepass")


def run_reader(reader: Reader, data: bytes | str, d: Path) -> Outcome:
    """Write ``data`` (or make the special file it names) in ``d`` and read it."""
    if isinstance(data, str):
        path = make_special(d, data)
    else:
        path = d / ("input." + {"csv": "csv", "png": "png", "json": "jsonl"}.get(
            reader.kind, "toml"))
        if path.is_symlink() or path.exists():
            path.unlink()
        path.write_bytes(data)
    return reader_outcome(reader, path)
