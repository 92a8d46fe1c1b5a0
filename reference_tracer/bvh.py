"""A bounding volume hierarchy over the objects' boxes, traversed by batches of rays.

The tree is a linear BVH (Karras 2012; pbrt-v4 §7.3.3 "LBVH"): the objects are sorted
once by the Morton code of their box centres, cut into leaves of :data:`LEAF_SIZE`
consecutive objects, and the leaves paired level by level into a complete binary tree
(empty leaves pad it to a power of two and are never hit). Every level is one array of
boxes, so building is a sort and ``log2`` reductions, and a traversal step is a batch of
(ray, node) pairs: the pairs whose ray meets the node's box within ``[t_lo, t_hi]``
go on, as the two children of the node, to the next level (docs/architecture.md §BVH).

The tree only proposes candidates: which (ray, object) pairs are tested, and in which
order, never what a test gives. The box of an object contains its bounding sphere
grown by a margin far above the rounding of both the box test and the roots, so a ray
that meets the sphere meets the box, and a box entered beyond ``t_hi`` holds no root
closer than ``t_hi``.
"""

from __future__ import annotations

import numpy as np

#: Objects per leaf. Measured on the spheres-over-a-plane scene of
#: benchmarks/bench_scaling.py (docs/speed.md §Many objects): 4 and 16 are slower.
LEAF_SIZE = 8


def _morton(centre: np.ndarray) -> np.ndarray:
    """30-bit Morton codes of points (3, K), quantised in their bounding box."""
    lo = centre.min(axis=1, keepdims=True)
    span = centre.max(axis=1, keepdims=True) - lo
    q = ((centre - lo) / np.where(span > 0, span, 1.0) * 1023.0).astype(np.uint32)
    code = np.zeros(centre.shape[1], dtype=np.uint32)
    for bit in range(10):
        for axis in range(3):
            code |= ((q[axis] >> bit) & 1) << (3 * bit + (2 - axis))
    return code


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
        order = np.argsort(_morton(0.5 * (lo + hi)), kind="stable")
        n_leaves = max(1, -(-k // leaf_size))
        self.depth = int(np.ceil(np.log2(n_leaves))) if n_leaves > 1 else 0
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

    def leaves(self, o: np.ndarray, inv_d: np.ndarray, t_lo: np.ndarray | float,
               t_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The leaves each ray meets within ``[t_lo, t_hi]``: pairs (ray, leaf, t_enter).

        ``o`` and ``inv_d`` (3, N) float64, ``inv_d = 1/d`` (±inf for a zero component);
        ``t_hi`` (N,) may be inf. The pairs come grouped by ray in no particular order.
        """
        ray = np.arange(o.shape[1])
        node = np.zeros(o.shape[1], dtype=np.int64)
        lo_t = np.broadcast_to(t_lo, ray.shape)
        enter = None
        for lvl, (blo, bhi) in enumerate(self.levels):
            if lvl:  # the two children of every surviving pair
                ray, node = np.repeat(ray, 2), (2 * node[:, None] + np.arange(2)).ravel()
            keep, enter = _slabs(o, inv_d, ray, np.take(blo, node, axis=1),
                                 np.take(bhi, node, axis=1), lo_t[ray], t_hi[ray])
            keep &= self.full[lvl][node]  # an empty box (+inf, -inf) would pass the slabs
            ray, node, enter = ray[keep], node[keep], enter[keep]
        return ray, node, enter


def _slabs(o, inv_d, ray, blo, bhi, t_lo, t_hi) -> tuple[np.ndarray, np.ndarray]:
    """Which pairs' rays meet their boxes within ``[t_lo, t_hi]``, and the entry ``t``.

    An axis along which a ray lies exactly in a face plane (0·inf) sets no bound: the
    NaN it makes is ignored by ``fmax``/``fmin``.
    """
    enter = np.array(t_lo, dtype=np.float64, copy=True)
    leave = np.array(t_hi, dtype=np.float64, copy=True)
    with np.errstate(invalid="ignore"):
        for a in range(3):
            oa, ia = np.take(o[a], ray), np.take(inv_d[a], ray)
            t1 = (blo[a] - oa) * ia
            t2 = (bhi[a] - oa) * ia
            np.fmax(enter, np.minimum(t1, t2), out=enter)
            np.fmin(leave, np.maximum(t1, t2), out=leave)
    return enter <= leave, enter


def ranks(group: np.ndarray) -> np.ndarray:
    """Position of each element within its run of equal values of a sorted ``group``."""
    n = group.size
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    start = np.flatnonzero(np.r_[True, group[1:] != group[:-1]])
    first = np.repeat(start, np.diff(np.r_[start, n]))
    return np.arange(n) - first
