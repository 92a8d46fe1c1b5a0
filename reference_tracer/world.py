"""Ray queries against all the objects of a scene: nearest hit and shadow transmittance.

The world is the closest-hit reduction over its shapes. Few objects are scanned in a
list, each behind its bounding sphere; from :data:`BVH_MIN_OBJECTS` bounded objects on,
a BVH (:mod:`reference_tracer.bvh`) proposes the (ray, object) pairs to test instead,
and the same tests decide them, so both give the same bits (docs/architecture.md, "Many objects").
Both queries are built on each shape's ``roots``; they differ in what they keep:

* :meth:`World.nearest` keeps the first root ``t > t_min`` over all objects, the
  lowest object index among equal ``t``;
* :meth:`World.transmittance` multiplies the filters of everything between a shading
  point and a light (docs/chapter-formulas.md §2): an opaque object gives 0; a transparent one
  multiplies by ``S = kt·color`` once (``filter = "object"``, the chapter) or once per
  surface crossing (``filter = "surface"``, POV-Ray). Opaque objects are tested first,
  and a ray whose light is already 0 is dropped from the remaining tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import precision
from .bvh import BVH, ranks
from .hits import Hits
from .scene import Scene
from .segments import ShadowSegments
from .shapes.base import Shape
from .stacked import Stacks
from .vec import cols, dot, norm, rgb, set_cols

#: Bounded objects from which the queries go through a BVH instead of the linear scan:
#: measured where the two cost the same (docs/speed.md, "Many objects").
BVH_MIN_OBJECTS = 128
#: Leaves each ray takes per round of the nearest-hit and shadow queries: a ray whose
#: nearest hit (or opaque blocker) comes before its next leaf stops there.
LEAVES_PER_ROUND = 2


@dataclass
class ObjectTable:
    """Per-object material constants as arrays indexed by object number."""

    color: np.ndarray  # (3, K)
    ka: np.ndarray
    kd: np.ndarray
    ks_color: np.ndarray  # (3, K) specular colour S_s
    n: np.ndarray
    kr: np.ndarray
    kt: np.ndarray
    filter: np.ndarray  # (3, K) S = kt·color
    ior: np.ndarray
    closed: np.ndarray  # bool
    magnitude: np.ndarray  # Shape.magnitude(), for the spawn offset


def first_positive(r: np.ndarray, t_min: float = 0.0) -> np.ndarray:
    """The smallest root ``> t_min`` of an ascending ``(K, N)`` root stack (inf if none)."""
    t = np.where(r[-1] > t_min, r[-1], np.inf)
    for k in range(r.shape[0] - 2, -1, -1):
        t = np.where(r[k] > t_min, r[k], t)
    return t


def reach(c: np.ndarray, r, o: np.ndarray, d: np.ndarray,
          t_max: np.ndarray | None = None) -> np.ndarray:
    """Which rays ``o + t·d`` meet the sphere (c, r) within ``(0, t_max)``, bool (N,).

    One sphere (``c`` (3, 1), ``r`` a scalar) for many rays, or one per ray (``c``
    (3, N), ``r`` (N,)): the same operations on the same numbers either way.
    """
    # oc = c − o, b = oc·d, q = oc − b·d in place (the plain expressions' bits)
    oc = [c[0] - o[0], c[1] - o[1], c[2] - o[2]]
    b = dot(oc, d)
    if oc[0].shape != b.shape:  # one origin for many directions: q needs its own rows
        oc = [np.broadcast_to(x, b.shape).copy() for x in oc]
    t = np.empty_like(b)
    for q, di in zip(oc, d, strict=True):
        np.multiply(b, di, out=t)
        q -= t
    near = dot(oc, oc) <= r * r
    np.add(b, r, out=t)
    near &= t > 0.0
    if t_max is not None:
        np.subtract(b, r, out=t)
        near &= t < t_max
    return near


class World:
    """The geometry of a scene and its per-object constants.

    Subclasses change the queries' tolerances through two hooks: ``min_hit_distance``
    (roots at or below it are not hits) and ``shadow_culling`` (False: no
    :meth:`occluder_masks`, every shadow ray traced against every object it may meet).
    """

    #: Nearest hits are the first roots ``t > min_hit_distance``.
    min_hit_distance: float = 0.0
    #: Whether shadow rays are culled by :meth:`occluder_masks` (off with a BVH, whose
    #: pairs already leave out what the culling would).
    shadow_culling: bool = True
    #: See :data:`BVH_MIN_OBJECTS` (a class attribute, so that a test can move it).
    bvh_min_objects: int = BVH_MIN_OBJECTS

    def __init__(self, scene: Scene):
        self.scene = scene
        self.precision = precision.named(scene.image.precision)
        dtype = self.dtype = self.precision.dtype
        self.shapes = [precision.cast_attributes(o.shape, dtype) for o in scene.objects]
        if dtype != np.float64:
            for o, shape in zip(scene.objects, self.shapes, strict=True):
                _probe(shape, dtype, f"objects[{o.index}]")
        mats = [o.material for o in scene.objects]
        k = len(mats)
        # the materials' constants once per distinct material, then one row per object
        slot: dict[int, int] = {}
        which = np.array([slot.setdefault(id(m), len(slot)) for m in mats], dtype=np.int64)
        distinct = list({id(m): m for m in mats}.values())

        def col(attr, dt=dtype):
            return np.array([getattr(m, attr) for m in distinct], dtype=dt).reshape(-1)[which]

        def rgb(attr):
            per = np.array([getattr(m, attr) for m in distinct], dtype=dtype).reshape(-1, 3)
            return per[which].T.copy()

        # Bounding spheres, slightly inflated, of every bounded shape (None: unbounded).
        # Even for a sphere the cheap bound test pays: most rays miss, and the exact
        # roots then run on the few that pass.
        spheres = [shape.bounding_sphere() for shape in self.shapes]
        grow = 1 + max(1e-9, 64 * self.precision.eps)
        self.bounds: list[tuple[np.ndarray, float] | None] = [
            None if bs is None else (bs.centre, bs.radius * grow) for bs in spheres]
        self.table = ObjectTable(
            color=rgb("color"), ka=col("ka"), kd=col("kd"), ks_color=rgb("specular"),
            n=col("n"), kr=col("kr"), kt=col("kt"), filter=rgb("filter"), ior=col("ior"),
            closed=np.array([s.closed for s in self.shapes], dtype=bool),
            magnitude=_magnitudes(self.shapes, spheres, dtype),
        )
        kt = col("kt", np.float64)  # the scene's values, as the materials hold them
        self.opaque = np.flatnonzero(kt == 0.0).tolist()
        # shapes with occlusion certificates (Shape.occludes, Shape.clears), tried before
        # their roots
        self.certified = {i for i, sh in enumerate(self.shapes)
                          if type(sh).occludes is not Shape.occludes
                          or type(sh).clears is not Shape.clears}
        self.transparent = np.flatnonzero(kt > 0.0).tolist()
        # filters equal in all channels: they keep a one-row transmittance one row
        f = self.table.filter
        self.gray = np.all(f == f[0], axis=0).tolist()
        self.unbounded = [i for i, b in enumerate(self.bounds) if b is None]
        bounded = k - len(self.unbounded)
        self.bvh = self._tree() if bounded and bounded >= self.bvh_min_objects else None
        self.shadow_culling = type(self).shadow_culling and self.bvh is None

    def _tree(self) -> BVH | None:
        """The BVH over the bounded objects' boxes, with the per-object arrays its pairs
        are tested with (None when a bound radius is not in the render's precision:
        the pair test would not repeat the scan's arithmetic)."""
        bounded = np.array([i for i, b in enumerate(self.bounds) if b is not None])
        radii = [np.asarray(self.bounds[i][1]) for i in bounded]
        if any(r.dtype != self.dtype for r in radii):
            return None
        k = len(self.shapes)
        self.bound_c = np.zeros((3, k), dtype=self.dtype)
        self.bound_r = np.zeros(k, dtype=self.dtype)
        self.bound_c[:, bounded] = np.concatenate([self.bounds[i][0] for i in bounded], axis=1)
        self.bound_r[bounded] = radii
        self.is_opaque = np.zeros(k, dtype=bool)
        self.is_opaque[self.opaque] = True  # the scan's split, from the scene's kt
        self.is_gray = np.array(self.gray, dtype=bool)
        self.stacks = Stacks(self.shapes)
        # Boxes of the bounding spheres, grown far beyond the rounding of the slab test and
        # of the roots (a near-tangent root moves by ~sqrt(eps) of the size)
        c = self.bound_c[:, bounded].astype(np.float64)
        r = self.bound_r[bounded].astype(np.float64)
        grow = 16.0 * np.sqrt(self.precision.eps) * (np.max(np.abs(c), axis=0) + r) + 1e-300
        tree = BVH(c - (r + grow), c + (r + grow))
        tree.slots = np.where(tree.slots >= 0, bounded[np.maximum(tree.slots, 0)], -1)
        return tree

    def candidates(self, i: int, o: np.ndarray, d: np.ndarray,
                   t_max: np.ndarray | None = None) -> np.ndarray | None:
        """Indices of the rays that reach object i's bounding sphere within ``(0, t_max)``.

        None means "all rays" (an unbounded shape).
        """
        bound = self.bounds[i]
        if bound is None:
            return None
        return np.flatnonzero(reach(*bound, o, d, t_max))

    def occluder_masks(self, p: np.ndarray, centre: np.ndarray, radius: float,
                       own: np.ndarray, side: np.ndarray
                       ) -> tuple[list[np.ndarray | None], list[np.ndarray | None]]:
        """Per object, which points ``p`` (3, M) it may shadow from a light in a sphere.

        A segment from p to a point of the light's sphere (centre, radius) can meet an
        object's bounding sphere only if the angle between the directions to the two
        spheres' centres is at most the sum of their angular radii, and the object is
        not beyond the light. One test per shading point and object replaces a
        bounding-sphere test per shadow ray (N of them for an N-point light).
        ``own`` (object index per point) and ``side`` (per point: +1 when all its shadow
        rays leave along the outward normal, −1 when all leave against it, 0 when it is
        not known) let a convex shape be ruled out for its own points, and any shape
        for its own points where its tangent plane supports it (:meth:`Shape.supports`):
        a shadow ray leaving outward never comes back.

        A shadow ray that starts inside a closed convex solid, toward a light wholly
        outside the solid's bounding sphere, crosses its surface exactly once: the solid
        is not tested for it, and is marked in ``crossed`` (per object, (M,) bool or
        None), so :meth:`transmittance` applies its filter (or blocks the ray) without
        its roots, in the same order as a traced crossing (the same bits).
        """
        v = centre - p
        dist_l = norm(v)
        tiny, slack = self.precision.tiny, max(1e-7, 64 * self.precision.eps)
        toward = v / np.maximum(dist_l, tiny)
        # the light's angular radius a_l by its sine and cosine (no inverse trigonometry)
        sin_l = np.minimum(1.0, radius / np.maximum(dist_l, tiny))
        cos_l = np.sqrt(np.maximum(0.0, (1.0 - sin_l) * (1.0 + sin_l)))
        masks: list[np.ndarray | None] = []
        in_bound: list[np.ndarray | None] = []  # points in each bounding sphere
        for shape, bound in zip(self.shapes, self.bounds, strict=True):
            if bound is None:
                masks.append(shape.may_shadow(p, centre, radius))
                in_bound.append(None)
                continue
            c, r = bound
            w = c - p
            w2 = dot(w, w)
            dist_o = np.sqrt(w2)
            in_bound.append(dist_o <= r)
            inside = in_bound[-1] | (dist_l <= radius)
            # sep ≤ a_l + a_o (both ≤ π/2) ⟺ cos sep ≥ cos(a_l + a_o); times |w|:
            # w·L̂ ≥ cos a_l·√(|w|² − r²) − sin a_l·r, less an angular slack of π·slack
            reach = cos_l * np.sqrt(np.maximum(w2 - r * r, 0.0)) - sin_l * r
            near = ((dot(w, toward) >= reach - (np.pi * slack + 1e-12) * dist_o)
                    & (dist_o - r < dist_l + radius))
            masks.append(inside | near)
        self._skip_own_points(masks, p, own, side)
        return masks, self._crossed_once(masks, p, centre, radius, own, side, in_bound)

    def _crossed_once(self, masks, p, centre, radius, own, side, in_bound
                      ) -> list[np.ndarray | None]:
        """Per convex solid, the points whose every shadow ray crosses its surface once
        (see :meth:`occluder_masks`); they are cleared from ``masks`` in place."""
        crossed: list[np.ndarray | None] = [None] * len(self.shapes)
        for i, shape in enumerate(self.shapes):
            bound = self.bounds[i]
            if not (shape.convex and shape.closed and not shape.flat) or bound is None:
                continue
            if float(norm(centre - bound[0])[0]) <= radius + bound[1]:
                continue  # the light may be inside: the crossing count is not known
            # Its own points seen from inside (lit rays go in), or points strictly inside
            # (all in its bounding sphere, inflated far above the rounding of dist_o)
            mine = own == i
            through = mine & (side < 0)
            test = np.flatnonzero(in_bound[i] & ~mine)
            if test.size:
                through[test] = shape.contains(cols(p, test))
            if not through.any():
                continue
            masks[i] = masks[i] & ~through
            crossed[i] = through
        return crossed

    def _skip_own_points(self, masks: list[np.ndarray | None], p: np.ndarray, own: np.ndarray,
                         side: np.ndarray) -> None:
        """Clear, in ``masks``, each shape's own points whose shadow rays leave it for good:
        rays leaving outward (``side`` +1) from a convex shape, either way from a flat one,
        and outward from where a shape's tangent plane supports it (Shape.supports)."""
        out = side > 0
        for i, shape in enumerate(self.shapes):
            if masks[i] is None:
                continue
            if shape.convex:
                masks[i] = masks[i] & ~((own == i) & ((side != 0) if shape.flat else out))
                continue
            mine = np.flatnonzero((own == i) & out & masks[i])
            sup = shape.supports(cols(p, mine)) if mine.size else None
            if sup is not None:
                masks[i][mine[sup]] = False

    def intersect(self, o: np.ndarray, d: np.ndarray) -> Hits:
        """The first hits of rays ``o + t·d`` (3, N), ``t > min_hit_distance``, prepared
        for shading."""
        t, obj = self.nearest(o, d, self.min_hit_distance)
        ray = np.flatnonzero(obj >= 0)
        t, obj, dh = t[ray], obj[ray], cols(d, ray)
        p = cols(o, ray) + t * dh
        normal = np.empty_like(p)
        for m, shape in self._by_shape(obj):
            p_i = shape.refine(cols(p, m))
            set_cols(p, m, p_i)
            set_cols(normal, m, shape.normal(p_i))
        front = dot(dh, normal) < 0.0
        # N faces the incoming ray (docs/chapter-formulas.md §1)
        facing = np.where(front, normal, -normal)
        return Hits(ray, t, p, normal, facing, front, obj, self.table)

    def _by_shape(self, obj: np.ndarray):
        """``(selection, shape)`` for the entries of ``obj``: per object in the linear
        scan, per stack of like shapes (stacked.py) and per other object with a BVH."""
        if self.bvh is not None:
            yield from self.stacks.groups(obj)
            return
        for i in np.flatnonzero(np.bincount(obj, minlength=len(self.shapes))):
            yield np.flatnonzero(obj == i), self.shapes[i]

    def nearest(self, o: np.ndarray, d: np.ndarray,
                t_min: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit distance ``t > t_min`` (inf on a miss) and object index (-1 on a
        miss; the lowest index among objects hit at the same ``t``)."""
        n = o.shape[1]
        t_best = np.full(n, np.inf, dtype=self.dtype)
        obj = np.full(n, -1, dtype=np.int64)
        scan = self.unbounded if self.bvh is not None else range(len(self.shapes))
        for i in scan:
            shape = self.shapes[i]
            idx = self.candidates(i, o, d)
            if idx is None:
                t = first_positive(shape.roots(o, d), t_min)
                closer = t < t_best
                t_best = np.where(closer, t, t_best)
                set_cols(obj, closer, i)
            elif idx.size:
                t = first_positive(shape.roots(cols(o, idx), cols(d, idx)), t_min)
                closer = np.flatnonzero(t < t_best[idx])
                won = idx[closer]
                t_best[won] = t[closer]
                obj[won] = i
        if self.bvh is not None:
            self._nearest_in_tree(o, d, t_min, t_best, obj)
        return t_best, obj

    def _pairs(self, o: np.ndarray, d: np.ndarray, t_lo: float, t_hi: np.ndarray):
        """The BVH's (ray, leaf) pairs within ``[t_lo, t_hi]``, batch by batch of rays
        (bvh.MAX_PAIRS): ``(rays, ray, leaf, enter, rank)``, sorted by ray and entry
        distance, ``rank`` the pair's place along its ray, ``ray`` indexing ``rays``."""
        with np.errstate(divide="ignore"):
            inv = 1.0 / d.astype(np.float64)
        for rays, (ray, leaf, enter) in self.bvh.batches(o.astype(np.float64), inv, t_lo,
                                                         t_hi.astype(np.float64)):
            order = np.lexsort((enter, ray))
            ray = rays[ray[order]]
            yield ray, leaf[order], enter[order], ranks(ray)

    def _objects(self, ray: np.ndarray, leaf: np.ndarray, o, d, t_max=None):
        """The (ray, object) pairs of (ray, leaf) pairs whose ray reaches the object's
        bounding sphere (:func:`reach`, the scan's test), with their rays' o and d."""
        ob = self.bvh.slots[leaf].ravel()
        rr = np.repeat(ray, self.bvh.slots.shape[1])
        keep = ob >= 0
        ob, rr = ob[keep], rr[keep]
        o_p, d_p = cols(o, rr), cols(d, rr)
        near = reach(cols(self.bound_c, ob), self.bound_r[ob], o_p, d_p,
                     None if t_max is None else t_max[rr])
        return rr[near], ob[near], cols(o_p, near), cols(d_p, near)

    def _nearest_in_tree(self, o, d, t_min, t_best, obj) -> None:
        """Lower ``t_best``/``obj`` in place with the bounded objects, leaf by leaf along
        each ray (the order only saves work: the minimum of (t, index) is the same)."""
        for pairs in self._pairs(o, d, t_min, t_best):
            self._nearest_pairs(*pairs, o, d, t_min, t_best, obj)

    def _nearest_pairs(self, ray, leaf, enter, rank, o, d, t_min, t_best, obj) -> None:
        """:meth:`_nearest_in_tree` for one batch of pairs."""
        step = 0
        while ray.size:
            step += LEAVES_PER_ROUND
            live = enter <= t_best[ray]  # a box entered beyond the best holds no closer root
            now = live & (rank < step)
            later = live & ~now
            rr, ob, o_p, d_p = self._objects(ray[now], leaf[now], o, d)
            ray, leaf, enter, rank = ray[later], leaf[later], enter[later], rank[later]
            if not rr.size:
                continue
            t = np.empty(rr.size, dtype=self.dtype)
            for m, shape in self.stacks.groups(ob):
                t[m] = first_positive(shape.roots(cols(o_p, m), cols(d_p, m)), t_min)
            hit = np.flatnonzero(t < np.inf)
            if not hit.size:
                continue
            rr, ob, t = rr[hit], ob[hit], t[hit]
            first = np.lexsort((ob, t, rr))  # per ray: smallest t, then lowest index
            rr, ob, t = rr[first], ob[first], t[first]
            head = np.r_[True, rr[1:] != rr[:-1]]
            rr, ob, t = rr[head], ob[head], t[head]
            tb = t_best[rr]
            won = (t < tb) | ((t == tb) & (ob < obj[rr]))
            t_best[rr[won]] = t[won]
            obj[rr[won]] = ob[won]

    def transmittance(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray,
                      filter_mode: str, maybe: list[np.ndarray | None] | None = None,
                      crossed: list[np.ndarray | None] | None = None) -> np.ndarray:
        """Light fraction ``(C, N)`` that reaches ``o + t_max·d`` from ``o`` along ``d``.

        ``C`` is 3 (r, g, b), or 1 when no ray crossed a coloured filter: then the one
        row is every channel's value, bit for bit (it broadcasts against colours).
        ``maybe`` optionally gives, per object, a boolean mask over the rays outside
        which the object certainly does not block, and ``crossed`` the rays that surely
        cross its surface once without needing its roots (both from
        :meth:`occluder_masks`; a ray is in at most one of them per object). With a BVH
        there is no culling (``shadow_culling`` is off): both are None.
        """
        if self.bvh is not None:
            return self._transmittance_in_tree(o, d, t_max, filter_mode)
        seg = ShadowSegments(o, d, t_max, maybe, crossed)
        trans = np.ones((1, seg.size), dtype=self.dtype)
        for i in self.opaque:
            if seg.n_alive == 0:
                return trans
            gone = self._blocked(i, seg)
            if gone.size:
                set_cols(trans, gone, 0.0)
                seg.kill(gone)
        for i in self.transparent:
            if seg.n_alive == 0:
                break
            trans = self._filter_through(i, seg, trans, filter_mode)
        return trans

    def _filter_through(self, i: int, seg: ShadowSegments, trans: np.ndarray,
                        filter_mode: str) -> np.ndarray:
        """``trans`` after the live segments cross transparent object i: its filter once
        per object, or once per surface crossing; segments left black are killed."""
        rays, r = self._roots_near(i, seg)
        if r is None:
            rays, crossings = rays[:0], np.zeros(0, dtype=np.int64)
        else:
            crossings = ((r > 0.0) & (r < seg.t_max[rays])).sum(axis=0)
        also = seg.crossing(i)
        if also is not None:
            rays = np.concatenate((rays, also))
            crossings = np.concatenate((crossings, np.ones(also.size, dtype=np.int64)))
        hit = crossings > 0
        if not hit.any():
            return trans
        g = cols(rays, hit)
        s = self.table.filter[:, i : i + 1]
        if self.gray[i]:
            s = s[:1]
        elif trans.shape[0] == 1:
            trans = rgb(trans)
        left = cols(trans, g) * (s if filter_mode == "object" else s ** cols(crossings, hit))
        set_cols(trans, g, left)
        if not np.all(s > 0.0):  # a black channel may leave nothing to trace further
            seg.kill(g[~np.any(left > 0.0, axis=0)])
        return trans

    def crossed_filters(self, crossed: list[np.ndarray | None]) -> np.ndarray:
        """``(C, M)`` transmittance of rays that cross, of all objects, exactly those
        marked in ``crossed`` (per object, (M,) bool or None): opaque ones block, the
        others filter once, multiplied in :meth:`transmittance`'s order (one row while
        no coloured filter is crossed, as there)."""
        m = next(c for c in crossed if c is not None).shape[0]
        f = np.ones((1, m), dtype=self.dtype)
        for i in self.opaque:
            if crossed[i] is not None:
                f[:, crossed[i]] = 0.0
        for i in self.transparent:
            if crossed[i] is not None and crossed[i].any():
                s = self.table.filter[:, i : i + 1]
                if self.gray[i]:
                    s = s[:1]
                elif f.shape[0] == 1:
                    f = rgb(f)
                f[:, crossed[i]] = f[:, crossed[i]] * s
        return f

    def _blocked(self, i: int, seg: ShadowSegments) -> np.ndarray:
        """Indices of the live segments that opaque object i blocks: those its roots (or
        its certificates, Shape.occludes and Shape.clears) put in ``(0, t_max)``, and
        those that surely cross it."""
        gone = []
        rays = self._near(i, seg)
        if rays is None:  # every ray, no copy
            rays, o_i, d_i, tm = np.arange(seg.size), seg.o, seg.d, seg.t_max
        elif rays.size:
            o_i, d_i, tm = cols(seg.o, rays), cols(seg.d, rays), seg.t_max[rays]
        if rays.size:
            gone.append(cols(rays, self._segment_hits(self.shapes[i], i in self.certified,
                                                      o_i, d_i, tm)))
        also = seg.crossing(i)
        if also is not None:
            gone.append(also)
        return np.concatenate(gone) if gone else np.zeros(0, dtype=np.int64)

    @staticmethod
    def _segment_hits(shape: Shape, certified: bool, o: np.ndarray, d: np.ndarray,
                      tm: np.ndarray) -> np.ndarray:
        """Which segments ``o + t·d``, ``0 < t < tm``, cross ``shape`` (bool): its
        certificates (Shape.occludes, Shape.clears) first when it has them, then its roots."""
        n, rest = tm.size, None  # rest: the rays the roots decide (None: all)
        sure = shape.occludes(o, d, tm) if certified else None
        if sure is not None:
            rest = np.flatnonzero(~sure)
            o, d, tm = cols(o, rest), cols(d, rest), tm[rest]
        clear = shape.clears(o, d, tm) if certified else None
        if clear is not None:
            left = np.flatnonzero(~clear)
            rest = left if rest is None else rest[left]
            o, d, tm = cols(o, left), cols(d, left), tm[left]
        r = shape.roots(o, d)
        hit = (r[0] > 0.0) & (r[0] < tm)
        for k in range(1, r.shape[0]):
            hit |= (r[k] > 0.0) & (r[k] < tm)
        if rest is not None:
            verdict = np.zeros(n, dtype=bool) if sure is None else sure
            verdict[rest] = hit
            hit = verdict
        return hit

    def _transmittance_in_tree(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray,
                               filter_mode: str) -> np.ndarray:
        """:meth:`transmittance` with the BVH: the same per-object verdicts on the pairs it
        proposes, nearest leaves first; a ray stops at its first opaque blocker, and the
        filters it crosses are multiplied in object order, as the scan does."""
        n = o.shape[1]
        alive = np.ones(n, dtype=bool)
        rec_ray, rec_obj, rec_cross = [], [], []
        for i in self.unbounded:  # unbounded: every live ray, as the scan tests them
            live = np.flatnonzero(alive)
            if not live.size:
                break
            o_l, d_l, tm = cols(o, live), cols(d, live), t_max[live]
            if self.is_opaque[i]:
                alive[live[self._segment_hits(self.shapes[i], i in self.certified,
                                              o_l, d_l, tm)]] = False
            else:
                c = _crossings(self.shapes[i], o_l, d_l, tm)
                hit = c > 0
                rec_ray.append(live[hit])
                rec_obj.append(np.full(int(hit.sum()), i))
                rec_cross.append(c[hit])
        for ray, leaf, _, rank in self._pairs(o, d, 0.0, t_max):
            self._shadow_pairs(ray, leaf, rank, o, d, t_max, alive, rec_ray, rec_obj, rec_cross)
        return self._filters(alive, rec_ray, rec_obj, rec_cross, filter_mode)

    def _shadow_pairs(self, ray, leaf, rank, o, d, t_max, alive, rec_ray, rec_obj,
                      rec_cross) -> None:
        """:meth:`_transmittance_in_tree` for one batch of pairs: clears ``alive`` of
        the rays blocked, appends the transparent crossings (ray, object, count)."""
        step = 0
        while ray.size:
            step += LEAVES_PER_ROUND
            live = alive[ray]
            now = live & (rank < step)
            later = live & ~now
            rr, ob, o_p, d_p = self._objects(ray[now], leaf[now], o, d, t_max)
            ray, leaf, rank = ray[later], leaf[later], rank[later]
            keep = alive[rr]
            rr, ob, o_p, d_p = rr[keep], ob[keep], cols(o_p, keep), cols(d_p, keep)
            for m, shape in self.stacks.groups(ob):
                tm = t_max[rr[m]]
                if self.stacks.group[ob[m[0]]] < 0 and self.is_opaque[ob[m[0]]]:
                    alive[rr[m[self._segment_hits(shape, int(ob[m[0]]) in self.certified,
                                                  cols(o_p, m), cols(d_p, m), tm)]]] = False
                    continue
                c = _crossings(shape, cols(o_p, m), cols(d_p, m), tm)
                opaque = self.is_opaque[ob[m]]
                alive[rr[m[opaque & (c > 0)]]] = False
                hit = ~opaque & (c > 0)
                rec_ray.append(rr[m[hit]])
                rec_obj.append(ob[m[hit]])
                rec_cross.append(c[hit])

    def _filters(self, alive, rec_ray, rec_obj, rec_cross, filter_mode) -> np.ndarray:
        """Transmittance ``(C, N)`` of rays with crossings (ray, object, count): 0 where
        not ``alive``, else the product of the filters in object order."""
        n = alive.size
        trans = np.ones((3, n), dtype=self.dtype)
        if rec_ray:
            ray, ob, c = np.concatenate(rec_ray), np.concatenate(rec_obj), np.concatenate(rec_cross)
            keep = alive[ray]
            ray, ob, c = ray[keep], ob[keep], c[keep]
            order = np.lexsort((ob, ray))
            ray, ob, c = ray[order], ob[order], c[order]
            rank = ranks(ray)
            for k in range(int(rank.max()) + 1 if rank.size else 0):
                at = rank == k
                g, s = ray[at], cols(self.table.filter, ob[at])
                set_cols(trans, g, cols(trans, g) * (s if filter_mode == "object"
                                                     else s ** c[at]))
            colored = ob.size and not self.is_gray[ob].all()
        else:
            colored = False
        set_cols(trans, np.flatnonzero(~alive), 0.0)
        return trans if colored else trans[:1].copy()

    def _roots_near(self, i: int, seg: ShadowSegments):
        """Indices of the live segments that reach object i's bounding sphere, and their
        roots (None when there are none)."""
        rays = self._near(i, seg)
        if rays is None:
            return np.arange(seg.size), self.shapes[i].roots(seg.o, seg.d)
        if rays.size == 0:
            return rays, None
        return rays, self.shapes[i].roots(cols(seg.o, rays), cols(seg.d, rays))

    def _near(self, i: int, seg: ShadowSegments) -> np.ndarray | None:
        """:meth:`ShadowSegments.near` with object i's bounding-sphere test."""
        return seg.near(i, lambda o, d, t_max: self.candidates(i, o, d, t_max))


def _magnitudes(shapes: list[Shape], spheres: list, dtype) -> np.ndarray:
    """:meth:`Shape.magnitude` of every shape, from its bounding sphere ``spheres[i]``
    already computed; in one pass over the float64 centres where the shape keeps the
    base method (the same max and sum per shape), else by the shape's own method."""
    out = np.zeros(len(shapes), dtype=dtype)
    base = [i for i, (sh, bs) in enumerate(zip(shapes, spheres, strict=True))
            if bs is not None and type(sh).magnitude is Shape.magnitude
            and bs.centre.dtype == np.float64 and isinstance(bs.radius, float)]
    if base:
        c = np.concatenate([spheres[i].centre for i in base], axis=1)
        out[base] = np.max(np.abs(c), axis=0) + np.array([spheres[i].radius for i in base])
    done = set(base)
    for i, sh in enumerate(shapes):
        if i not in done:
            out[i] = sh.magnitude()
    return out


def _crossings(shape: Shape, o: np.ndarray, d: np.ndarray, tm: np.ndarray) -> np.ndarray:
    """Surface crossings of each segment ``o + t·d``, ``0 < t < tm``, by its roots."""
    r = shape.roots(o, d)
    return ((r > 0.0) & (r < tm)).sum(axis=0)


def _probe(shape, dtype, name: str) -> None:
    """Refuse a shape whose queries do not compute in ``dtype`` (a float64 constant or
    array left in its module would silently run the render in float64)."""
    o = np.array([[0.5], [0.25], [8.0]], dtype=dtype)
    d = np.array([[0.0], [0.0], [-1.0]], dtype=dtype)
    with np.errstate(all="ignore"):
        got = {"roots": shape.roots(o, d), "normal": shape.normal(o), "refine": shape.refine(o)}
        if shape.closed:
            got["contains"] = None
            shape.contains(o)
    bad = [k for k, v in got.items() if v is not None and v.dtype != dtype]
    if bad:
        raise TypeError(f"{name}: shape {shape.kind!r} computes {', '.join(bad)} in "
                        f"{got[bad[0]].dtype}, not the render's {np.dtype(dtype).name}")
