"""POV-Ray 3.7 behind the protocol: ``render`` only, through the project's exporter.

``render(scene_path, width, height)`` reads the scene, exports it to SDL with the
reference tracer's exporter (exact subset only) and runs POV-Ray headless
(``-D -A +WT1 +FN16 File_Gamma=1.0``: no display, no antialiasing, one thread, 16-bit
linear PNG), both through :mod:`.reference_povray`, and returns the decoded linear
image. A scene outside the exact subset raises :class:`~optics_checks.protocol.SkipCheck`
with the exporter's reason, so the check is reported *skipped*, not failed; so does a
missing ``povray`` executable (with the install hint).

Declarations (read by the render-level checks):

* ``conventions = {"shadow_filter": "surface"}``: POV-Ray filters shadow rays once per
  surface crossing (docs/povray-semantics.md §5);
* ``render_quantum = 1/65535``: values come from a 16-bit PNG, rounded to the nearest step.
"""

from __future__ import annotations

import numpy as np

from ..protocol import SkipCheck
from . import reference_povray as bridge


class PovrayAdapter:
    """POV-Ray 3.7 as an :class:`optics_checks.protocol.Implementation` (``render`` and its
    own 16-bit file, ``render_png``)."""

    name = "povray"
    dtype = np.float64
    conventions = {"shadow_filter": "surface"}
    render_quantum = 1.0 / 65535.0
    #: Where POV-Ray's rules differ from the chapter's (checks skip with the reason).
    render_limits = {"overlapping_solids": (
        "POV-Ray's interior list follows other rules than the chapter's media stack where "
        "solids overlap or touch (measured in render_media_overlap: every pixel of the "
        "overlap scene lit, as if leaving B inside A changed no index; the touching scene "
        "lit only where n_A sin θ0 < 1, a ray leaving A passing through air into B)")}

    def render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        """Linear (H, W, 3) image of the scene rendered by POV-Ray.

        Raises
        ------
        SkipCheck
            When the scene has no exact POV-Ray export (the exporter's reason) or when
            POV-Ray is not installed.
        """
        if not bridge.povray_available():
            raise SkipCheck(bridge.install_hint())
        return bridge.render_sdl(bridge.export_sdl(scene_path, width, height), width, height)

    def render_png(self, scene_path: str, width: int, height: int, path: str) -> None:
        """POV-Ray's own output file of the scene (``+FN16 File_Gamma=1.0``), unread."""
        if not bridge.povray_available():
            raise SkipCheck(bridge.install_hint())
        bridge.write_sdl_png(bridge.export_sdl(scene_path, width, height), width, height, path)
