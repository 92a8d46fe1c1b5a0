"""Point light with distance attenuation (docs/chapter-formulas.md §6–§7)."""

from __future__ import annotations

import numpy as np

from ..fields import Table
from ..vec import column, norm
from .attenuation import attenuation, read_attenuation
from .base import Illumination, Light, single


def toward(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors from points ``p`` (3, N) toward ``q`` (3, 1), and the distances."""
    v = q - p
    d = norm(v)
    return v / np.where(d > 0, d, 1.0), d


class PointLight(Light):
    """``L_ponctuelle = A(d)·L·max(0, N·L̂)`` (docs/chapter-formulas.md §7)."""

    kind = "point"

    def __init__(self, position, color, attenuation_coeffs=(1.0, 0.0, 0.0), shadows=True):
        self.position = column(position)
        self.color = np.asarray(color, dtype=np.float64)
        self.attenuation = tuple(float(c) for c in attenuation_coeffs)
        self.casts_shadows = shadows

    @classmethod
    def from_table(cls, t: Table) -> PointLight:
        return cls(t.vector("position"), t.color("color", [1.0, 1.0, 1.0]), read_attenuation(t),
                   t.boolean("shadows", True))

    def bounds(self) -> tuple[np.ndarray, float]:
        return self.position, 0.0

    def povray(self, sdl, where, shadowless, look):
        pos = self.position.reshape(3)
        scale, fade = sdl.fade_at(self.attenuation, where, pos, look)
        return [f"light_source {{ {sdl.vec(pos)} color rgb {sdl.vec(self.color * scale)}"
                f"{fade}{shadowless} }}"]

    def illuminate(self, p: np.ndarray) -> list[Illumination]:
        wi, d = toward(p, self.position)
        return [single(wi, attenuation(self.attenuation, d), d if self.casts_shadows else None)]
