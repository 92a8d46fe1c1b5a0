"""The bounded reader: regular files only, a size cap, UTF-8 without NUL, a nesting cap.

Every file either package reads goes through :func:`read_bytes` (directly, or through
:func:`read_text`, :func:`read_toml` or :func:`read_json`):

1. **Bytes.** The file is opened non-blocking and checked with ``fstat`` before a byte is
   read: a FIFO, a device (``/dev/zero``), a socket or a directory is refused at once,
   and at most ``max_bytes + 1`` bytes are ever read.
2. **Text.** UTF-8 (a byte-order mark allowed) with no NUL character; the message names
   the first bad byte and its line.
3. **Structure.** Arrays and tables nested deeper than ``max_nesting`` are refused by a
   scan before the parser runs (tomllib and json recurse once per level); syntax errors,
   integer literals past Python's 4300-digit limit and anything else the parser raises
   become one line.

Errors are raised as ``error(message)``, a caller's exception class (default
:class:`ReadError`), with a one-line message (:func:`~safe_io.text.one_line`) that starts
with ``what`` (e.g. ``scene file 'a.toml'``).
"""

from __future__ import annotations

import functools
import json
import os
import re
import stat
import sys
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from .text import one_line, show

#: Default caps: the largest file read, and the deepest nesting of ``[`` ``{``.
MAX_BYTES = 1 << 20
MAX_NESTING = 32
#: Texts from this size on are parsed by a compiled parser first (:func:`_toml_loads`);
#: below it its import and call cost more than they save.
COMPILED_TOML_MIN_CHARS = 16 << 10


class ReadError(ValueError):
    """A file that cannot be read under the standard; the message is one line."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def read_bytes(path: str | Path, what: str | None = None, *, max_bytes: int = MAX_BYTES,
               error: type[Exception] = ReadError) -> bytes:
    """The bytes of a regular file of at most ``max_bytes`` (a FIFO, a device or
    ``/dev/zero`` is refused without blocking or reading forever).

    Parameters
    ----------
    path : str or Path
        The file (symbolic links are followed).
    what : str, optional
        How messages name the file (default: its path, shown safely).
    max_bytes : int
        Largest size accepted.
    error : type
        Exception class raised, with a one-line message.
    """
    what = what or show(str(path), 200)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise error(one_line(f"{what}: no such file")) from None
    except (OSError, ValueError) as e:  # ValueError: a NUL byte in the path
        raise error(one_line(f"{what}: cannot read: {getattr(e, 'strerror', None) or e}")) \
            from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise error(one_line(f"{what} is {_kind(st.st_mode)}, not a regular file"))
        if st.st_size > max_bytes:
            raise error(one_line(f"{what} is {st.st_size:,} bytes, over the limit of "
                                 f"{max_bytes:,}"))
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(st.st_size + 1)  # no cap-sized buffer for a small file
            if len(data) > st.st_size:  # it grew since fstat: read on, to the cap
                data += f.read(max_bytes + 1 - len(data))
    except OSError as e:
        raise error(one_line(f"{what}: cannot read: {e.strerror or e}")) from None
    finally:
        os.close(fd)
    if len(data) > max_bytes:
        raise error(one_line(f"{what} is over the limit of {max_bytes:,} bytes"))
    return data


def decode(data: bytes, what: str, error: type[Exception] = ReadError) -> str:
    """UTF-8 text (a byte-order mark allowed) with no NUL character, or a one-line error
    naming the first bad byte and its line."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise error(one_line(f"{what}: not UTF-8 text (byte 0x{data[e.start]:02x} at line "
                             f"{line}, offset {e.start})")) from None
    nul = text.find("\0")
    if nul >= 0:
        raise error(one_line(f"{what}: a NUL character at line {text.count(chr(10), 0, nul) + 1}"
                             " (not a text file)"))
    return text


def read_text(path: str | Path, what: str | None = None, *, max_bytes: int = MAX_BYTES,
              error: type[Exception] = ReadError) -> str:
    """The UTF-8 text of a regular file under the standard (:func:`read_bytes`,
    :func:`decode`)."""
    what = what or show(str(path), 200)
    return decode(read_bytes(path, what, max_bytes=max_bytes, error=error), what, error)


#: What the nesting scan skips whole: strings and comments (their brackets do not count).
_SKIPPED = re.compile("|".join((
    r'"""[\s\S]*?"""', r"'''[\s\S]*?'''",  # multi-line strings (TOML)
    r'"(?:\\.|[^"\\\n])*"', r"'[^'\n]*'",  # one-line strings
    r"#[^\n]*",  # comments (TOML)
)))
#: Per byte, what the nesting scan sees: an opening bracket, a closing one, a character
#: that starts a string or a comment, a line end; 0 for anything else.
_OPEN, _CLOSE, _SKIP, _EOL = 1, 2, 3, 4
_CLASS = np.zeros(256, dtype=np.int8)
_CLASS[[ord("["), ord("{")]] = _OPEN
_CLASS[[ord("]"), ord("}")]] = _CLOSE
_CLASS[[ord('"'), ord("'"), ord("#")]] = _SKIP
_CLASS[ord("\n")] = _EOL


