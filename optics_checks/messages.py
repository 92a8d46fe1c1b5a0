"""One-line, printable messages for values that come from outside (files, user code).

optics_checks runs other people's implementations and reads their files, so anything it
echoes may hold newlines, ANSI escapes or megabytes: :func:`one_line` escapes control
characters and caps the length, :func:`show` does the same for a value's ``repr``.
(:func:`one_line` is safe_io's, shared with reference_tracer.)
"""

from __future__ import annotations

import re
from typing import Any

from safe_io.text import _CONTROL, MAX_MESSAGE, _escape, one_line  # noqa: F401  (re-exported)

#: RST markup of docstrings: ``literal``, :role:`target` (help text is shown plain).
_RST = re.compile(r"``([^`]+)``|:[a-z]+:`~?([^`]+)`")


def plain(text: str) -> str:
    """``text`` without RST markup, for ``--help``: ````x```` and ``:func:`x``` become x."""
    return _RST.sub(lambda m: m.group(1) or m.group(2), text)


def did_you_mean(name: str, choices) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices`` to ``name``, or ``""``."""
    import difflib

    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


#: Longest value echoed inside a message.
MAX_VALUE = 60


def show(value: Any, limit: int = MAX_VALUE) -> str:
    """``repr(value)`` escaped and elided in the middle past ``limit`` characters."""
    text = _CONTROL.sub(_escape, repr(value))
    if len(text) <= limit:
        return text
    keep = max(limit - 5, 8)
    return text[: keep - keep // 3] + " … " + text[-(keep // 3):]
