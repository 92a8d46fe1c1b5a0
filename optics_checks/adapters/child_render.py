"""Render a translated scene in a fresh child process (the Cycles and LuxCore adapters).

Both production renderers bring their own native libraries into the process. pyluxcore
loads TBB's ``libtbbmalloc_proxy``, which replaces ``malloc``: ``python -c "import
pyluxcore; import scipy.stats"`` aborts with ``free(): invalid pointer`` (pyluxcore 2.11.2,
measured). ``bpy`` and scipy coexist as far as measured, but Blender keeps global state
between renders and prints to file descriptor 1, so Cycles gets the same isolation, at
the cost of Blender's start-up (about 2 s) per render. So each render runs in
``python -m <module> JOB OUT``, which imports numpy and the renderer only; the module's
``__main__`` block calls :func:`child_main` with its in-process render function.

The child may run in **another Python**: ``bpy`` 5.0.1 requires numpy < 2, and the tracer
and the suite need numpy >= 2 (its float32 promotion rules keep a float32 render float32,
and the image digests are numpy 2's), so the production renderers live in a virtual
environment of their own (``scripts/test.sh`` makes ``.venv-peers``, docs/peers.md). The
child's interpreter is this one when it has the renderer's package, else the one named by
:data:`PEER_PYTHON` in the environment.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import pickle
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import safe_io

from .scene_translation import RENDER_LIMITS, translate

#: Environment variable naming a Python that has ``bpy`` / ``pyluxcore`` (and this
#: project) installed, used when this interpreter lacks them.
PEER_PYTHON = "OPTICS_CHECKS_PEER_PYTHON"


@functools.cache
def _version_in(python: str, package: str) -> str | None:
    """``package``'s installed version in interpreter ``python`` (None: not installed)."""
    code = ("import importlib.metadata as m, sys\n"
            "try: print(m.version(sys.argv[1]))\n"
            "except m.PackageNotFoundError: sys.exit(3)")
    try:
        proc = subprocess.run([python, "-c", code, package], capture_output=True, text=True,
                              check=False, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return proc.stdout.strip() if proc.returncode == 0 else None


def peer_python(package: str) -> tuple[str, str]:
    """``(interpreter, version)`` that renders with ``package``: this one if it has it, else
    the one :data:`PEER_PYTHON` names.

    Raises
    ------
    ImportError
        When neither has it, saying how to install it.
    """
    if importlib.util.find_spec(package) is not None:
        from importlib.metadata import version

        return sys.executable, version(package)
    other = os.environ.get(PEER_PYTHON, "")
    found = _version_in(other, package) if other else None
    if found is None:
        where = f"nor in {PEER_PYTHON}={other!r}" if other else f"and {PEER_PYTHON} is not set"
        raise ImportError(f"{package} is not installed in this Python {where}; install the "
                          f"extra in a virtual environment of its own (it pins numpy < 2 for "
                          f"bpy) and name its python in {PEER_PYTHON} (docs/peers.md)")
    return other, found


def render_in_child(module: str, *job: Any, package: str) -> np.ndarray:
    """The image ``module``'s child returns for ``job`` (pickled arguments of its render),
    run by the interpreter that has ``package`` (:func:`peer_python`)."""
    python, _ = peer_python(package)
    with tempfile.TemporaryDirectory(prefix="optics-peer-") as tmp:
        job_path, out = Path(tmp) / "job.pickle", Path(tmp) / "image.npy"
        job_path.write_bytes(pickle.dumps(job))
        proc = subprocess.run([python, "-m", module, str(job_path), str(out)],
                              capture_output=True, text=True, check=False)
        if proc.returncode != 0 or not out.exists():
            tail = (proc.stderr.strip().splitlines() or ["no message"])[-1]
            raise RuntimeError(f"the render process of {module} failed "
                               f"(status {proc.returncode}): {tail}")
        return np.load(out)


class ChildRenderedPeer:
    """The shared body of the Cycles and LuxCore adapters (``render`` only).

    ``render`` translates the scene (:func:`.scene_translation.translate`) and renders it
    in a child ``python -m`` :attr:`module`; the renderer never loads into this process,
    not even to read its version (from the package metadata of :attr:`package`).
    Subclasses set ``module``, ``package``, ``label``, ``extra``, ``render_spp`` and
    ``render_seed``, and may add arguments to the child's job with :meth:`job`.
    """

    dtype = np.float32
    render_limits = RENDER_LIMITS
    module = package = label = extra = ""
    render_spp = 0
    render_seed = 0

    def __init__(self) -> None:
        try:
            _, found = peer_python(self.package)
        except ImportError as exc:
            raise ImportError(f"the {self.extra} adapter needs {self.package} (the extra "
                              f"[{self.extra}]): {exc}") from None
        self.name = f"{self.label} {found}"

    def job(self) -> tuple[Any, ...]:
        """The child's arguments after the translation: samples per pixel and seed."""
        return int(self.render_spp), int(self.render_seed)

    def render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        """Linear (H, W, 3) image of a scene file, rendered in a child process.

        Raises
        ------
        Inexpressible
            For a feature outside :mod:`.scene_translation`'s subset (a skip, with the reason).
        """
        from ..scenes import read_scene

        tr = translate(read_scene(scene_path), width, height)
        return render_in_child(self.module, tr, *self.job(), package=self.package)


def child_main(render: Callable[..., np.ndarray], argv: list[str]) -> int:
    """The child's side: unpickle ``argv[0]``, render, save the image to ``argv[1]``."""
    # the job file this process's parent wrote (a pickle: never a user's file)
    job = pickle.loads(safe_io.read_bytes(argv[0], "render job", max_bytes=1 << 30))
    np.save(argv[1], render(*job))
    return 0
