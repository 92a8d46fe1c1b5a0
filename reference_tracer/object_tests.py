"""Ray tests of one object, shared by the linear scan and the BVH (world.py, tree_queries.py).

Both paths of :class:`~reference_tracer.world.World` decide a (ray, object) pair with
these same functions on the same numbers, which is why they give the same bits: the
bounding-sphere test (:func:`reach`), the first root past ``t_min``
(:func:`first_positive`), and a shadow segment's verdict (:func:`segment_hits`,
:func:`crossings`).
"""

from __future__ import annotations

import numpy as np

from .shapes.base import Shape
from .vec import cols, dot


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


def segment_hits(shape: Shape, certified: bool, o: np.ndarray, d: np.ndarray,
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


def crossings(shape: Shape, o: np.ndarray, d: np.ndarray, tm: np.ndarray) -> np.ndarray:
    """Surface crossings of each segment ``o + t·d``, ``0 < t < tm``, by its roots."""
    return count_within(shape.roots(o, d), tm)


def count_within(r: np.ndarray, tm: np.ndarray) -> np.ndarray:
    """Per column of roots ``r`` (k, N), how many lie in ``0 < t < tm``."""
    return ((r > 0.0) & (r < tm)).sum(axis=0)


def filter_power(s: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``s ** n`` for a filter colour ``s`` ((C, 1) or (C, K)) and crossing counts ``n``
    (K,), integers >= 1, by exact repeated squaring (docs/architecture.md, "Filter powers").

    Not ``np.power``: with AVX-512, numpy's float64 power is a SIMD routine that is not
    correctly rounded, and which routine runs depends on the operands' memory layout, so
    the same (s, n) could differ by an ulp between the scan and the BVH. Products are
    correctly rounded in every routine: each entry depends only on its own s and n.
    """
    out = np.ones((s.shape[0], n.size), dtype=s.dtype)
    base = np.broadcast_to(s, out.shape)
    e = np.asarray(n, dtype=np.int64)
    while e.any():
        out = np.where((e & 1) == 1, out * base, out)  # 1·x is x: the first factor is exact
        e = e >> 1
        if e.any():
            base = base * base
    return out
