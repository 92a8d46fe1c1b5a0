"""Render a translated scene in a fresh child process (the Cycles and LuxCore adapters).

Both production renderers bring their own native libraries into the process: pyluxcore
loads TBB's ``libtbbmalloc_proxy`` (it replaces ``malloc``; a process that then imports
``scipy.stats`` aborts with ``free(): invalid pointer``), and a process that imported
``bpy`` aborts when it later loads some of scipy's extension modules (both measured with
bpy 5.0.1, pyluxcore 2.11.2 and scipy 1.x). So each render runs in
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


def child_main(render: Callable[..., np.ndarray], argv: list[str]) -> int:
    """The child's side: unpickle ``argv[0]``, render, save the image to ``argv[1]``."""
    job = pickle.loads(Path(argv[0]).read_bytes())
    np.save(argv[1], render(*job))
    return 0
