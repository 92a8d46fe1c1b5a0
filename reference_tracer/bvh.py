"""A bounding volume hierarchy over the objects' boxes, traversed by batches of rays.

The tree is a complete binary tree built by median splits (a balanced kd-style split,
pbrt-v4 §7.3.2 "SplitMethod::EqualCounts", along the axis where a node's box centres spread
most): level by level, each node's objects are sorted along that axis and the first half
of its slots goes to its left child, so the leaves hold :data:`LEAF_SIZE` neighbouring
objects and empty slots pad the last leaves to a power of two (they are never hit). Every
level is one array of boxes, so building is ``log2`` sorts and reductions, and a traversal
step is a batch of (ray, node) pairs: the pairs whose ray meets the node's box within
``[t_lo, t_hi]`` go on, as the two children of the node, to the next level
(docs/architecture.md, "Many objects").

The tree only proposes candidates: which (ray, object) pairs are tested, and in which
order, never what a test gives. The box of an object contains its bounding sphere
grown by a margin far above the rounding of both the box test and the roots, so a ray
that meets the sphere meets the box, and a box entered beyond ``t_hi`` holds no root
closer than ``t_hi``.
"""

from __future__ import annotations

import numpy as np

#: Objects per leaf. Measured on the spheres-over-a-plane scene of
#: benchmarks/bench_scaling.py (docs/speed.md, "Many objects"): with the median-split tree
#: 2 and 3 are within ±5 % of 4 at 1,000 and 10,000 objects, 8 is 40 % slower.
LEAF_SIZE = 4
#: (ray, node) pairs one traversal level may hold (~200 bytes each at their peak): a
#: batch of rays that would need more is traversed in halves (:meth:`BVH.batches`), so
#: memory is bounded however many boxes a ray meets.
MAX_PAIRS = 1 << 19


def _median_order(centre: np.ndarray, leaf_size: int, depth: int) -> np.ndarray:
    """Objects (box centres (3, K)) in the order of the leaves of a tree of ``depth``
    median splits: at level l, each run of ``leaf_size·2^(depth-l)`` slots (a node) is
    sorted along the axis of its centres' largest extent (the first such axis on ties).

    Each object's rank along each axis (equal coordinates by index) is found once; a
    level's sort is then one sort of distinct integers ``node·K + rank``."""
    k = centre.shape[1]
    rank = np.empty((3, k), dtype=np.int64)
    for axis in range(3):
        rank[axis, np.argsort(centre[axis], kind="stable")] = np.arange(k)
    rank = rank.ravel()
    order = np.arange(k)
    pos = np.arange(k)
    for lvl in range(depth):
        size = leaf_size << (depth - lvl)  # slots of a node of this level
        c = np.take(centre, order, axis=1)
        starts = np.arange(0, k, size)
        extent = np.maximum.reduceat(c, starts, axis=1) - np.minimum.reduceat(c, starts, axis=1)
        node = pos // size
        key = np.take(rank, np.argmax(extent, axis=0)[node] * k + order)
        key += node * k
        order = np.take(order, np.argsort(key))
    return order


