"""The many-object side of World: its two queries through the BVH (bvh.py).

From :attr:`World.bvh_min_objects <reference_tracer.world.World.bvh_min_objects>` bounded
objects on, :class:`~reference_tracer.world.World` hands the bounded objects of both its
queries to a :class:`TreeQueries`; unbounded shapes (planes) stay with the World, outside
the tree. The tree only proposes (ray, object) pairs, batch by batch of rays, nearest
leaves first (:data:`LEAVES_PER_ROUND` per ray a round); each pair is decided by the
linear scan's own tests (object_tests.py), so both paths give the same bits
(docs/architecture.md, "Many objects"):

* nearest hits: the minimum of (t, object index) over the pairs, what the scan's strict
  ``<`` in index order keeps; a leaf entered beyond a ray's best t is dropped;
* shadow rays: a ray stops at its first opaque blocker (any hit, early exit), and the
  filters of the transparent objects it crosses are multiplied in object order, as the
  scan multiplies them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .bvh import BVH, ranks
from .object_tests import crossings, filter_power, first_positive, reach, segment_hits
from .stacked import Stacks
from .vec import cols, set_cols

if TYPE_CHECKING:
    from .world import World

#: Leaves each ray takes per round of the nearest-hit and shadow queries: a ray whose
#: nearest hit (or opaque blocker) comes before its next leaf stops there.
LEAVES_PER_ROUND = 2


class TreeQueries:
    """Nearest hits and shadow transmittance of a World's bounded objects, through a BVH."""

    def __init__(self, world: World, bvh: BVH, bound_c: np.ndarray, bound_r: np.ndarray):
        self.bvh, self.bound_c, self.bound_r = bvh, bound_c, bound_r
        self.shapes, self.dtype = world.shapes, world.dtype
        self.unbounded, self.certified = world.unbounded, world.certified
        self.filter = world.table.filter
        self.is_opaque = np.zeros(len(world.shapes), dtype=bool)
        self.is_opaque[world.opaque] = True  # the scan's split, from the scene's kt
        self.is_gray = np.array(world.gray, dtype=bool)
        self.stacks = Stacks(world.shapes, world.plain)

    @classmethod
    def build(cls, world: World) -> TreeQueries | None:
        """The BVH over ``world``'s bounded objects' boxes, with the per-object arrays its
        pairs are tested with (None when a bound radius is not in the render's
        precision: the pair test would not repeat the scan's arithmetic)."""
        k = len(world.shapes)
        is_bounded = np.zeros(k, dtype=bool)
        plain = world.plain  # its rows' bounds from its arrays: the same numbers
        if plain is not None:
            is_bounded[plain.index] = True
        items = [(i, b) for i in np.flatnonzero(~is_bounded).tolist()
                 if (b := world.bounds[i]) is not None]
        radii = [b[1] for _, b in items]
        # Python floats are float64; anything else is asked its dtype
        if (world.dtype != np.float64 or set(map(type, radii)) - {float}) and any(
                np.asarray(r).dtype != world.dtype for r in radii):
            return None
        bound_c = np.zeros((3, k), dtype=world.dtype)
        bound_r = np.zeros(k, dtype=world.dtype)
        if plain is not None:
            bound_c[:, plain.index] = plain.centres.T
            bound_r[plain.index] = plain.radii * world.bound_growth
        if items:
            rows = [i for i, _ in items]
            bound_c[:, rows] = np.concatenate([b[0] for _, b in items], axis=1)
            bound_r[rows] = radii
            is_bounded[rows] = True
        bounded = np.flatnonzero(is_bounded)
        # Boxes of the bounding spheres, grown far beyond the rounding of the slab test and
        # of the roots (a near-tangent root moves by ~sqrt(eps) of the size)
        c = bound_c[:, bounded].astype(np.float64)
        r = bound_r[bounded].astype(np.float64)
        grow = 16.0 * np.sqrt(world.precision.eps) * (np.max(np.abs(c), axis=0) + r) + 1e-300
        tree = BVH(c - (r + grow), c + (r + grow))
        tree.slots = np.where(tree.slots >= 0, bounded[np.maximum(tree.slots, 0)], -1)
        return cls(world, tree, bound_c, bound_r)

    def groups(self, obj: np.ndarray):
        """``(selection, shape)`` for the entries of ``obj``: per stack of like shapes
        (stacked.py) and per other object."""
        return self.stacks.groups(obj)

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

    def lower_nearest(self, o, d, t_min: float, t_best: np.ndarray, obj: np.ndarray) -> None:
        """Lower ``t_best``/``obj`` in place with the bounded objects, leaf by leaf along
        each ray (the order only saves work: the minimum of (t, index) is the same)."""
        for pairs in self._pairs(o, d, t_min, t_best):
            self._nearest_pairs(*pairs, o, d, t_min, t_best, obj)

    def _nearest_pairs(self, ray, leaf, enter, rank, o, d, t_min, t_best, obj) -> None:
        """:meth:`lower_nearest` for one batch of pairs."""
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
                      filter_mode: str) -> np.ndarray:
        """:meth:`World.transmittance` with the BVH: the same per-object verdicts on the pairs it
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
                alive[live[segment_hits(self.shapes[i], i in self.certified,
                                              o_l, d_l, tm)]] = False
            else:
                c = crossings(self.shapes[i], o_l, d_l, tm)
                hit = c > 0
                rec_ray.append(live[hit])
                rec_obj.append(np.full(int(hit.sum()), i))
                rec_cross.append(c[hit])
        for ray, leaf, _, rank in self._pairs(o, d, 0.0, t_max):
            self._shadow_pairs(ray, leaf, rank, o, d, t_max, alive, rec_ray, rec_obj, rec_cross)
        return self._filters(alive, rec_ray, rec_obj, rec_cross, filter_mode)

    def _shadow_pairs(self, ray, leaf, rank, o, d, t_max, alive, rec_ray, rec_obj,
                      rec_cross) -> None:
        """:meth:`transmittance` for one batch of pairs: clears ``alive`` of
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
                    alive[rr[m[segment_hits(shape, int(ob[m[0]]) in self.certified,
                                                  cols(o_p, m), cols(d_p, m), tm)]]] = False
                    continue
                c = crossings(shape, cols(o_p, m), cols(d_p, m), tm)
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
                g, s = ray[at], cols(self.filter, ob[at])
                set_cols(trans, g, cols(trans, g) * (s if filter_mode == "object"
                                                     else filter_power(s, c[at])))
            colored = ob.size and not self.is_gray[ob].all()
        else:
            colored = False
        set_cols(trans, np.flatnonzero(~alive), 0.0)
        return trans if colored else trans[:1].copy()
