"""The modules hypothesis draws its local constants from: every project module, imported
before the first test by ``conftest.pytest_collection_finish``."""

from __future__ import annotations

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
