"""Directional light: ``L = L·max(0, N·L̂)``, ``L̂ = −ô/|ô|``, no attenuation.

docs/chapter-formulas.md §5.
"""

from __future__ import annotations

import numpy as np

from ..fields import Table
from ..vec import column, normalize
from .base import Illumination, Light, single

#: Distance of POV-Ray's ``parallel`` light location from the look-at point: every shading
#: point and blocker must lie on the near side of the plane through it
#: (docs/povray-semantics.md §4).
PARALLEL_DISTANCE = 1.0e6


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

    def povray(self, sdl, where, shadowless, look):
        d = self.direction.reshape(3)
        p0 = np.asarray(look) - PARALLEL_DISTANCE * d
        # docs/povray-semantics.md §4: parallel, L = -direction everywhere; objects beyond
        # P0's plane cast no shadow
        return [f"light_source {{ {sdl.vec(p0)} color rgb {sdl.vec(self.color)} parallel "
                f"point_at {sdl.vec(p0 + d)}{shadowless} }}"]

    def illuminate(self, p: np.ndarray) -> list[Illumination]:
        n = p.shape[1]
        wi = np.broadcast_to(-self.direction, (3, n))
        t_max = np.full(n, np.inf, dtype=p.dtype) if self.casts_shadows else None
        return [single(wi, np.ones(n, dtype=p.dtype), t_max)]
