"""Ray queries against all the objects of a scene: nearest hit and shadow transmittance.

The world is the closest-hit reduction over its shapes (a few analytic objects, so a
linear list beats any acceleration structure). Both queries are built on each shape's
``roots``; they differ in what they keep:

* :meth:`World.nearest` keeps the first root ``t > 0`` over all objects;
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
from .hits import Hits
from .scene import Scene
from .shapes.base import Shape
from .vec import cols, dot, norm, rgb, set_cols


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
        self.precision = precision.named(scene.image.precision)
        dtype = self.dtype = self.precision.dtype
        self.shapes = [precision.cast_attributes(o.shape, dtype) for o in scene.objects]
        if dtype != np.float64:
            for o, shape in zip(scene.objects, self.shapes, strict=True):
                _probe(shape, dtype, f"objects[{o.index}]")
        mats = [o.material for o in scene.objects]
        k = len(mats)

        def col(attr):
            return np.array([getattr(m, attr) for m in mats], dtype=dtype).reshape(k)

        def rgb(attr):
            return np.array([getattr(m, attr) for m in mats], dtype=dtype).reshape(k, 3).T.copy()

        self.table = ObjectTable(
            color=rgb("color"), ka=col("ka"), kd=col("kd"), ks_color=rgb("specular"),
            n=col("n"), kr=col("kr"), kt=col("kt"), filter=rgb("filter"), ior=col("ior"),
            closed=np.array([s.closed for s in self.shapes], dtype=bool),
            magnitude=np.array([s.magnitude() for s in self.shapes], dtype=dtype),
        )
        # Bounding spheres, slightly inflated, of every bounded shape (None: unbounded).
        # Even for a sphere the cheap bound test pays: most rays miss, and the exact
        # roots then run on the few that pass.
        grow = 1 + max(1e-9, 64 * self.precision.eps)
        self.bounds: list[tuple[np.ndarray, float] | None] = []
        for shape in self.shapes:
            bs = shape.bounding_sphere()
            self.bounds.append(None if bs is None else (bs.centre, bs.radius * grow))
        self.opaque = [i for i in range(k) if mats[i].kt == 0.0]
        # shapes with occlusion certificates (Shape.occludes, Shape.clears), tried before
        # their roots
        self.certified = {i for i, sh in enumerate(self.shapes)
                          if type(sh).occludes is not Shape.occludes
                          or type(sh).clears is not Shape.clears}
        self.transparent = [i for i in range(k) if mats[i].kt > 0.0]
        # filters equal in all channels: they keep a one-row transmittance one row
        self.gray = [bool(np.all(self.table.filter[:, i] == self.table.filter[0, i]))
                     for i in range(k)]

    def candidates(self, i: int, o: np.ndarray, d: np.ndarray,
                   t_max: np.ndarray | None = None) -> np.ndarray | None:
        """Indices of the rays that reach object i's bounding sphere within ``(0, t_max)``.

        None means "all rays" (an unbounded shape).
        """
        bound = self.bounds[i]
        if bound is None:
            return None
        c, r = bound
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
        return np.flatnonzero(near)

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
        """The first hits of rays ``o + t·d`` (3, N), ``t > 0``, prepared for shading."""
        t, obj = self.nearest(o, d)
        ray = np.flatnonzero(obj >= 0)
        t, obj, dh = t[ray], obj[ray], cols(d, ray)
        p = cols(o, ray) + t * dh
        normal = np.empty_like(p)
        for i in np.flatnonzero(np.bincount(obj, minlength=len(self.shapes))):
            m = np.flatnonzero(obj == i)
            p_i = self.shapes[i].refine(cols(p, m))
            set_cols(p, m, p_i)
            set_cols(normal, m, self.shapes[i].normal(p_i))
        front = dot(dh, normal) < 0.0
        # N faces the incoming ray (docs/chapter-formulas.md §1)
        facing = np.where(front, normal, -normal)
        return Hits(ray, t, p, normal, facing, front, obj, self.table)

    def nearest(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit distance ``t > 0`` (inf on a miss) and object index (-1 on a miss)."""
        n = o.shape[1]
        t_best = np.full(n, np.inf, dtype=self.dtype)
        obj = np.full(n, -1, dtype=np.int64)
        for i, shape in enumerate(self.shapes):
            idx = self.candidates(i, o, d)
            if idx is None:
                t = first_positive(shape.roots(o, d))
                closer = t < t_best
                t_best = np.where(closer, t, t_best)
                set_cols(obj, closer, i)
            elif idx.size:
                t = first_positive(shape.roots(cols(o, idx), cols(d, idx)))
                closer = np.flatnonzero(t < t_best[idx])
                won = idx[closer]
                t_best[won] = t[closer]
                obj[won] = i
        return t_best, obj

    def transmittance(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray,
                      filter_mode: str, maybe: list[np.ndarray | None] | None = None,
                      crossed: list[np.ndarray | None] | None = None) -> np.ndarray:
        """Light fraction ``(C, N)`` that reaches ``o + t_max·d`` from ``o`` along ``d``.

        ``C`` is 3 (r, g, b), or 1 when no ray crossed a coloured filter: then the one
        row is every channel's value, bit for bit (it broadcasts against colours).
        ``maybe`` optionally gives, per object, a boolean mask over the rays outside
        which the object certainly does not block, and ``crossed`` the rays that surely
        cross its surface once without needing its roots (both from
        :meth:`occluder_masks`; a ray is in at most one of them per object).
        """
        n = o.shape[1]
        trans = np.ones((1, n), dtype=self.dtype)
        alive = np.ones(n, dtype=bool)
        n_alive = n
        for i in self.opaque:
            if n_alive == 0:
                return trans
            gone = self._blocked(i, o, d, t_max, alive, n_alive,
                                 None if maybe is None else maybe[i],
                                 None if crossed is None else crossed[i])
            if gone.size:
                set_cols(trans, gone, 0.0)
                alive[gone] = False
                n_alive -= gone.size
        for i in self.transparent:
            if n_alive == 0:
                break
            rays, r = self._roots_near(i, o, d, t_max, alive, n_alive,
                                       None if maybe is None else maybe[i])
            if r is None:
                rays, crossings = rays[:0], np.zeros(0, dtype=np.int64)
            else:
                crossings = ((r > 0.0) & (r < t_max[rays])).sum(axis=0)
            if crossed is not None and crossed[i] is not None:
                also = np.flatnonzero(crossed[i] & alive)
                rays = np.concatenate((rays, also))
                crossings = np.concatenate((crossings, np.ones(also.size, dtype=np.int64)))
            hit = crossings > 0
            if not hit.any():
                continue
            g = cols(rays, hit)
            s = self.table.filter[:, i : i + 1]
            if self.gray[i]:
                s = s[:1]
            elif trans.shape[0] == 1:
                trans = rgb(trans)
            left = cols(trans, g) * (s if filter_mode == "object" else s ** cols(crossings, hit))
            set_cols(trans, g, left)
            if not np.all(s > 0.0):  # a black channel may leave nothing to trace further
                dead = g[~np.any(left > 0.0, axis=0)]
                alive[dead] = False
                n_alive -= dead.size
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

    def _blocked(self, i, o, d, t_max, alive, n_alive, maybe, crossed) -> np.ndarray:
        """Indices of the live rays that opaque object i blocks: those its roots (or its
        certificates, Shape.occludes and Shape.clears) put in ``(0, t_max)``, and
        ``crossed``."""
        gone = []
        rays = self._near(i, o, d, t_max, alive, n_alive, maybe)
        if rays is None:  # every ray, no copy
            rays, o_i, d_i, tm = np.arange(o.shape[1]), o, d, t_max
        elif rays.size:
            o_i, d_i, tm = cols(o, rays), cols(d, rays), t_max[rays]
        if rays.size:
            shape = self.shapes[i]
            rest = None  # the rays the roots decide (None: all)
            sure = shape.occludes(o_i, d_i, tm) if i in self.certified else None
            if sure is not None:
                rest = np.flatnonzero(~sure)
                o_i, d_i, tm = cols(o_i, rest), cols(d_i, rest), tm[rest]
            clear = shape.clears(o_i, d_i, tm) if i in self.certified else None
            if clear is not None:
                left = np.flatnonzero(~clear)
                rest = left if rest is None else rest[left]
                o_i, d_i, tm = cols(o_i, left), cols(d_i, left), tm[left]
            r = shape.roots(o_i, d_i)
            hit = (r[0] > 0.0) & (r[0] < tm)
            for k in range(1, r.shape[0]):
                hit |= (r[k] > 0.0) & (r[k] < tm)
            if rest is not None:
                verdict = np.zeros(rays.size, dtype=bool) if sure is None else sure
                verdict[rest] = hit
                hit = verdict
            gone.append(cols(rays, hit))
        if crossed is not None:
            gone.append(np.flatnonzero(crossed & alive))
        return np.concatenate(gone) if gone else np.zeros(0, dtype=np.int64)

    def _roots_near(self, i, o, d, t_max, alive, n_alive, maybe):
        """Indices of the live rays that reach object i's bounding sphere, and their roots."""
        rays = self._near(i, o, d, t_max, alive, n_alive, maybe)
        if rays is None:
            return np.arange(alive.size), self.shapes[i].roots(o, d)
        if rays.size == 0:
            return rays, None
        return rays, self.shapes[i].roots(cols(o, rays), cols(d, rays))

    def _near(self, i, o, d, t_max, alive, n_alive, maybe) -> np.ndarray | None:
        """Indices of the live rays (``maybe`` among them, if given) that reach object
        i's bounding sphere within ``t_max``; None for every ray."""
        if maybe is None and n_alive == alive.size:
            return self.candidates(i, o, d, t_max)
        pre = np.flatnonzero(alive if maybe is None else alive & maybe)
        if pre.size == 0:
            return pre
        sub = self.candidates(i, cols(o, pre), cols(d, pre), t_max[pre])
        return pre if sub is None else pre[sub]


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
