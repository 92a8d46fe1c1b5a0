"""POV-Ray's distance tolerances: which pixels they can change, found from geometry.

The tracer has no distance epsilon (it spawns secondary rays off the surface by a few
hundred ulps, :func:`reference_tracer.rays.spawn`). POV-Ray 3.7 has three
(docs/povray-semantics.md §5, §7, §10.2):

* every ray ignores intersections closer than :data:`POV_MIN_ISECT_DEPTH` = 1e-4;
* a shadow ray ignores surfaces within :data:`POV_SHADOW_TOLERANCE` = 1e-3 of its
  origin and of the light;
* a shadow ray restarts at each surface it crosses, so a surface less than 1e-3 past
  the previous crossing is skipped.

Where a pixel's rays come that close to a surface the two renderers may legitimately
differ. :func:`contact_pixels` walks each pixel's ray tree (camera ray, then the
reflected and refracted rays the tracer spawns, and the shadow rays of every hit) and
flags the pixel with the kind of each such *contact*, from the rays' roots alone —
nothing is shaded, so no shading bug can create or hide a contact. A golden case of
class ``exact-contact`` may exclude a differing pixel only if it is flagged here.

:class:`PovrayToleranceWorld` goes the other way: it emulates the tolerances, so that a
render with it should match POV-Ray on every pixel (a cross-check that the flagged
contacts are the whole explanation, not a licence to exclude anything).

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import numpy as np

from ..camera import primary_rays
from ..hits import Hits
from ..integrator import MIN_COS_LIGHT, Integrator, concat
from ..rays import SHADOW_END
from ..scene import Scene
from ..stats import RenderStats
from ..world import World

#: POV-Ray's shadow rays ignore surfaces within this distance of the shading point,
#: of the previous surface crossed, and of the light (docs/povray-semantics.md §5, §10.2).
POV_SHADOW_TOLERANCE = 1.0e-3
#: POV-Ray ignores intersections closer than this on every ray (§7 MIN_ISECT_DEPTH).
POV_MIN_ISECT_DEPTH = 1.0e-4
#: A root within this factor of a tolerance counts as a contact: the renderers' hit
#: points differ by rounding (~1e-13) and the spawn offset, far less than 1 %.
CONTACT_MARGIN = 1.01

#: Contact kinds, one bit each in :attr:`Contacts.flags`, with what each means.
CONTACT_KINDS = {
    "hit-1e-4": "a camera, reflected or refracted ray meets a surface closer than 1e-4 "
                "(POV-Ray ignores the hit, §7)",
    "shadow-start-1e-3": "a shadow ray meets a surface within 1e-3 of its shading point "
                         "(POV-Ray ignores it, §5)",
    "shadow-end-1e-3": "a shadow ray meets a surface within 1e-3 of the light (§5)",
    "shadow-gap-1e-3": "a shadow ray crosses two surfaces less than 1e-3 apart (POV-Ray "
                       "restarts at each crossing and skips the second, §5, §10.2)",
}
_BIT = {k: np.uint8(1 << i) for i, k in enumerate(CONTACT_KINDS)}


class Contacts:
    """Per pixel, the contact kinds its rays come within (a bitmask image)."""

    def __init__(self, flags: np.ndarray):
        self.flags = flags  # (H, W) uint8

    @property
    def any(self) -> np.ndarray:
        """(H, W) bool: pixels with at least one contact."""
        return self.flags != 0

    def of(self, kind: str) -> np.ndarray:
        """(H, W) bool: pixels with a contact of ``kind`` (a key of :data:`CONTACT_KINDS`)."""
        return (self.flags & _BIT[kind]) != 0

    def counts(self, within: np.ndarray | None = None) -> dict[str, int]:
        """Pixels per contact kind (a pixel may count under several), within a mask."""
        sel = np.ones(self.flags.shape, bool) if within is None else within
        return {k: int(np.count_nonzero(self.of(k) & sel)) for k in CONTACT_KINDS}


def _all_roots(world: World, o: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Every surface crossing of every object along each ray: (ΣK, N), +inf padded."""
    return np.concatenate([shape.roots(o, d) for shape in world.shapes], axis=0)


def shadow_rays(scene: Scene, hits: Hits):
    """The shadow rays the hits cast, batch by batch.

    Yields ``(point, o, wi, t_max)``: for each ray the index of its hit, its origin
    (spawned off the surface as the tracer does), unit direction and length (the
    distance to the light point, inf for a directional light). Only rays of samples lit
    from the front (``N·L̂ > 1e-10``, as both renderers require) are yielded; the
    attenuation and profile factors are not looked at. Any number of light points per
    record and of rays per sample (layout: lights/base.py).
    """
    m = hits.size
    for light in scene.lights:
        for ill in light.illuminate(hits.point):
            lit = np.sum(ill.wi * hits.facing[:, None, :], axis=0) > MIN_COS_LIGHT  # (k, M)
            for tg in ill.shadows:
                rays = np.flatnonzero(np.broadcast_to(lit, tg.t_max.shape))  # (R, k, M) flat
                if rays.size == 0:
                    continue
                pt = rays % m
                wi = tg.wi.reshape(3, -1)[:, rays]
                yield pt, hits.spawn(wi, pt), wi, tg.t_max.reshape(-1)[rays] * SHADOW_END


