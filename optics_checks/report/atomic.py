"""Atomic file writes for reports: :func:`optics_checks.files.atomic_write` with bytes or text.

A report, JUnit file, JSON record or campaign summary is therefore either the old file or
the whole new one, never a partial one, whatever interrupts the writer.
"""

from __future__ import annotations

from pathlib import Path

from ..files import atomic_write


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically; return the path."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    atomic_write(path, lambda f: f.write(raw))
    return Path(path)