def nesting_depth(text: str) -> int:
    """Deepest nesting of ``[`` and ``{`` outside strings and comments (a guard run
    before a parser that recurses once per level).

    The strings and comments are cut out by one regular-expression pass (scanned left to
    right, so a quote inside a comment or a ``#`` inside a string is what it is there);
    the brackets left are a walk of +1 and -1 steps that never goes below 0 (a stray
    closing bracket counts as none), and its highest point is, by the reflection
    formula, ``max_k (S_k - min(0, min_{j<=k} S_j))`` over the partial sums ``S`` --
    one numpy pass instead of a Python step per bracket.

    The regular-expression pass is skipped when it could cut no bracket: without
    multi-line strings everything it cuts lies within one line and starts with ``"``,
    ``'`` or ``#``, so when no line holds both such a character and a bracket, the
    brackets of the whole text are the ones it would leave (a scene file written by a
    program has its strings and its brackets on separate lines).
    """
    events = _events(text)
    if '"""' in text or "'''" in text or _brackets_share_a_line_with_a_skip(events):
        events = _events(_SKIPPED.sub("", text))
    events = events[events <= _CLOSE]
    if not events.size:
        return 0
    walk = np.cumsum(np.where(events == _OPEN, 1, -1))
    walk -= np.minimum(np.minimum.accumulate(walk), 0)
    return max(int(walk.max()), 0)


def _events(text: str) -> np.ndarray:
    """The :data:`_CLASS` of each byte of ``text`` (UTF-8) that has one, in order."""
    cls = _CLASS[np.frombuffer(text.encode("utf-8", "surrogatepass"), dtype=np.uint8)]
    return cls[cls != 0]


def _brackets_share_a_line_with_a_skip(events: np.ndarray) -> bool:
    """Whether a line holds both a bracket and a character that starts a string or a
    comment (``events``: :func:`_events` of the text)."""
    line = np.cumsum(events == _EOL)
    skip_lines = line[events == _SKIP]
    if not skip_lines.size:
        return False
    marked = np.zeros(int(line[-1]) + 1, dtype=bool)
    marked[skip_lines] = True
    return bool(marked[line[events <= _CLOSE]].any())


def _guard(text: str, what: str, max_bytes: int, max_nesting: int, error) -> None:
    if len(text) > max_bytes:
        raise error(one_line(f"{what}: {len(text):,} characters, over the limit of "
                             f"{max_bytes:,}"))
    if "\0" in text:
        raise error(one_line(f"{what}: a NUL character (not a text file)"))
    depth = nesting_depth(text)
    if depth > max_nesting:
        raise error(one_line(f"{what}: arrays or tables nested {depth} deep, over the limit "
                             f"of {max_nesting}"))


def parse_toml(text: str, what: str, *, max_bytes: int = MAX_BYTES,
               max_nesting: int = MAX_NESTING, error: type[Exception] = ReadError) -> dict:
    """Parse TOML text; every failure (syntax, integers of thousands of digits, nesting
    past ``max_nesting``) is one line."""
    _guard(text, what, max_bytes, max_nesting, error)
    try:
        return _toml_loads(text)
    except tomllib.TOMLDecodeError as e:
        raise error(one_line(f"{what}: TOML syntax error: {e}")) from None
    except ValueError as e:  # integer literal past Python's digit limit
        raise error(one_line(f"{what}: TOML value error: {one_line(e, 120)}")) from None
    except (RecursionError, MemoryError) as e:
        raise error(one_line(f"{what}: TOML too deeply nested or too large to parse "
                             f"({type(e).__name__})")) from None


def _toml_loads(text: str) -> dict:
    """``tomllib.loads(text)``, three to four times as fast for a large text: a compiled
    parser of the same grammar (:func:`fast_toml`) parses it first, and anything it
    refuses (or fails on) is parsed again by tomllib, which gives the result or the
    error. Same grammar (TOML 1.0), so the same values; tests/safe_io/test_toml_parsers.py
    and test_toml_rs.py hold them to tomllib's outcome on the hostile corpus, on
    CPython's own tomllib corpus and on generated documents."""
    fast = _fast_parser(text) if len(text) >= COMPILED_TOML_MIN_CHARS else None
    if fast is not None:
        try:
            return fast(text)
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException:  # noqa: BLE001 - tomllib decides, and words, every failure
            pass  # (a Rust panic is a BaseException)
    return tomllib.loads(text)


def _fast_parser(text: str):
    """:func:`fast_toml`, or the compiled tomli for a text that toml_rs would read
    otherwise than tomllib, or where its memory may run out:

    * a leading byte-order mark (toml_rs skips it; tomllib refuses it);
    * a decimal integer past ``sys.get_int_max_str_digits()`` digits (toml_rs reads it;
      tomllib's ``int()`` raises);
    * an address-space or data limit below what its parse may take (toml_rs's peak is
      about 18 bytes per character, against 6 for tomli, and Rust ends the process when
      an allocation fails, where Python raises MemoryError)."""
    fast = fast_toml()
    if getattr(fast, "func", None) is not _toml_rs_loads():
        return fast
    if (text.startswith("\ufeff") or _long_digit_run(text, sys.get_int_max_str_digits())
            or not _memory_allows(RUST_TOML_BYTES_PER_CHAR * len(text))):
        tomli = compiled_toml()
        return None if tomli is None else tomli.loads
    return fast


