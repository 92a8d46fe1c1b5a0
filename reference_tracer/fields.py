"""Typed reading of TOML tables with errors that name the field.

Every value a scene file gives passes through a :class:`Table`, which knows its own
path (``objects[3]``) and raises :class:`SceneError` with messages such as
``objects[3].radius must be > 0 (got -1.0)``. Unknown keys are errors too: a typo
must not silently fall back to a default.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np


class SceneError(ValueError):
    """A scene file that cannot be rendered; the message names the offending field."""


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


class Table:
    """A TOML table being read, with its path for error messages."""

    def __init__(self, data: Any, path: str):
        if not isinstance(data, dict):
            raise SceneError(f"{path} must be a table (got {type(data).__name__})")
        self.data = data
        self.path = path
        self._read: set[str] = set()

    def name(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = None) -> Any:
        self._read.add(key)
        return self.data.get(key, default)

    def _required(self, key: str) -> Any:
        if key not in self.data:
            raise SceneError(f"{self.name(key)} is required")
        return self.raw(key)

    def number(
        self,
        key: str,
        default: float | None = None,
        *,
        min: float | None = None,
        max: float | None = None,
        min_exclusive: bool = False,
        max_exclusive: bool = False,
    ) -> float:
        """A finite float, optionally bounded; ``default=None`` makes the key required."""
        v = self._required(key) if default is None else self.raw(key, default)
        if not _is_number(v):
            raise SceneError(f"{self.name(key)} must be a number (got {v!r})")
        v = float(v)
        if not math.isfinite(v):
            raise SceneError(f"{self.name(key)} must be finite (got {v})")
        if min is not None and (v <= min if min_exclusive else v < min):
            op = ">" if min_exclusive else ">="
            raise SceneError(f"{self.name(key)} must be {op} {min:g} (got {v:g})")
        if max is not None and (v >= max if max_exclusive else v > max):
            op = "<" if max_exclusive else "<="
            raise SceneError(f"{self.name(key)} must be {op} {max:g} (got {v:g})")
        return v

    def integer(self, key: str, default: int | None = None, *, min: int | None = None,
                max: int | None = None) -> int:
        """An integer (TOML integer, not a float), optionally bounded."""
        v = self._required(key) if default is None else self.raw(key, default)
        if not isinstance(v, int) or isinstance(v, bool):
            raise SceneError(f"{self.name(key)} must be an integer (got {v!r})")
        if min is not None and v < min:
            raise SceneError(f"{self.name(key)} must be >= {min} (got {v})")
        if max is not None and v > max:
            raise SceneError(f"{self.name(key)} must be <= {max} (got {v})")
        return v

    def boolean(self, key: str, default: bool) -> bool:
        v = self.raw(key, default)
        if not isinstance(v, bool):
            raise SceneError(f"{self.name(key)} must be true or false (got {v!r})")
        return v

    def string(self, key: str, default: str | None = None,
               choices: Iterable[str] | None = None) -> str:
        v = self._required(key) if default is None else self.raw(key, default)
        if not isinstance(v, str):
            raise SceneError(f"{self.name(key)} must be a string (got {v!r})")
        if choices is not None:
            choices = tuple(choices)
            if v not in choices:
                raise SceneError(
                    f"{self.name(key)} must be one of {', '.join(map(repr, choices))} (got {v!r})"
                )
        return v

    def vector(self, key: str, default: Any = None, *, nonzero: bool = False,
               nonnegative: bool = False) -> np.ndarray:
        """Three finite numbers as a float64 array of shape (3,)."""
        v = self._required(key) if default is None else self.raw(key, default)
        if not isinstance(v, list | tuple) or len(v) != 3 or not all(map(_is_number, v)):
            raise SceneError(f"{self.name(key)} must be a list of 3 numbers (got {v!r})")
        a = np.array(v, dtype=np.float64)
        if not np.all(np.isfinite(a)):
            raise SceneError(f"{self.name(key)} must be finite (got {list(v)})")
        if nonzero and not np.any(a):
            raise SceneError(f"{self.name(key)} must not be the zero vector")
        if nonnegative and np.any(a < 0):
            raise SceneError(f"{self.name(key)} components must be >= 0 (got {list(v)})")
        return a

    def color(self, key: str, default: Any = None) -> np.ndarray:
        """An RGB triple of finite non-negative numbers."""
        return self.vector(key, default, nonnegative=True)

    def size3(self, key: str, default: Any = None) -> np.ndarray:
        """A positive number, or three positive numbers (per-axis size)."""
        v = self._required(key) if default is None else self.raw(key, default)
        if _is_number(v):
            v = [v, v, v]
        if not isinstance(v, list | tuple) or len(v) != 3 or not all(map(_is_number, v)):
            raise SceneError(
                f"{self.name(key)} must be a number or a list of 3 numbers (got {v!r})")
        a = np.array(v, dtype=np.float64)
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise SceneError(f"{self.name(key)} must be > 0 and finite (got {list(v)})")
        return a

    def table(self, key: str) -> Table:
        return Table(self.raw(key, {}), self.name(key))

    def finish(self) -> None:
        """Reject keys that were never read: they are typos or unsupported options."""
        unknown = sorted(set(self.data) - self._read)
        if unknown:
            known = ", ".join(sorted(self._read)) or "none"
            raise SceneError(f"{self.name(unknown[0])} is not a known key (known: {known})")
