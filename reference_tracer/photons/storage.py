"""The photon map: stored caustic photons in a k-d tree (docs/caustics.md §4).

:func:`build_photon_map` shoots ``count`` photons at every target from every light
(:mod:`.emission`), traces them (:mod:`.tracing`) and keeps the stored ones as
row arrays with a :class:`scipy.spatial.cKDTree` over their positions. It also keeps
the flux bookkeeping the energy test reads: the base power emitted toward each target
and the stored power by number of specular events.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from ..fields import SceneError
from ..world import World
from .emission import emit
from .settings import MAX_STORED, PhotonSettings
from .tracing import Tracer


@dataclass
class PhotonMap:
    """Stored photons (rows) and their tree.

    Attributes
    ----------
    position, direction, power : ndarray, shape (N, 3)
        Where each photon landed, its unit incoming direction and its flux.
    bounces : ndarray of int, shape (N,)
        Specular events on its path.
    emitted : ndarray, shape (3,)
        Flux emitted toward the targets (sum of the base powers).
    settings : PhotonSettings
    """

    position: np.ndarray
    direction: np.ndarray
    power: np.ndarray
    bounces: np.ndarray
    emitted: np.ndarray
    settings: PhotonSettings
    tree: cKDTree = field(init=False, repr=False)

    def __post_init__(self) -> None:
        pos = self.position if self.position.size else np.zeros((0, 3))
        # A fixed-radius gather sorts its photon pairs (estimate._fixed), so it does not
        # depend on the tree's shape: the unbalanced, non-compact tree builds in half the
        # time (0.51 s against 1.0 s for 1.3 M photons) and queries as fast. The k-nearest
        # gather keeps the balanced tree, which orders its equally distant photons.
        fixed = not self.settings.gather
        self.tree = cKDTree(pos, balanced_tree=not fixed, compact_nodes=not fixed)

    @property
    def size(self) -> int:
        return self.bounces.shape[0]

    def stored_flux(self, bounces: int | None = None) -> np.ndarray:
        """Total stored flux (3,), of all photons or of those with ``bounces`` events."""
        sel = slice(None) if bounces is None else self.bounces == bounces
        return self.power[sel].sum(axis=0)


def _reach(world: World) -> float:
    """A distance from the origin beyond which no bounded object lies."""
    r = 0.0
    for o in world.scene.objects:
        bs = o.shape.bounding_sphere()
        if bs is not None:
            r = max(r, float(np.linalg.norm(bs.centre)) + float(bs.radius))
    return r


def build_photon_map(world: World, settings: PhotonSettings, filter_mode: str) -> PhotonMap:
    """Shoot, trace and store the photons of a scene (deterministic for ``settings.seed``)."""
    tracer = Tracer(world, settings, filter_mode)
    parts = []
    stored = 0
    emitted = np.zeros(3)
    reach = 2.0 * _reach(world)
    for li, light in enumerate(world.scene.lights):
        att = getattr(light, "attenuation", None)
        for target in settings.targets:
            bs = world.scene.objects[target].shape.bounding_sphere()
            centre = np.asarray(bs.centre, dtype=np.float64).reshape(3)
            radius = float(bs.radius) * (1.0 + 1e-9)
            rng = np.random.default_rng(np.random.SeedSequence([settings.seed, li, target]))
            for em in emit(light, centre, radius, settings.count, reach + radius, rng):
                emitted += em.base.sum(axis=1)
                parts += (new := tracer.trace(em, att, target))
                stored += sum(p.bounces.size for p in new)
                if stored > MAX_STORED:
                    raise SceneError(f"photons: more than {MAX_STORED:,} photons stored (after "
                                     f"{stored:,}); lower count or max_bounces, or raise "
                                     "min_weight")
    if parts:
        cat = [np.concatenate([getattr(p, k) for p in parts]) for k in
               ("position", "direction", "power", "bounces")]
    else:
        cat = [np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, dtype=np.int64)]
    return PhotonMap(*cat, emitted=emitted, settings=settings)
