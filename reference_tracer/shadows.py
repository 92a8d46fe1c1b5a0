"""Visibility of a light's samples from a batch of hits: shadow rays, and what needs none.

:class:`Visibility` is the one door between shading and shadow rays. Built once per
light and batch of hits, it decides which objects may shadow which hits
(:meth:`World.occluder_masks`: cones toward the light that meet no object, shapes that
cannot shadow their own points whose rays leave them outward, solids a ray surely leaves
once, whose filter is then applied without their roots); called per
:class:`~reference_tracer.lights.base.Illumination` record, it traces the remaining
shadow rays (:meth:`World.transmittance`) and returns the visibility of each sample.
Which side a hit's rays leave on is known for every ray of a light shaded along its
samples (the side the normal faces), and for POV-Ray's centre-shaded grid where the
whole light lies on one side of the tangent plane. Culling never changes a pixel (a test
renders with and without it and requires the same image). A world without it
(``World.shadow_culling`` off: a BVH, whose pairs do that work, or POV-Ray's tolerances)
traces every shadow ray.
"""

from __future__ import annotations

import numpy as np

from . import precision
from .hits import Hits
from .lights.base import Illumination, Light, ShadowTarget
from .rays import shadow_end, spawn
from .shapes.base import clear_separated
from .stats import RenderStats
from .vec import cols, dot, norm, rgb, set_cols
from .world import World


