"""One-line, printable messages for values that come from outside (files, user code).

optics_checks runs other people's implementations and reads their files, so anything it
echoes may hold newlines, ANSI escapes or megabytes: :func:`one_line` escapes control
characters and caps the length, :func:`show` does the same for a value's ``repr``.
(reference_tracer has its own, for its scene messages: this package reaches the tracer
only through its adapters.)
"""

from __future__ import annotations

import re
from typing import Any

_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")

#: Longest message printed, and longest value echoed inside one.
MAX_MESSAGE = 400
MAX_VALUE = 60


def _escape(m: re.Match) -> str:
    c = m.group()
    return {"\n": "\\n", "\r": "\\r", "\t": "\\t"}.get(c, f"\\x{ord(c):02x}" if ord(c) < 256
                                                     else f"\\u{ord(c):04x}")


def one_line(text: Any, limit: int = MAX_MESSAGE) -> str:
    """``text`` on one printable line of at most ``limit`` characters (the start kept)."""
    text = _CONTROL.sub(_escape, str(text))
    return text if len(text) <= limit else text[: limit - 15] + " … (truncated)"


def show(value: Any, limit: int = MAX_VALUE) -> str:
    """``repr(value)`` escaped and elided in the middle past ``limit`` characters."""
    text = _CONTROL.sub(_escape, repr(value))
    if len(text) <= limit:
        return text
    keep = max(limit - 5, 8)
    return text[: keep - keep // 3] + " … " + text[-(keep // 3):]
