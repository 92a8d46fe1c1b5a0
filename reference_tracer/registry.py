"""Registries filled by declaration: a subclass that declares itself is found by its kind."""

from __future__ import annotations

from typing import TypeVar

T = TypeVar("T", bound=type)


def register(registry: dict[str, T], cls: T, what: str) -> None:
    """Add ``cls`` to ``registry`` under ``cls.kind``; ``TypeError`` if the kind is taken.

    ``what`` names the kind in the message (``"shape kind"``, ``"light type"``).
    """
    kind = cls.kind
    if kind in registry:
        raise TypeError(f"{what} {kind!r} is declared twice "
                        f"({registry[kind].__module__}, {cls.__module__})")
    registry[kind] = cls
