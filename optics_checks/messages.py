"""One-line, printable messages for values that come from outside (files, user code).

optics_checks runs other people's implementations and reads their files, so anything it
echoes may hold newlines, ANSI escapes or megabytes: :func:`one_line` escapes control
characters and caps the length, :func:`show` does the same for a value's ``repr``.
(:func:`one_line` is safe_io's, shared with reference_tracer.)
"""

from __future__ import annotations

from typing import Any

from safe_io.text import _CONTROL, MAX_MESSAGE, _escape, one_line  # noqa: F401  (re-exported)

#: Longest value echoed inside a message.
MAX_VALUE = 60


def show(value: Any, limit: int = MAX_VALUE) -> str:
    """``repr(value)`` escaped and elided in the middle past ``limit`` characters."""
    text = _CONTROL.sub(_escape, repr(value))
    if len(text) <= limit:
        return text
    keep = max(limit - 5, 8)
    return text[: keep - keep // 3] + " … " + text[-(keep // 3):]
