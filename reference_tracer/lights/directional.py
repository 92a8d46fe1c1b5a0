"""Directional light: ``L = L·max(0, N·L̂)``, ``L̂ = −ô/|ô|``, no attenuation (formula sheet §5)."""

from __future__ import annotations

import numpy as np

from ..fields import Table
from ..vec import column, normalize
from .base import Illumination, Light, single


class DirectionalLight(Light):
    """A light infinitely far away, travelling along ``direction``."""

    kind = "directional"

    def __init__(self, direction, color, shadows: bool = True):
        self.direction = normalize(column(direction))
        self.color = np.asarray(color, dtype=np.float64)
        self.casts_shadows = shadows

    @classmethod
    def from_table(cls, t: Table) -> DirectionalLight:
        return cls(t.vector("direction", nonzero=True), t.color("color", [1.0, 1.0, 1.0]),
                   t.boolean("shadows", True))

    def illuminate(self, p: np.ndarray) -> list[Illumination]:
        n = p.shape[1]
        wi = np.broadcast_to(-self.direction, (3, n))
        return [single(wi, np.ones(n), np.full(n, np.inf) if self.casts_shadows else None)]
