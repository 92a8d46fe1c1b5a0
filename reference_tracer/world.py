"""Ray queries against all the objects of a scene: nearest hit and shadow transmittance.

The world is the closest-hit reduction over its shapes (a few analytic objects, so a
linear list beats any acceleration structure). Both queries are built on each shape's
``roots``; they differ in what they keep:

* :meth:`World.nearest` keeps the first root ``t > 0`` over all objects;
* :meth:`World.transmittance` multiplies the filters of everything between a shading
  point and a light (formula sheet §2): an opaque object gives 0; a transparent one
  multiplies by ``S = kt·color`` once (``filter = "object"``, the chapter) or once per
  surface crossing (``filter = "surface"``, POV-Ray). Opaque objects are tested first,
  and a ray whose light is already 0 is dropped from the remaining tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scene import Scene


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


def first_positive(r: np.ndarray) -> np.ndarray:
    """The smallest root ``> 0`` of an ascending ``(K, N)`` root stack (inf if none)."""
    t = np.where(r[-1] > 0.0, r[-1], np.inf)
    for k in range(r.shape[0] - 2, -1, -1):
        t = np.where(r[k] > 0.0, r[k], t)
    return t


class World:
    """The geometry of a scene and its per-object constants."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.shapes = [o.shape for o in scene.objects]
        mats = [o.material for o in scene.objects]
        k = len(mats)

        def col(attr):
            return np.array([getattr(m, attr) for m in mats], dtype=np.float64).reshape(k)

        self.table = ObjectTable(
            color=np.array([m.color for m in mats], dtype=np.float64).reshape(k, 3).T.copy(),
            ka=col("ka"), kd=col("kd"),
            ks_color=np.array([m.specular for m in mats], dtype=np.float64).reshape(k, 3).T.copy(),
            n=col("n"), kr=col("kr"), kt=col("kt"),
            filter=np.array([m.filter for m in mats], dtype=np.float64).reshape(k, 3).T.copy(),
            ior=col("ior"),
            closed=np.array([s.closed for s in self.shapes], dtype=bool),
        )
        # Bounding spheres, slightly inflated, for every bounded shape that is costlier
        # to intersect than its bounding sphere (everything but spheres and planes).
        self.bounds: list[tuple[np.ndarray, float] | None] = []
        for shape in self.shapes:
            bs = shape.bounding_sphere() if shape.kind != "sphere" else None
            self.bounds.append(None if bs is None else (bs.centre, bs.radius * (1 + 1e-9)))
        self.opaque = [i for i in range(k) if mats[i].kt == 0.0]
        self.transparent = [i for i in range(k) if mats[i].kt > 0.0]

    def candidates(self, i: int, o: np.ndarray, d: np.ndarray,
                   t_max: np.ndarray | None = None) -> np.ndarray | None:
        """Indices of the rays that reach object i's bounding sphere within ``(0, t_max)``.

        None means "all rays" (an unbounded shape, or one as cheap as its bound).
        """
        bound = self.bounds[i]
        if bound is None:
            return None
        c, r = bound
        oc0, oc1, oc2 = c[0] - o[0], c[1] - o[1], c[2] - o[2]
        b = oc0 * d[0] + oc1 * d[1] + oc2 * d[2]
        q0, q1, q2 = oc0 - b * d[0], oc1 - b * d[1], oc2 - b * d[2]
        near = (q0 * q0 + q1 * q1 + q2 * q2 <= r * r) & (b + r > 0.0)
        if t_max is not None:
            near &= b - r < t_max
        return np.flatnonzero(near)

    def nearest(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit distance ``t > 0`` (inf on a miss) and object index (-1 on a miss)."""
        n = o.shape[1]
        t_best = np.full(n, np.inf)
        obj = np.full(n, -1, dtype=np.int64)
        for i, shape in enumerate(self.shapes):
            idx = self.candidates(i, o, d)
            if idx is None:
                t = first_positive(shape.roots(o, d))
                closer = t < t_best
                t_best = np.where(closer, t, t_best)
                obj[closer] = i
            elif idx.size:
                t = first_positive(shape.roots(o[:, idx], d[:, idx]))
                closer = t < t_best[idx]
                t_best[idx[closer]] = t[closer]
                obj[idx[closer]] = i
        return t_best, obj

    def transmittance(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray,
                      filter_mode: str) -> np.ndarray:
        """Light fraction ``(3, N)`` that reaches ``o + t_max·d`` from ``o`` along ``d``."""
        n = o.shape[1]
        trans = np.ones((3, n))
        alive = np.arange(n)
        for i in self.opaque:
            if alive.size == 0:
                return trans
            rays = self._near(i, o, d, t_max, alive)
            if rays.size == 0:
                continue
            r = self.shapes[i].roots(o[:, rays], d[:, rays])
            tm = t_max[rays]
            blocked = (r[0] > 0.0) & (r[0] < tm)
            for k in range(1, r.shape[0]):
                blocked |= (r[k] > 0.0) & (r[k] < tm)
            if blocked.any():
                trans[:, rays[blocked]] = 0.0
                alive = alive[trans[0, alive] + trans[1, alive] + trans[2, alive] > 0.0]
        for i in self.transparent:
            if alive.size == 0:
                break
            rays = self._near(i, o, d, t_max, alive)
            if rays.size == 0:
                continue
            r = self.shapes[i].roots(o[:, rays], d[:, rays])
            tm = t_max[rays]
            crossings = ((r > 0.0) & (r < tm)).sum(axis=0)
            hit = crossings > 0
            if not hit.any():
                continue
            s = self.table.filter[:, i : i + 1]
            idx = rays[hit]
            if filter_mode == "object":
                trans[:, idx] *= s
            else:
                trans[:, idx] *= s ** crossings[hit]
            dead = ~np.any(trans[:, alive] > 0.0, axis=0)
            alive = alive[~dead]
        return trans

    def _near(self, i, o, d, t_max, alive) -> np.ndarray:
        """The rays of ``alive`` that can reach object i before ``t_max``."""
        sub = self.candidates(i, o[:, alive], d[:, alive], t_max[alive])
        return alive if sub is None else alive[sub]
