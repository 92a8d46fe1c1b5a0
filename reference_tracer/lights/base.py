"""What a light gives a batch of shading points.

A light answers ``illuminate(p)`` with a list of :class:`Illumination` records, one
per light point it shades from. A point light gives one; the chapter's multi-point
sources give N, each weighted 1/N (formula sheet §10); POV-Ray's area-light grid gives
one record shaded from the centre whose visibility averages many shadow rays.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class ShadowTarget:
    """One shadow ray per shading point: direction toward the light point and length."""

    wi: np.ndarray  # (3, N) unit, surface -> light point
    t_max: np.ndarray  # (N,) distance to the light point (inf for directional light)
    weight: float = 1.0  # share of this ray in the visibility average


@dataclass
class Illumination:
    """Light arriving at N shading points from one light point.

    The incident light is ``color · factor · V`` with ``V`` the weighted visibility of
    ``shadows`` (product of filters along each shadow ray, formula sheet §2); no
    shadow targets means the light is shadowless.
    """

    wi: np.ndarray  # (3, N) unit, surface -> light (shading direction)
    factor: np.ndarray  # (N,) attenuation × profile × sample weight
    shadows: list[ShadowTarget] = field(default_factory=list)


class Light:
    """Base class of the direct lights (ambient light is a scene constant, not a Light)."""

    kind = "light"
    color: np.ndarray  # (3,)
    casts_shadows: bool = True

    def illuminate(self, p: np.ndarray) -> list[Illumination]:  # pragma: no cover
        raise NotImplementedError

    @property
    def shadow_rays_per_point(self) -> int:
        """Shadow rays this light costs per shading point it lights."""
        return 1 if self.casts_shadows else 0
