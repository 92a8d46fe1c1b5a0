"""Safe messages: one printable line, values shown escaped and elided.

Anything echoed from a file or from user code may hold newlines, ANSI escapes or
megabytes: :func:`one_line` escapes control characters and caps the length, :func:`show`
renders a value ``repr``-like, escaped, elided in the middle, with long lists counted and
huge integers described by their number of digits.
"""

from __future__ import annotations

import re
from typing import Any

#: Longest message printed, and longest value echoed inside one.
MAX_MESSAGE = 400
MAX_VALUE_CHARS = 60

_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _escape(m: re.Match) -> str:
    c = m.group()
    return {"\n": "\\n", "\r": "\\r", "\t": "\\t"}.get(c, f"\\x{ord(c):02x}"
                                                     if ord(c) < 256 else f"\\u{ord(c):04x}")


def one_line(text: Any, limit: int = MAX_MESSAGE) -> str:
    """``text`` as one printable line: control characters (newlines, ANSI escapes)
    escaped, at most ``limit`` characters (the start is kept: it names the field)."""
    text = _CONTROL.sub(_escape, str(text))
    if len(text) > limit:
        text = text[: limit - 15] + " … (truncated)"
    return text


def show(value: Any, limit: int = MAX_VALUE_CHARS) -> str:
    """A value for a message: ``repr``-like, control characters escaped, elided past
    ``limit`` characters (long lists say how many items they had, huge integers how
    many digits)."""
    if type(value).__module__ == "numpy" and getattr(value, "shape", None) == ():
        value = value.item()  # a numpy scalar as the plain number it holds, not np.float64(…)
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"<integer of about {int(value.bit_length() * 0.30103) + 1} digits>"
    if isinstance(value, list | tuple) and len(value) > 8:
        head = ", ".join(show(v, limit // 4) for v in value[:3])
        return f"[{head}, … ({len(value)} items)]"
    if isinstance(value, dict):
        text = "{" + ", ".join(f"{key_name(k)} = {show(v, limit // 4)}"
                               for k, v in list(value.items())[:4])
        text += ", …}" if len(value) > 4 else "}"
    elif isinstance(value, list | tuple):
        text = "[" + ", ".join(show(v, limit // 2) for v in value) + "]"
    else:
        text = repr(value)
    text = _CONTROL.sub(_escape, text)
    if len(text) > limit:
        keep = max(limit - 5, 8)
        text = text[: keep - keep // 3] + " … " + text[-(keep // 3):]
    return text


def key_name(key: Any) -> str:
    """A TOML key for a message: bare keys as they are, others quoted and escaped."""
    key = str(key)
    if _BARE_KEY.fullmatch(key) and len(key) <= MAX_VALUE_CHARS:
        return key
    return show(key)
