"""The tracer's POV-Ray bridge (exporter and runner), as the POV-Ray adapter needs it.

POV-Ray reads SDL, not this project's TOML scenes, so :mod:`.povray` converts a scene
with the reference tracer's exporter (``reference_tracer.povray``: the exact subset of
docs/povray-semantics.md §8) and runs POV-Ray with the tracer's one reproducible command
line. Like :mod:`.reference`, this module is a door to ``reference_tracer``: the only
other place in ``optics_checks`` allowed to import it (``tests/test_architecture.py``).
The tracer is imported when a function is called, never when this module is.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from ..files import read_png
from ..protocol import SkipCheck


def povray_available() -> bool:
    """Whether a ``povray`` executable is on the PATH."""
    from reference_tracer.povray import run

    return run.povray_available()


def install_hint() -> str:
    """The one-line message for a missing POV-Ray."""
    from reference_tracer.povray import run

    return run.INSTALL_HINT


def export_sdl(scene_path: str | Path, width: int, height: int,
               approximate: bool = False) -> str:
    """SDL of a scene file at ``width × height``, exact export only (``approximate``: also
    the approximate one, e.g. ``[photons]``; only speed-error's caustic scene asks).

    Raises
    ------
    SkipCheck
        When the scene lies outside the exact subset (the exporter's reasons).
    """
    from reference_tracer.povray import export
    from reference_tracer.scene import load_scene

    scene = load_scene(scene_path)
    scene = dataclasses.replace(
        scene, image=dataclasses.replace(scene.image, width=width, height=height))
    try:
        return export.export_scene(scene, approximate=approximate).sdl
    except export.ExportError as exc:
        raise SkipCheck(f"POV-Ray: scene {Path(scene_path).name} not exported: "
                        f"{'; '.join(exc.problems)}") from None


def write_sdl_png(sdl: str, width: int, height: int, path: str | Path) -> None:
    """Render SDL headless (the command line of :func:`render_sdl`) to the PNG ``path``."""
    from reference_tracer.povray import run

    run.render_sdl(sdl, Path(path), width, height)


def render_sdl(sdl: str, width: int, height: int) -> np.ndarray:
    """Render SDL headless (``-D -A +WT1 +FN16 File_Gamma=1.0``); the linear image (H, W, 3)."""
    from reference_tracer.povray import run

    with tempfile.TemporaryDirectory(prefix="optics_checks_povray_") as tmp:
        png = Path(tmp) / "out.png"
        run.render_sdl(sdl, png, width, height)
        return read_png(png)
