"""Ambient light: the scene's constant term ``S_a·ambient`` (docs/chapter-formulas.md §3).

Several ``type = "ambient"`` entries add up. The scene loader folds them into
:attr:`reference_tracer.scene.Scene.ambient`; they never reach the integrator's light
list, and the exporter writes the sum as POV-Ray's ``ambient_light``.
"""

from __future__ import annotations

import numpy as np

from ..fields import Table
from .base import Light


class AmbientLight(Light):
    """A constant ambient colour; casts no shadow and lights no point directly."""

    kind = "ambient"
    casts_shadows = False

    def __init__(self, color):
        self.color = np.asarray(color, dtype=np.float64)

    @classmethod
    def from_table(cls, t: Table) -> AmbientLight:
        return cls(t.color("color", [1.0, 1.0, 1.0]))
