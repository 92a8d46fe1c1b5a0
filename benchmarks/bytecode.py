"""Byte-compile the tracer before it is timed, as an installed package is.

``pip install`` writes every module's ``.pyc``; an editable install writes them on first
import, unless the environment sets ``PYTHONDONTWRITEBYTECODE`` (as some sandboxes and
CI images do). Then every tracer process compiles each of its modules from source again:
0.26 s instead of 0.17 s for a 1×1 render on the development machine, a start-up cost
that no installed copy pays and POV-Ray's compiled binary never has. The benchmarks
compile the package once, up front, so both renderers start as installed programs.
"""

from __future__ import annotations

import compileall
from pathlib import Path


def byte_compile() -> Path:
    """Write the ``.pyc`` files of the imported ``reference_tracer`` package; its path."""
    import reference_tracer

    root = Path(reference_tracer.__file__).resolve().parent
    if not compileall.compile_dir(str(root), quiet=1):
        raise RuntimeError(f"could not byte-compile {root}")
    return root
