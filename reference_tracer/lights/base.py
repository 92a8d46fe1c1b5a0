"""What a light gives a batch of shading points: light samples, in one layout.

**Layout** (the one definition; everything else refers here). For M shading points, a
light's :meth:`Light.illuminate` yields :class:`Illumination` records one at a time,
each covering k light points: per-sample arrays have shape ``(k, M)`` (axis 0 the
light point, axis 1 the shading point) and vectors ``(3, k, M)``. A record's shadow
rays come in :class:`ShadowTarget` batches of R rays per sample: ``(R, k, M)`` and
``(3, R, k, M)``. Flattened in C order, sample ``(j, i)`` is entry ``j·M + i`` and
ray ``(r, j, i)`` is ``r·k·M + j·M + i``.

A point light gives one record with k = 1; the chapter's multi-point sources give
their N points (each weighted 1/N, docs/chapter-formulas.md §10) in records of
:data:`POINTS_PER_RECORD`, so each shadow-ray query is one large batch; POV-Ray's
area-light grid gives one record (k = 1) shaded from the centre whose visibility
averages the grid's shadow rays, R = :data:`POINTS_PER_RECORD` per target. Records
and targets are produced lazily, so memory is set by k·M, never by the number of
light points. Chunks have a fixed size (not one that depends on M), so per-pixel sums
happen in the same order whatever the tiling: images stay bit-identical.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..registry import Registry, register

if TYPE_CHECKING:
    from ..povray.export import SdlWriter

#: Light points per :class:`Illumination` record (and per shadow-ray batch).
POINTS_PER_RECORD = 16

#: scene ``type`` -> light class; filled by :meth:`Light.__init_subclass__` for every
#: class that declares its scene fields (a ``from_table`` classmethod). A light lives in
#: the module named by its type, except the multi-point sources of ``area``; the module
#: is imported when the type is first looked up (:class:`reference_tracer.registry.Registry`).
LIGHTS: Registry = Registry("reference_tracer.lights", skip={"base", "attenuation"},
                            module_of={"sphere": "area", "tube": "area", "window": "area"})


@dataclass
class ShadowTarget:
    """R shadow rays per light sample (layout in the module doc).

    ``wi`` (3, R, k, M) unit vectors toward the points the rays aim at, ``t_max``
    (R, k, M) their distances (inf for a directional light), ``weight`` a float or an
    (R,) array: each ray's share in the sample's visibility average.
    """

    wi: np.ndarray
    t_max: np.ndarray
    weight: float | np.ndarray = 1.0

    @property
    def rays_per_sample(self) -> int:
        return self.wi.shape[1]


@dataclass
class Illumination:
    """Light arriving at M shading points from k light points.

    The incident light is ``color · factor · V`` with ``V`` the weighted visibility of
    ``shadows`` (product of filters along each shadow ray, docs/chapter-formulas.md §2); no
    shadow targets means the light is shadowless. ``shadows`` is a sized iterable
    (its targets may be built only when iterated).
    """

    wi: np.ndarray  # (3, k, M) unit, surface -> light (shading direction)
    factor: np.ndarray  # (k, M) attenuation × profile × sample weight
    shadows: Iterable[ShadowTarget] = ()

    @property
    def one_ray_each(self) -> bool:
        """Visibility is one unit-weight shadow ray per sample (1 where none is traced)."""
        s = self.shadows
        return (isinstance(s, list | tuple) and len(s) == 1 and s[0].rays_per_sample == 1
                and np.isscalar(s[0].weight) and s[0].weight == 1.0)


def single(wi: np.ndarray, factor: np.ndarray, t_max: np.ndarray | None) -> Illumination:
    """The record of one light point: ``wi`` (3, M), ``factor`` (M,) and, for a light
    casting shadows, the distances ``t_max`` (M,) of its one shadow ray per point."""
    shadows = [] if t_max is None else [ShadowTarget(wi[:, None, None, :], t_max[None, None, :])]
    return Illumination(wi[:, None, :], factor[None, :], shadows)


class Light:
    """Base class of the lights of a scene file's ``[[lights]]``.

    A light module declares its scene ``type`` (``kind``), its fields (the classmethod
    ``from_table(t)``, which validates them through :class:`~reference_tracer.fields.Table`
    and registers the class in :data:`LIGHTS`) and its POV-Ray mapping (``povray``).
    """

    kind = "light"
    color: np.ndarray  # (3,)
    casts_shadows: bool = True

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "from_table" in vars(cls):
            register(LIGHTS, cls, "light type")

    def povray(self, sdl: SdlWriter, where: str, shadowless: str,
               look: np.ndarray) -> list[str]:
        """POV-Ray ``light_source`` lines (docs/povray-semantics.md §4).

        ``where`` names the light in messages, ``shadowless`` is the keyword to append
        (or ""), ``look`` the camera's look-at point (reference distance of fades).
        """
        sdl.unsupported(f"{where}: light kind {self.kind!r} has no POV-Ray export")
        return []

    def illuminate(self, p: np.ndarray) -> Iterable[Illumination]:  # pragma: no cover
        """The light's samples at shading points ``p`` (3, M), record by record."""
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
