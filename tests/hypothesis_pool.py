"""The modules hypothesis draws its local constants from: every project module, imported
before the first test by ``conftest.pytest_collection_finish``."""

from __future__ import annotations

import functools
import pkgutil
from pathlib import Path

#: The project's packages, whose modules hypothesis reads constants from.
PROJECT_PACKAGES = ("optics_checks", "reference_tracer", "safe_io", "benchmarks")


def project_modules() -> list[str]:
    """Every importable module of :data:`PROJECT_PACKAGES`, sorted (a ``__main__`` runs
    its command when imported, so none is listed)."""
    root = Path(__file__).resolve().parent.parent
    names = []
    for pkg in PROJECT_PACKAGES:
        if not (root / pkg / "__init__.py").is_file():  # a copy of the conftest elsewhere
            continue
        names.append(pkg)
        for info in pkgutil.walk_packages([str(root / pkg)], prefix=pkg + "."):
            if info.name.rsplit(".", 1)[-1] != "__main__":
                names.append(info.name)
    return sorted(names)


@functools.cache
def temporary_roots() -> tuple[Path, ...]:
    """The temporary directory tests write modules under (resolved once a process)."""
    import tempfile

    return (Path(tempfile.gettempdir()).resolve(),)


@functools.cache
def kept_roots() -> tuple[Path, ...]:
    """Where the modules of the project and of its environment live (the checkout, the
    interpreter's prefixes, ``site-packages``): never dropped, wherever the checkout or
    the virtual environment sits, a temporary directory included."""
    import site
    import sys

    places = [Path(__file__).resolve().parent.parent, *map(Path, (
        sys.prefix, sys.base_prefix, sys.exec_prefix, *site.getsitepackages()))]
    return tuple(p.resolve() for p in places)


def is_temporary(module: object, roots: tuple[Path, ...],
                 kept: tuple[Path, ...] = ()) -> bool:
    """Whether ``module`` was loaded from a file under one of ``roots`` (temporary
    directories) and none of ``kept``: a module a test wrote and imported, which
    hypothesis would take for local code."""
    file = getattr(module, "__file__", None)
    if not isinstance(file, str):
        return False
    path = Path(file).resolve()
    return (any(path.is_relative_to(r) for r in roots)
            and not any(path.is_relative_to(k) for k in kept))


def drop_temporary_modules(before: set[str], roots: tuple[Path, ...],
                           kept: tuple[Path, ...] = ()) -> list[str]:
    """Remove from ``sys.modules`` the modules imported since ``before`` (a set of names)
    from under ``roots`` and not under ``kept``; return their names, sorted.

    Hypothesis scans ``sys.modules`` for new local modules at a draw, when its length has
    changed, and adds their constants for the rest of the process. A module a test wrote
    into a temporary directory and imported would so change the examples of the
    derandomized tests after it in its worker. Removed before the next test's first draw,
    it is never scanned (the length is back to what it was).
    """
    import sys

    gone = sorted(name for name, mod in list(sys.modules.items())
                  if name not in before and is_temporary(mod, roots, kept))
    for name in gone:
        del sys.modules[name]
    return gone