class BVH:
    """Complete binary tree of boxes over objects given by their boxes ``lo``, ``hi`` (3, K).

    Attributes
    ----------
    levels : list of (lo, hi)
        Boxes (3, 2^l) of level l, root first; level ``depth`` holds the leaves.
    full : list of ndarray
        Per level, (2^l,) bool: the nodes holding at least one object.
    slots : ndarray, (leaves, LEAF_SIZE) int64
        Object indices of each leaf, -1 for an empty slot.
    """

    def __init__(self, lo: np.ndarray, hi: np.ndarray, leaf_size: int = LEAF_SIZE):
        k = lo.shape[1]
        n_leaves = max(1, -(-k // leaf_size))
        self.depth = int(np.ceil(np.log2(n_leaves))) if n_leaves > 1 else 0
        order = _median_order(0.5 * (lo + hi), leaf_size, self.depth)
        width = 1 << self.depth
        slots = np.full(width * leaf_size, -1, dtype=np.int64)
        slots[:k] = order
        self.slots = slots.reshape(width, leaf_size)
        blo = np.full((3, width * leaf_size), np.inf)
        bhi = np.full((3, width * leaf_size), -np.inf)
        blo[:, :k], bhi[:, :k] = lo[:, order], hi[:, order]
        level = (blo.reshape(3, width, leaf_size).min(axis=2),
                 bhi.reshape(3, width, leaf_size).max(axis=2))
        full = self.slots[:, 0] >= 0
        self.levels = [level]
        self.full = [full]  # per level, the nodes with at least one object
        while level[0].shape[1] > 1:
            level = (level[0].reshape(3, -1, 2).min(axis=2), level[1].reshape(3, -1, 2).max(axis=2))
            full = full.reshape(-1, 2).any(axis=1)
            self.levels.append(level)
            self.full.append(full)
        self.levels.reverse()
        self.full.reverse()
        #: per level, how many nodes hold an object: they come first (the objects fill the
        #: leaves from the left), so a node is empty exactly when its index is not below it
        self.n_full = [int(f.sum()) for f in self.full]
        #: per level, (6, 2, 2^(l-1)): lo and hi as rows, the two children of each node of
        #: the level above side by side (one gather per level for both); the root (6, 1, 1)
        self.rows = [np.concatenate((lo, hi)).reshape(6, -1, 2).transpose(0, 2, 1).copy()
                     if lo.shape[1] > 1 else np.concatenate((lo, hi)).reshape(6, 1, 1)
                     for lo, hi in self.levels]

    def batches(self, o: np.ndarray, inv_d: np.ndarray, t_lo: float, t_hi: np.ndarray,
                max_pairs: int | None = None):
        """:meth:`leaves` of all the rays, in batches of at most ``max_pairs`` pairs a
        level (default :data:`MAX_PAIRS`): yields ``(rays, (ray, leaf, t_enter))``,
        ``ray`` indexing ``rays``."""
        max_pairs = MAX_PAIRS if max_pairs is None else max_pairs
        todo = [np.arange(o.shape[1])]
        while todo:
            rays = todo.pop()
            if rays.size == o.shape[1]:  # all of them: no copies
                got = self.leaves(o, inv_d, t_lo, t_hi, max_pairs)
            else:
                got = self.leaves(np.take(o, rays, axis=1), np.take(inv_d, rays, axis=1), t_lo,
                                  t_hi[rays], max_pairs)
            if got is not None:
                yield rays, got
            else:  # too many pairs: halves (a single ray always fits: few leaves)
                half = rays.size // 2
                todo += [rays[half:], rays[:half]]

    def leaves(self, o: np.ndarray, inv_d: np.ndarray, t_lo: np.ndarray | float,
               t_hi: np.ndarray, max_pairs: int | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The leaves each ray meets within ``[t_lo, t_hi]``: pairs (ray, leaf, t_enter).

        ``o`` and ``inv_d`` (3, N) float64, ``inv_d = 1/d`` (±inf for a zero component);
        ``t_hi`` (N,) may be inf. The pairs come grouped by ray in no particular order.
        An axis along which a ray lies exactly in a face plane (0·inf) sets no bound:
        the NaN it makes is ignored by ``fmax``/``fmin``.
        """
        n = o.shape[1]
        # o, 1/d, t_lo, t_hi as rows of one array: one gather per level
        rays = np.empty((8, n))
        rays[:3], rays[3:6], rays[6], rays[7] = o, inv_d, t_lo, t_hi
        ray = np.arange(n)
        node = np.zeros(n, dtype=np.int64)
        enter = np.zeros(0)
        for lvl, boxes in enumerate(self.rows):
            # the children of every surviving pair (the root for the first level), tested
            # against the pair's ray: (2, P) for the pairs' left and right children
            if lvl:
                if max_pairs is not None and 2 * ray.size > max_pairs and n > 1:
                    return None
                r, b = np.take(rays, ray, axis=1), np.take(boxes, node, axis=2)
            else:
                r, b = rays, np.broadcast_to(boxes[:, :, :1], (6, 1, n)).copy()
            org, inv = r[:3, None], r[3:6, None]  # (3, 1, P): the same for both children
            with np.errstate(invalid="ignore"):
                b[:3] -= org
                b[3:] -= org
                b[:3] *= inv
                b[3:] *= inv
            near = np.minimum(b[:3], b[3:])
            far = np.maximum(b[:3], b[3:], out=b[3:])
            enter = np.fmax(r[6], near[0])
            np.fmax(enter, near[1], out=enter)
            np.fmax(enter, near[2], out=enter)
            leave = np.fmin(r[7], far[0])
            np.fmin(leave, far[1], out=leave)
            np.fmin(leave, far[2], out=leave)
            keep = enter <= leave
            child = 2 * node if lvl else node
            if self.n_full[lvl] < boxes.shape[1] * boxes.shape[2]:
                # an empty box (+inf, -inf) would pass the slabs
                keep[0] &= child < self.n_full[lvl]
                if lvl:
                    keep[1] &= child + 1 < self.n_full[lvl]
            pair, side = np.nonzero(keep.T)  # by pair, left child first: grouped by ray
            ray, node, enter = ray[pair], child[pair] + side, enter[side, pair]
        return ray, node, enter


def ranks(group: np.ndarray) -> np.ndarray:
    """Position of each element within its run of equal values of a sorted ``group``."""
    n = group.size
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    start = np.flatnonzero(np.r_[True, group[1:] != group[:-1]])
    first = np.repeat(start, np.diff(np.r_[start, n]))
    return np.arange(n) - first
