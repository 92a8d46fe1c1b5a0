"""What the integrator asks of photon mapping: the map, the shadow world, the caustic term."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..hits import Hits
from ..scene import Scene
from ..vec import cols, set_cols
from ..world import World
from .estimate import irradiance
from .storage import PhotonMap, build_photon_map


def photon_map(world: World, scene: Scene) -> PhotonMap:
    """The scene's photon map, traced in ``world``."""
    with np.errstate(**({} if world.dtype == np.float64 else {"all": "ignore"})):
        return build_photon_map(world, scene.photons, scene.filter_mode)


def shadow_world(scene: Scene, world: type[World]) -> World:
    """A world in which the photon targets are opaque, for the direct term's shadow rays:
    light through a target reaches the scene as photons only (docs/caustics.md §6)."""
    targets = set(scene.photons.targets)
    objects = [dataclasses.replace(o, material=dataclasses.replace(o.material, kt=0.0))
               if o.index in targets else o for o in scene.objects]
    return world(dataclasses.replace(scene, objects=objects))


def caustic(pm: PhotonMap, hits: Hits, dtype) -> np.ndarray:
    """``kd·color·E`` (3, M) at the hits, E the photon irradiance (docs/caustics.md §5)."""
    s_d = hits.kd * hits.color
    out = np.zeros(s_d.shape, dtype=dtype)
    diffuse = np.flatnonzero(hits.kd > 0.0)  # only those surfaces show a caustic
    if diffuse.size:
        e = irradiance(pm, cols(hits.point, diffuse), cols(hits.facing, diffuse))
        set_cols(out, diffuse, (cols(s_d, diffuse) * e).astype(dtype))
    return out
