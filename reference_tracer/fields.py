"""Typed reading of TOML tables with errors that name the field, and safe messages.

Every value a scene file gives passes through a :class:`Table`, which knows its own
path (``objects[3]``) and raises :class:`SceneError` with messages such as
``objects[3].radius must be > 0 (got -1.0)``. Unknown keys are errors too: a typo
must not silently fall back to a default.

Messages are safe to print in someone else's terminal or CI log: :func:`show` renders a
value with control characters escaped and long values elided, and every
:class:`SceneError` is passed through :func:`one_line` (one line, at most
:data:`~reference_tracer.limits.MAX_MESSAGE` characters). Numbers are checked finite and
within the documented magnitudes of :mod:`reference_tracer.limits`.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any

import numpy as np

from safe_io.text import key_name, one_line, show

from .limits import MAX_MAGNITUDE, MIN_MAGNITUDE

__all__ = ["SceneError", "Table", "check_magnitude", "key_name", "one_line", "show", "to_float"]

class SceneError(ValueError):
    """A scene file that cannot be rendered; the message names the offending field.

    The message is made one safe line (:func:`one_line`) whatever built it.
    """

    def __init__(self, message: str):
        super().__init__(one_line(message))


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def to_float(v: int | float, name: str, *, magnitude: bool = True) -> float:
    """A TOML number as a finite float (integers too large for a float are refused),
    and with ``magnitude`` in the documented range: 0 or
    ``MIN_MAGNITUDE <= |v| <= MAX_MAGNITUDE``."""
    try:
        x = float(v)
    except OverflowError:  # an integer past the float range
        x = math.inf if v > 0 else -math.inf
    if not math.isfinite(x):
        raise SceneError(f"{name} must be finite (got {show(v)})")
    if magnitude:
        check_magnitude(x, name)
    return x


def check_magnitude(x: float, name: str) -> None:
    """Refuse a number outside the documented magnitudes (see :mod:`.limits`)."""
    if abs(x) > MAX_MAGNITUDE:
        raise SceneError(f"{name} must be at most {MAX_MAGNITUDE:g} in magnitude (got {x:g})")
    if x != 0.0 and abs(x) < MIN_MAGNITUDE:
        raise SceneError(f"{name} must be 0 or at least {MIN_MAGNITUDE:g} in magnitude "
                         f"(got {x:g})")


class Table:
    """A TOML table being read, with its path for error messages."""

    def __init__(self, data: Any, path: str):
        if not isinstance(data, dict):
            raise SceneError(f"{path or 'the scene'} must be a table "
                             f"(got {type(data).__name__} {show(data)})")
        self.data = data
        self.path = path
        self._read: set[str] = set()

    def name(self, key: str) -> str:
        key = key_name(key)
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
        """A finite float in the documented magnitudes (:func:`to_float`), optionally
        bounded; ``default=None`` makes the key required."""
        v = self._required(key) if default is None else self.raw(key, default)
        if not _is_number(v):
            raise SceneError(f"{self.name(key)} must be a number (got {show(v)})")
        v = to_float(v, self.name(key), magnitude=False)
        if min is not None and (v <= min if min_exclusive else v < min):
            op = ">" if min_exclusive else ">="
            raise SceneError(f"{self.name(key)} must be {op} {min:g} (got {v:g})")
        if max is not None and (v >= max if max_exclusive else v > max):
            op = "<" if max_exclusive else "<="
            raise SceneError(f"{self.name(key)} must be {op} {max:g} (got {v:g})")
        check_magnitude(v, self.name(key))
        return v

    def integer(self, key: str, default: int | None = None, *, min: int | None = None,
                max: int | None = None) -> int:
        """An integer (TOML integer, not a float), optionally bounded."""
        v = self._required(key) if default is None else self.raw(key, default)
        if not isinstance(v, int) or isinstance(v, bool):
            raise SceneError(f"{self.name(key)} must be an integer (got {show(v)})")
        if min is not None and v < min:
            raise SceneError(f"{self.name(key)} must be >= {min} (got {show(v)})")
        if max is not None and v > max:
            raise SceneError(f"{self.name(key)} must be <= {max} (got {show(v)})")
        return v

    def boolean(self, key: str, default: bool) -> bool:
        v = self.raw(key, default)
        if not isinstance(v, bool):
            raise SceneError(f"{self.name(key)} must be true or false (got {show(v)})")
        return v

    def string(self, key: str, default: str | None = None,
               choices: Collection[str] | None = None) -> str:
        v = self._required(key) if default is None else self.raw(key, default)
        if not isinstance(v, str):
            raise SceneError(f"{self.name(key)} must be a string (got {show(v)})")
        if choices is not None and v not in choices:  # a container (lazy ones list on error)
            raise SceneError(
                f"{self.name(key)} must be one of {', '.join(map(repr, choices))} "
                f"(got {show(v)})")
        return v

    def _three(self, key: str, v: Any, what: str) -> np.ndarray:
        if not isinstance(v, list | tuple) or len(v) != 3 or not all(map(_is_number, v)):
            raise SceneError(f"{self.name(key)} must be {what} (got {show(v)})")
        return np.array([to_float(x, self.name(key), magnitude=False) for x in v],
                        dtype=np.float64)

    def vector(self, key: str, default: Any = None, *, nonzero: bool = False,
               nonnegative: bool = False, max: float | None = None,
               magnitudes: bool = True) -> np.ndarray:
        """Three finite numbers as a float64 array of shape (3,); each in the documented
        magnitudes unless ``magnitudes=False`` (the caller checks a stricter range)."""
        v = self._required(key) if default is None else self.raw(key, default)
        a = self._three(key, v, "a list of 3 numbers")
        if nonzero and not np.any(a):
            raise SceneError(f"{self.name(key)} must not be the zero vector")
        if nonnegative and np.any(a < 0):
            raise SceneError(f"{self.name(key)} components must be >= 0 (got {show(v)})")
        if max is not None and np.any(np.abs(a) > max):
            raise SceneError(f"{self.name(key)} components must be <= {max:g} (got {show(v)})")
        if magnitudes:
            for x in a:
                check_magnitude(float(x), self.name(key))
        return a

    def color(self, key: str, default: Any = None, *, max: float | None = None) -> np.ndarray:
        """An RGB triple of finite non-negative numbers, at most ``max`` (default
        :data:`~reference_tracer.limits.MAX_COLOR`)."""
        from .limits import MAX_COLOR

        return self.vector(key, default, nonnegative=True, max=MAX_COLOR if max is None else max)

    def size3(self, key: str, default: Any = None) -> np.ndarray:
        """A positive number, or three positive numbers (per-axis size)."""
        v = self._required(key) if default is None else self.raw(key, default)
        if _is_number(v):
            v = [v, v, v]
        a = self._three(key, v, "a number or a list of 3 numbers")
        if np.any(a <= 0):
            raise SceneError(f"{self.name(key)} must be > 0 (got {show(v)})")
        for x in a:
            check_magnitude(float(x), self.name(key))
        return a

    def table(self, key: str) -> Table:
        return Table(self.raw(key, {}), self.name(key))

    def finish(self) -> None:
        """Reject keys that were never read: they are typos or unsupported options."""
        unknown = sorted(set(self.data) - self._read, key=str)
        if unknown:
            known = ", ".join(sorted(self._read)) or "none"
            raise SceneError(f"{self.name(unknown[0])} is not a known key (known: {known})")
