"""What a light gives a batch of shading points.

A light answers ``illuminate(p)`` for M shading points with a list of
:class:`Illumination` records. A record may cover k light points at once: its arrays
have length L = k·M, entry ``l`` belonging to shading point ``l % M`` (point-major
layout). A point light gives one record with k = 1; the chapter's multi-point sources
give their N points (each weighted 1/N, docs/chapter-formulas.md §10) in chunks of
:data:`POINTS_PER_RECORD`, so that each shadow-ray query is one large batch; POV-Ray's
area-light grid gives one record shaded from the centre whose visibility averages many
shadow rays. Chunks have a fixed size (not one that depends on M), so per-pixel sums
happen in the same order whatever the tiling: images stay bit-identical.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Light points per :class:`Illumination` record (and per shadow-ray batch).
POINTS_PER_RECORD = 16


@dataclass
class ShadowTarget:
    """R shadow rays per illumination entry: ray ``r`` serves entry ``r % L``.

    ``wi`` (3, R·L) unit vectors toward the light points, ``t_max`` (R·L,) their
    distances (inf for a directional light), ``weight`` a float or (R·L,) array: each
    ray's share in the visibility average.
    """

    wi: np.ndarray
    t_max: np.ndarray
    weight: float | np.ndarray = 1.0


@dataclass
class Illumination:
    """Light arriving at shading points from k light points (L = k·M entries).

    The incident light is ``color · factor · V`` with ``V`` the weighted visibility of
    ``shadows`` (product of filters along each shadow ray, docs/chapter-formulas.md §2); no
    shadow targets means the light is shadowless.
    """

    wi: np.ndarray  # (3, L) unit, surface -> light (shading direction)
    factor: np.ndarray  # (L,) attenuation × profile × sample weight
    shadows: list[ShadowTarget] = field(default_factory=list)


class Light:
    """Base class of the direct lights (ambient light is a scene constant, not a Light)."""

    kind = "light"
    color: np.ndarray  # (3,)
    casts_shadows: bool = True

    def illuminate(self, p: np.ndarray) -> list[Illumination]:  # pragma: no cover
        raise NotImplementedError

    #: Every shadow ray goes along the direction its entry is shaded from, so it leaves
    #: a lit surface outward (False for POV-Ray's grid: shaded from the centre, the
    #: shadow rays to grid points can point below the surface).
    shadow_rays_follow_shading: bool = True

    def bounds(self) -> tuple[np.ndarray, float] | None:
        """Centre ``(3, 1)`` and radius of a sphere holding all light points (None: infinity)."""
        return None

    @property
    def shadow_rays_per_point(self) -> int:
        """Shadow rays this light costs per shading point it lights."""
        return 1 if self.casts_shadows else 0
