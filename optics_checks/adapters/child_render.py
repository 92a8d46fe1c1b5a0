"""Render a translated scene in a fresh child process (the Cycles and LuxCore adapters).

Both production renderers bring their own native libraries into the process. pyluxcore
loads TBB's ``libtbbmalloc_proxy``, which replaces ``malloc``: ``python -c "import
pyluxcore; import scipy.stats"`` aborts with ``free(): invalid pointer`` (pyluxcore 2.11.2,
measured). ``bpy`` and scipy coexist as far as measured, but Blender keeps global state
between renders and prints to file descriptor 1, so Cycles gets the same isolation, at
the cost of Blender's start-up (about 2 s) per render. So each render runs in
``python -m <module> JOB OUT``, which imports numpy and the renderer only; the module's
``__main__`` block calls :func:`child_main` with its in-process render function.
"""

from __future__ import annotations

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


def render_in_child(module: str, *job: Any) -> np.ndarray:
    """The image ``module``'s child returns for ``job`` (pickled arguments of its render)."""
    with tempfile.TemporaryDirectory(prefix="optics-peer-") as tmp:
        job_path, out = Path(tmp) / "job.pickle", Path(tmp) / "image.npy"
        job_path.write_bytes(pickle.dumps(job))
        proc = subprocess.run([sys.executable, "-m", module, str(job_path), str(out)],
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
        from importlib.metadata import PackageNotFoundError, version

        try:
            self.name = f"{self.label} {version(self.package)}"
        except PackageNotFoundError as exc:
            raise ImportError(f"the {self.extra} adapter needs {self.package}; install it "
                              f"with pip install -e '.[{self.extra}]'") from exc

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
        return render_in_child(self.module, tr, *self.job())


def child_main(render: Callable[..., np.ndarray], argv: list[str]) -> int:
    """The child's side: unpickle ``argv[0]``, render, save the image to ``argv[1]``."""
    # the job file this process's parent wrote (a pickle: never a user's file)
    job = pickle.loads(safe_io.read_bytes(argv[0], "render job", max_bytes=1 << 30))
    np.save(argv[1], render(*job))
    return 0
