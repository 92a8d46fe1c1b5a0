"""Registries filled by declaration: a subclass that declares itself is found by its kind.

A :class:`Registry` maps a kind to its class. Classes register themselves when their module
is imported; a lookup by kind imports only the module that declares it (the kind's name,
or the registry's ``module_of`` entry for a module declaring several kinds), so a render
loads the shapes and lights of its scene and no others. Anything that lists the kinds
(iteration, ``len``, ``keys``, ``items``, ``values``) imports every module of the package
first, so a listing is always complete.
"""

from __future__ import annotations

import functools
import importlib
import pkgutil
from collections.abc import Iterator, Mapping
from typing import Any, TypeVar

T = TypeVar("T", bound=type)


class Registry(dict):
    """``kind -> class`` for the modules of ``package`` (see the module docstring).

    Parameters
    ----------
    package : str
        The package whose modules declare the classes.
    skip : iterable of str
        Modules that declare none (base classes, helpers).
    module_of : mapping, optional
        ``kind -> module`` where a module's name is not its kind.
    """

    def __init__(self, package: str, skip=(), module_of: Mapping[str, str] | None = None):
        super().__init__()
        self.package, self.skip = package, frozenset(skip)
        self.module_of = dict(module_of or {})
        self._complete = False

    @functools.cached_property
    def modules(self) -> list[str]:
        """Names of the package's modules that may declare classes (listed once, no import)."""
        pkg = importlib.import_module(self.package)
        return sorted(m.name for m in pkgutil.iter_modules(pkg.__path__)
                      if m.name not in self.skip)

    def load_all(self) -> None:
        """Import every module of the package (each registers its classes)."""
        if not self._complete:
            for name in self.modules:
                importlib.import_module(f"{self.package}.{name}")
            self._complete = True

    def _load(self, kind: Any) -> None:
        if dict.__contains__(self, kind) or self._complete:
            return
        name = self.module_of.get(kind, kind)
        if isinstance(name, str) and name in self.modules:
            importlib.import_module(f"{self.package}.{name}")
        if not dict.__contains__(self, kind):
            self.load_all()  # a kind declared elsewhere, or none: look everywhere

    def __getitem__(self, kind: Any) -> Any:
        self._load(kind)
        return dict.__getitem__(self, kind)

    def get(self, kind: Any, default: Any = None) -> Any:
        self._load(kind)
        return dict.get(self, kind, default)

    def __contains__(self, kind: object) -> bool:
        self._load(kind)
        return dict.__contains__(self, kind)

    def __iter__(self) -> Iterator:
        self.load_all()
        return dict.__iter__(self)

    def __len__(self) -> int:
        self.load_all()
        return dict.__len__(self)

    def keys(self):  # type: ignore[override]
        self.load_all()
        return dict.keys(self)

    def values(self):  # type: ignore[override]
        self.load_all()
        return dict.values(self)

    def items(self):  # type: ignore[override]
        self.load_all()
        return dict.items(self)


def register(registry: dict[str, T], cls: T, what: str) -> None:
    """Add ``cls`` to ``registry`` under ``cls.kind``; ``TypeError`` if the kind is taken.

    ``what`` names the kind in the message (``"shape kind"``, ``"light type"``). It reads
    and writes the plain mapping: registering imports nothing.
    """
    kind = cls.kind
    if dict.__contains__(registry, kind):
        raise TypeError(f"{what} {kind!r} is declared twice "
                        f"({dict.__getitem__(registry, kind).__module__}, {cls.__module__})")
    dict.__setitem__(registry, kind, cls)
