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
        self.opaque = [i for i in range(k) if mats[i].kt == 0.0]
        self.transparent = [i for i in range(k) if mats[i].kt > 0.0]

    def nearest(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit distance ``t > 0`` (inf on a miss) and object index (-1 on a miss)."""
        n = o.shape[1]
        t_best = np.full(n, np.inf)
        obj = np.full(n, -1, dtype=np.int64)
        for i, shape in enumerate(self.shapes):
            r = shape.roots(o, d)
            t = np.where(r > 0.0, r, np.inf).min(axis=0)
            closer = t < t_best
            t_best = np.where(closer, t, t_best)
            obj[closer] = i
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
            r = self.shapes[i].roots(o[:, alive], d[:, alive])
            blocked = ((r > 0.0) & (r < t_max[alive])).any(axis=0)
            if blocked.any():
                trans[:, alive[blocked]] = 0.0
                alive = alive[~blocked]
        for i in self.transparent:
            if alive.size == 0:
                break
            r = self.shapes[i].roots(o[:, alive], d[:, alive])
            crossings = ((r > 0.0) & (r < t_max[alive])).sum(axis=0)
            hit = crossings > 0
            if not hit.any():
                continue
            s = self.table.filter[:, i : i + 1]
            idx = alive[hit]
            if filter_mode == "object":
                trans[:, idx] *= s
            else:
                trans[:, idx] *= s ** crossings[hit]
            dead = ~np.any(trans[:, alive] > 0.0, axis=0)
            alive = alive[~dead]
        return trans