#: Peak bytes per character of a toml_rs parse, with a margin (measured: 242 MiB for the
#: 13 MB text of 100,000 objects, 33 MiB of it the interpreter's; tomli's 100 MiB).
RUST_TOML_BYTES_PER_CHAR = 32


def _memory_allows(need: int) -> bool:
    """Whether the address-space and data limits leave ``need`` bytes beyond 1 GiB."""
    import resource

    for which in (resource.RLIMIT_AS, resource.RLIMIT_DATA):
        soft = resource.getrlimit(which)[0]
        if soft != resource.RLIM_INFINITY and soft < (1 << 30) + need:
            return False
    return True


def _long_digit_run(text: str, limit: int) -> bool:
    """Whether ``text`` holds more than ``limit`` characters of ``[0-9_]`` in a row (a
    decimal integer of more than ``limit`` digits does; ``limit`` 0: no limit).

    Any run of ``n = limit + 1`` characters covers ``k = n // s`` consecutive multiples
    of ``s = n // 16``, so the characters at those positions are looked at first, and
    the text around ``k`` of them in a row that are all such characters is then searched."""
    if limit <= 0:
        return False
    n = limit + 1
    s = max(1, n // 16)
    k = n // s
    run = re.compile(f"[0-9_]{{{n}}}")
    return any(run.search(text, max(0, m.start() * s - n), (m.end() - 1) * s + n)
               for m in re.finditer(f"[0-9_]{{{k}}}", text[::s]))


@functools.cache
def fast_toml():
    """``loads(text)`` of the fastest installed parser of exactly tomllib's grammar, or
    None: toml_rs < 0.5 in its TOML 1.0 mode (its default is TOML 1.1, which accepts
    more), else the compiled tomli (:func:`compiled_toml`)."""
    rs = _toml_rs_loads()
    if rs is not None:
        return functools.partial(rs, toml_version="1.0.0")
    tomli = compiled_toml()
    return None if tomli is None else tomli.loads


@functools.cache
def _toml_rs_loads():
    """``toml_rs.loads`` when toml_rs < 0.5 is installed, else None."""
    try:
        import toml_rs
    except ImportError:
        return None
    return toml_rs.loads if _version(toml_rs.__version__) < (0, 5) else None


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(x) for x in re.findall(r"\d+", text)[:2])


@functools.cache
def compiled_toml():
    """The compiled (mypyc) tomli module when it is installed and parses TOML 1.0, the
    grammar of Python 3.11's tomllib (tomli 2.4 and later parse TOML 1.1, which accepts
    more); else None."""
    try:
        import tomli
    except ImportError:
        return None
    compiled = not tomli.__file__.endswith(".py")
    return tomli if compiled and _version(tomli.__version__) < (2, 4) else None


def parse_json(text: str, what: str, *, max_bytes: int = MAX_BYTES,
               max_nesting: int = MAX_NESTING, error: type[Exception] = ReadError) -> Any:
    """Parse JSON text under the same guards as :func:`parse_toml` (NaN and infinities,
    which JSON does not have, are refused)."""
    _guard(text, what, max_bytes, max_nesting, error)

    def constant(name: str):
        raise ValueError(f"{name} is not JSON")

    try:
        return json.loads(text, parse_constant=constant)
    except json.JSONDecodeError as e:
        raise error(one_line(f"{what}: JSON syntax error: {e}")) from None
    except ValueError as e:
        raise error(one_line(f"{what}: JSON value error: {one_line(e, 120)}")) from None
    except (RecursionError, MemoryError) as e:
        raise error(one_line(f"{what}: JSON too deeply nested or too large to parse "
                             f"({type(e).__name__})")) from None


def read_toml(path: str | Path, what: str | None = None, *, max_bytes: int = MAX_BYTES,
              max_nesting: int = MAX_NESTING, error: type[Exception] = ReadError) -> dict:
    """A TOML file under the standard: :func:`read_text`, then :func:`parse_toml`."""
    what = what or show(str(path), 200)
    return parse_toml(read_text(path, what, max_bytes=max_bytes, error=error), what,
                      max_bytes=max_bytes, max_nesting=max_nesting, error=error)


def read_json(path: str | Path, what: str | None = None, *, max_bytes: int = MAX_BYTES,
              max_nesting: int = MAX_NESTING, error: type[Exception] = ReadError) -> Any:
    """A JSON file under the standard: :func:`read_text`, then :func:`parse_json`."""
    what = what or show(str(path), 200)
    return parse_json(read_text(path, what, max_bytes=max_bytes, error=error), what,
                      max_bytes=max_bytes, max_nesting=max_nesting, error=error)
