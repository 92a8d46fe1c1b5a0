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
