"""POV-Ray 3.7 behind the protocol: ``render`` only, through the project's exporter.

``render(scene_path, width, height)`` reads the scene, exports it with
:func:`reference_tracer.povray.export.export_scene` (exact subset only), runs POV-Ray
headless (``-D -A +WT1 +FN16 File_Gamma=1.0``: no display, no antialiasing, one thread,
16-bit linear PNG; :func:`reference_tracer.povray.run.render_sdl`) and returns the decoded
linear image. A scene outside the exact subset raises :class:`~optics_checks.protocol.SkipCheck`
with the exporter's reason, so the check is reported *skipped*, not failed; so does a
missing ``povray`` executable (with the install hint).

Declarations (read by the render-level checks):

* ``conventions = {"shadow_filter": "surface"}``: POV-Ray filters shadow rays once per
  surface crossing (semantics §5);
* ``render_quantum = 1/65535``: values come from a 16-bit PNG, rounded to the nearest step.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from ..protocol import SkipCheck


class PovrayAdapter:
    """POV-Ray 3.7 as an :class:`optics_checks.protocol.Implementation` (``render`` only)."""

    name = "povray"
    dtype = np.float64
    conventions = {"shadow_filter": "surface"}
    render_quantum = 1.0 / 65535.0

    def __init__(self) -> None:
        from reference_tracer.povray import export, run

        self._export, self._run = export, run

    def render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        """Linear (H, W, 3) image of the scene rendered by POV-Ray.

        Raises
        ------
        SkipCheck
            When the scene has no exact POV-Ray export (the exporter's reason) or when
            POV-Ray is not installed.
        """
        from reference_tracer.image import read_png
        from reference_tracer.scene import load_scene

        if not self._run.povray_available():
            raise SkipCheck(self._run.INSTALL_HINT)
        scene = load_scene(scene_path)
        scene = dataclasses.replace(
            scene, image=dataclasses.replace(scene.image, width=width, height=height))
        try:
            sdl = self._export.export_scene(scene).sdl
        except self._export.ExportError as exc:
            raise SkipCheck(f"POV-Ray: scene {Path(scene_path).name} not exported: "
                            f"{'; '.join(exc.problems)}") from None
        with tempfile.TemporaryDirectory(prefix="optics_checks_povray_") as tmp:
            png = Path(tmp) / "out.png"
            self._run.render_sdl(sdl, png, width, height)
            return read_png(png)