class Visibility:
    """Shadow-ray visibility of one light's samples at ``hits`` (see module doc)."""

    def __init__(self, world: World, light: Light, hits: Hits, filter_mode: str,
                 stats: RenderStats):
        self.world, self.hits, self.filter_mode, self.stats = world, hits, filter_mode, stats
        self.masks: list[np.ndarray | None] | None = None
        self.crossed: list[np.ndarray | None] | None = None  # solids surely left once
        self._tiled: np.ndarray | None = None  # see _hit_of
        bounds = light.bounds()
        # Which side of each hit's surface its shadow rays leave on (+1 along the outward
        # normal, −1 against it, 0 unknown): a lit sample (N·L̂ > 0) leaves on the side N
        # faces, so with many shadow rays per hit they all start from one offset point,
        # spawned once; for POV-Ray's centre-shaded grid, where the whole light lies.
        self.origin = None
        self.side: np.ndarray | None = None
        follow = light.shadow_rays_follow_shading
        if light.casts_shadows and follow and light.shadow_rays_per_point > 1:
            self.origin = hits.lit_origin
        elif light.casts_shadows and not follow and bounds is not None:
            self.side = _light_side(hits, *bounds)
        if (light.casts_shadows and bounds is not None and bounds[1] > 0.0
                and world.shadow_culling):
            side = np.where(hits.front, 1, -1).astype(np.int8) if follow else self.side
            self.masks, self.crossed = world.occluder_masks(
                hits.point, *bounds, own=hits.obj, side=side)
            clear_separated(world.shapes, self.masks, hits, self.origin, self.side, *bounds)
        # Hits whose cone toward the light meets no object need no shadow ray at all;
        # their visibility is 1, or the filters of the solids they surely leave
        # (``fixed``, multiplied in the order transmittance would use: the same bits)
        self.needed: np.ndarray | None = None
        self.fixed: np.ndarray | None = None
        if self.crossed is not None and any(c is not None for c in self.crossed):
            self.fixed = world.crossed_filters(self.crossed)
        if self.masks is not None and all(mk is not None for mk in self.masks):
            self.needed = np.zeros(hits.size, dtype=bool)
            for mk in self.masks:
                self.needed |= mk

    def __call__(self, ill: Illumination, lit: np.ndarray) -> np.ndarray | None:
        """Visibility ``(C, k, M)`` of record ``ill`` at its ``lit`` samples (k, M).

        Unlit samples get 1 (they are not shaded). ``C`` is 1 when no shadow ray crossed
        a coloured filter (the row is every channel's value), else 3. None when it is 1
        everywhere: a shadowless light, an empty scene, or no shadow ray needed.
        """
        if not ill.shadows or not self.world.shapes:
            return None
        k, m = lit.shape
        act = np.flatnonzero(lit)
        ma = self._hit_of(k)  # the hit of each sample (layout: lights/base.py)
        if act.size < ma.size:
            ma = ma[act]
        v = self._traced(ill, act, ma)
        if v is None:
            return None
        if act.size == k * m:  # every sample lit: no unlit ones to set to 1
            return v.reshape(v.shape[0], k, m)
        vis = np.ones((v.shape[0], k * m), dtype=self.hits.point.dtype)
        set_cols(vis, act, v)
        return vis.reshape(v.shape[0], k, m)

    def _hit_of(self, k: int) -> np.ndarray:
        """Hit index of each of the k·M samples of a record (``j·M + i`` → i), kept."""
        if self._tiled is None or self._tiled.size != k * self.hits.size:
            self._tiled = np.tile(np.arange(self.hits.size), k)
        return self._tiled

    def _traced(self, ill: Illumination, act: np.ndarray, ma: np.ndarray) -> np.ndarray | None:
        """Weighted transmittance ``(C, A)`` of the active samples, summed over each
        sample's shadow rays in ray order (None: one unit ray each, none needed)."""
        needed = None if self.needed is None else self.needed[ma]
        if needed is not None and not needed.any() and ill.one_ray_each:
            return None if self.fixed is None else cols(self.fixed, ma)
        vis = None
        for target in ill.shadows:
            tr = self._target(target, ill.factor.size, act, ma, needed)
            if vis is None and target.rays_per_sample == 1:
                vis = tr  # one ray per sample: its transmittance is the sum
                continue
            # summed in ray order, after the targets before: an explicit loop, since
            # numpy sums an axis pairwise when it is the only one (a single sample)
            rays = tr.reshape(tr.shape[0], target.rays_per_sample, act.size)
            first = 0
            if vis is None:
                vis, first = rays[:, 0].copy(), 1
            elif vis.shape[0] < rays.shape[0]:
                vis = rgb(vis)
            for r in range(first, target.rays_per_sample):
                vis += rays[:, r]
        return vis

    def _target(self, target: ShadowTarget, n_samples: int, act: np.ndarray, ma: np.ndarray,
                needed: np.ndarray | None) -> np.ndarray:
        """Weighted transmittance ``(C, R·A)`` of one target's rays from the active samples
        (C = 1 while no coloured filter is crossed, World.transmittance)."""
        reps, n_act = target.rays_per_sample, act.size
        rays = (np.arange(reps)[:, None] * n_samples + act[None, :]).ravel()
        sub = _needed_rays(needed, reps, rays.size)  # None: every ray
        tr = self._untraced(sub, rays.size, ma, reps)
        if sub is None or sub.size:
            rs = rays if sub is None else rays[sub]
            every = sub is None and n_act == n_samples  # rs is 0, 1, 2, ...: no gathers
            wi = target.wi.reshape(3, -1) if every else cols(target.wi.reshape(3, -1), rs)
            t_max = target.t_max.reshape(-1) if every else target.t_max.reshape(-1)[rs]
            pts = _hit_of_ray(ma, reps, rays.size, sub)
            t = self.world.transmittance(self._origins(wi, pts), wi, t_max * shadow_end(t_max),
                                         self.filter_mode, *self._culling(pts))
            tr = t if sub is None else _scatter(tr, sub, t)
            self.stats.shadow_rays += rs.size
        w = target.weight
        if not (np.isscalar(w) and w == 1.0):
            tr = tr * (w if np.isscalar(w) else np.repeat(np.asarray(w), n_act))
        return tr

    def _untraced(self, sub: np.ndarray | None, n: int, ma: np.ndarray,
                  reps: int) -> np.ndarray | None:
        """Transmittance of the n rays before the needed ones are traced: 1, or the
        filters of the solids they surely leave (None when every ray is traced)."""
        if sub is None:
            return None
        if self.fixed is None:
            return np.ones((1, n), dtype=self.hits.point.dtype)
        return np.tile(cols(self.fixed, ma), reps)

    def _origins(self, wi: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """Spawned origins of shadow rays ``wi`` from hits ``pts``."""
        if self.origin is not None:
            return cols(self.origin, pts)
        if pts.size > 2 * self.hits.size:  # several rays per hit: offsets once
            return self.hits.spawn_many(wi, pts, None if self.side is None else self.side[pts])
        h = self.hits
        return spawn(cols(h.point, pts), cols(h.normal, pts), wi, h.magnitude[pts])

    def _culling(self, pts: np.ndarray) -> tuple[list | None, list | None]:
        """The occluder masks and surely-crossed masks at the hits ``pts`` of the rays."""
        def at(masks):
            return None if masks is None else [None if mk is None else mk[pts] for mk in masks]

        return at(self.masks), at(self.crossed)


def _needed_rays(needed: np.ndarray | None, reps: int, n: int) -> np.ndarray | None:
    """Indices of the n rays (``reps`` per active sample) that need tracing; None: all."""
    if needed is None:
        return None
    sub = np.flatnonzero(needed if reps == 1 else np.tile(needed, reps))
    return None if sub.size == n else sub


def _hit_of_ray(ma: np.ndarray, reps: int, n: int, sub: np.ndarray | None) -> np.ndarray:
    """Hit index of each traced ray (ray j of ``reps`` per sample is sample ``j % A``)."""
    if reps == 1:  # ray j is active sample j
        return ma if sub is None else ma[sub]
    return ma[np.arange(n) % ma.size if sub is None else sub % ma.size]


def _scatter(tr: np.ndarray, sub: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``tr`` with the traced transmittances ``t`` written at ``sub`` (three rows if
    ``t`` has them)."""
    if tr.shape[0] < t.shape[0]:
        tr = rgb(tr)
    set_cols(tr, sub, t)
    return tr


def _light_side(hits: Hits, centre: np.ndarray, radius: float) -> np.ndarray:
    """Per hit, +1 when the whole light sphere (centre, radius) is on the side its normal
    points to, −1 when wholly on the other, 0 when it straddles the tangent plane.

    For ±1 every shadow ray of the hit leaves on that side, so its spawned origin is
    known without the ray's direction. The margin, ``max(1e-9, 64ε)`` of the distance
    plus the rounding of the coordinates, is far above the rounding of a ray's ``N·ω``
    (a few ε), so the side found per ray is the same.
    """
    p = hits.point
    eps = precision.of(p).eps
    v = centre - p
    height = dot(hits.normal, v)
    scale = np.max(np.abs(p), axis=0) + float(np.max(np.abs(centre)))
    margin = radius + max(1e-9, 64.0 * eps) * (norm(v) + radius) + 64.0 * eps * scale
    return np.where(height > margin, 1, np.where(height < -margin, -1, 0)).astype(np.int8)