def _shadow_contacts(r: np.ndarray, t_max: np.ndarray) -> dict[str, np.ndarray]:
    """Which shadow rays, given all their roots ``r`` (ΣK, N), come within a tolerance."""
    tol = POV_SHADOW_TOLERANCE * CONTACT_MARGIN
    inside = (r > 0.0) & (r < t_max)
    s = np.sort(np.where(inside, r, np.inf), axis=0)
    last = np.where(inside, r, -np.inf).max(axis=0)
    with np.errstate(invalid="ignore"):  # inf - inf past the last crossing
        gaps = np.diff(s, axis=0)
    return {
        "shadow-start-1e-3": s[0] <= tol,
        "shadow-end-1e-3": np.isfinite(last) & (last >= t_max - tol),
        "shadow-gap-1e-3": (np.isfinite(s[1:]) & (gaps < tol)).any(axis=0),
    }


def contact_pixels(scene: Scene, chunk: int = 2048) -> Contacts:
    """Flag every pixel whose ray tree comes within one of POV-Ray's tolerances.

    The ray tree is the tracer's own (its hit records, reflected and refracted rays
    with their media and depth rule, so the walk follows exactly the rays that made
    the pixel), but only the geometry is used: the roots of every object along every
    ray. A pixel is flagged ``hit-1e-4`` when one of its camera, reflected or refracted
    rays has a root in (0, 1e-4]; the shadow kinds when a shadow ray from one of its
    hits has a root in (0, 1e-3], within 1e-3 of the light, or two roots less than 1e-3
    apart (:data:`CONTACT_KINDS`).
    """
    im = scene.image
    n_pix = im.width * im.height
    flags = np.zeros(n_pix, dtype=np.uint8)
    integ = Integrator(scene)
    world = integ.world
    stats = RenderStats()
    near = POV_MIN_ISECT_DEPTH * CONTACT_MARGIN
    for a in range(0, n_pix, chunk):
        pixels = np.arange(a, min(a + chunk, n_pix), dtype=np.int64)
        o, d = primary_rays(scene.camera, im.width, im.height, pixels)
        g = integ.camera_generation(o, d, pixels)
        while g is not None and g.size:
            r = _all_roots(world, g.o, g.d)
            close = ((r > 0.0) & (r <= near)).any(axis=0)
            flags[g.pixel[close]] |= _BIT["hit-1e-4"]
            hits = world.intersect(g.o, g.d)
            if hits.size == 0:
                break
            g = g.take(hits.ray)
            for pt, so, wi, t_max in shadow_rays(scene, hits):
                for kind, bad in _shadow_contacts(_all_roots(world, so, wi), t_max).items():
                    flags[g.pixel[pt[bad]]] |= _BIT[kind]
            # The children exactly as the integrator spawns them (docs/chapter-formulas.md §11)
            can_recurse = g.level < im.max_depth
            if not can_recurse.any():
                break
            reflect_w = np.where(can_recurse, hits.kr, 0.0)
            refracted = None
            if integ.trace_transmission:
                refracted, tir_extra = integ.transmit(g, hits, can_recurse, stats)
                reflect_w = reflect_w + tir_extra
            g = concat([integ.reflected(g, hits, reflect_w, stats), refracted])
    return Contacts(flags.reshape(im.height, im.width))


class PovrayToleranceWorld(World):
    """Ray queries with POV-Ray's distance tolerances (§5, §7, §10.2).

    Shadow rays skip every surface closer than :data:`POV_SHADOW_TOLERANCE` to their
    origin, to the previous surface they crossed (POV-Ray restarts the shadow ray at
    each crossing), or to the light; the nearest-hit query ignores roots below
    :data:`POV_MIN_ISECT_DEPTH`. Used only to cross-check an ``exact-contact`` golden
    case (``render(scene, world=PovrayToleranceWorld)`` must match POV-Ray on every
    pixel); the tracer itself is exact, and which pixels a case may exclude comes from
    :func:`contact_pixels`, not from this class.
    """

    #: Roots below POV-Ray's MIN_ISECT_DEPTH are not hits (§7, §10.2): ``t > nextafter(1e-4,
    #: 0)`` is ``t ≥ 1e-4`` exactly.
    min_hit_distance = float(np.nextafter(POV_MIN_ISECT_DEPTH, 0.0))
    #: No culling: POV-Ray's tolerances make the exact crossing rules inapplicable.
    shadow_culling = False

    def transmittance(self, o, d, t_max, filter_mode, maybe=None, crossed=None):
        """Filters of the surfaces crossed, each more than 1e-3 past the last (§5)."""
        n = o.shape[1]
        ts, ids = [], []
        for i, shape in enumerate(self.shapes):
            r = shape.roots(o, d)
            ts.append(np.where(np.isfinite(r), r, np.inf))
            ids.append(np.full(r.shape, i))
        t = np.concatenate(ts, axis=0)
        obj = np.concatenate(ids, axis=0)
        order = np.argsort(t, axis=0, kind="stable")
        t = np.take_along_axis(t, order, axis=0)
        obj = np.take_along_axis(obj, order, axis=0)
        last = np.zeros(n)
        trans = np.ones((3, n))
        filt = np.where(self.table.kt[None, :] > 0, self.table.filter, 0.0)
        for k in range(t.shape[0]):
            take = (t[k] > last + POV_SHADOW_TOLERANCE) & (t[k] < t_max - POV_SHADOW_TOLERANCE)
            if take.any():
                trans[:, take] *= filt[:, obj[k, take]]
                last = np.where(take, t[k], last)
        return trans
