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
from operator import attrgetter

import numpy as np

from . import precision
from .hits import Hits
from .object_tests import count_within, filter_power, first_positive, reach, segment_hits
from .scene import Scene
from .segments import ShadowSegments
from .shapes.base import Shape
from .shapes.sphere import Sphere
from .tree_queries import TreeQueries
from .vec import cols, dot, norm, rgb, set_cols

#: Bounded objects from which the queries go through a BVH instead of the linear scan:
#: measured where the two cost the same (docs/speed.md, "Many objects": with a point light,
#: tree / scan 1.19 at 48 objects, 0.83 at 64).
BVH_MIN_OBJECTS = 64
#: With an extended light (more than one shadow ray per shading point) the threshold is this
#: many times higher (640): there the scan's per-point culling (:meth:`World.occluder_masks`)
#: saves more than the tree, which traces every shadow ray (measured, a 64-point sphere light
#: over the bench scene: tree / scan 3.2 at 128 objects, 1.29 at 512, 0.20 at 2048).
EXTENDED_LIGHT_FACTOR = 10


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
        self.shapes = (list(map(attrgetter("shape"), scene.objects)) if dtype == np.float64
                       else [precision.cast_attributes(o.shape, dtype) for o in scene.objects])
        if dtype != np.float64:
            for o, shape in zip(scene.objects, self.shapes, strict=True):
                _probe(shape, dtype, f"objects[{o.index}]")
        #: the scene's plain spheres as arrays (bulk_objects.PlainSpheres) when they are
        #: still its objects and the render is float64, else None
        block = scene.plain_spheres
        self.plain = (block if block is not None and dtype == np.float64
                      and block.matches(scene.objects) else None)
        k = len(scene.objects)
        # the materials' constants once per distinct material, then one row per object
        distinct, which = _distinct_materials(scene.objects)

        def col(attr, dt=dtype):
            return np.array([getattr(m, attr) for m in distinct], dtype=dt).reshape(-1)[which]

        def rgb(attr):
            per = np.array([getattr(m, attr) for m in distinct], dtype=dtype).reshape(-1, 3)
            return per[which].T.copy()

        # Bounding spheres, slightly inflated, of every bounded shape (None: unbounded).
        # Even for a sphere the cheap bound test pays: most rays miss, and the exact
        # roots then run on the few that pass.
        spheres = bounding_spheres(self.shapes, self.plain)
        #: the factor the bounding spheres' radii are grown by
        self.bound_growth = 1 + max(1e-9, 64 * self.precision.eps)
        self.bounds: list[tuple[np.ndarray, float] | None] = self._grown(spheres)
        self.table = ObjectTable(
            color=rgb("color"), ka=col("ka"), kd=col("kd"), ks_color=rgb("specular"),
            n=col("n"), kr=col("kr"), kt=col("kt"), filter=rgb("filter"), ior=col("ior"),
            closed=np.fromiter(map(attrgetter("closed"), self.shapes), dtype=bool, count=k),
            magnitude=_magnitudes(self.shapes, spheres, dtype, self.plain),
        )
        kt = col("kt", np.float64)  # the scene's values, as the materials hold them
        self.opaque = np.flatnonzero(kt == 0.0).tolist()
        # shapes with occlusion certificates (Shape.occludes, Shape.clears), tried before
        # their roots
        kinds = {cls: cls.occludes is not Shape.occludes or cls.clears is not Shape.clears
                 for cls in set(map(type, self.shapes))}
        self.certified = ({i for i, sh in enumerate(self.shapes) if kinds[type(sh)]}
                          if any(kinds.values()) else set())
        self.transparent = np.flatnonzero(kt > 0.0).tolist()
        # filters equal in all channels: they keep a one-row transmittance one row
        f = self.table.filter
        self.gray = np.all(f == f[0], axis=0).tolist()
        self.unbounded = [i for i, b in enumerate(self.bounds) if b is None]
        bounded = k - len(self.unbounded)
        #: the bounded objects' queries through a BVH (tree_queries.py), or None: the scan
        self.tree = (TreeQueries.build(self) if bounded and bounded >= self.bvh_threshold(scene)
                     else None)
        self.bvh = None if self.tree is None else self.tree.bvh
        self.shadow_culling = type(self).shadow_culling and self.bvh is None

    def _grown(self, spheres: list) -> list[tuple[np.ndarray, float] | None]:
        """The bounding spheres with their radii times :attr:`bound_growth` (the rows of
        :attr:`plain`, None in ``spheres``, from its arrays)."""
        grow = self.bound_growth
        out = [None if bs is None else (bs[0], bs[1] * grow) for bs in spheres]
        if self.plain is not None:
            grown = zip(map(attrgetter("centre"), self.plain.shapes),
                        (self.plain.radii * grow).tolist(), strict=True)
            for i, b in zip(self.plain.index.tolist(), grown, strict=True):
                out[i] = b
        return out

    @classmethod
    def bvh_threshold(cls, scene: Scene) -> int:
        """Bounded objects from which ``scene``'s queries go through the BVH:
        :attr:`bvh_min_objects`, times :data:`EXTENDED_LIGHT_FACTOR` with an extended light."""
        extended = any(light.shadow_rays_per_point > 1 for light in scene.lights)
        return cls.bvh_min_objects * (EXTENDED_LIGHT_FACTOR if extended else 1)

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
        if self.tree is not None:
            yield from self.tree.groups(obj)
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
        scan = self.unbounded if self.tree is not None else range(len(self.shapes))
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
        if self.tree is not None:
            self.tree.lower_nearest(o, d, t_min, t_best, obj)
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
        :meth:`occluder_masks`; a ray is in at most one of them per object). With a BVH
        there is no culling (``shadow_culling`` is off): both are None.
        """
        if self.tree is not None:
            return self.tree.transmittance(o, d, t_max, filter_mode)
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
            crossings = count_within(r, seg.t_max[rays])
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
        per = s if filter_mode == "object" else filter_power(s, cols(crossings, hit))
        left = cols(trans, g) * per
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
            gone.append(cols(rays, segment_hits(self.shapes[i], i in self.certified,
                                                o_i, d_i, tm)))
        also = seg.crossing(i)
        if also is not None:
            gone.append(also)
        return np.concatenate(gone) if gone else np.zeros(0, dtype=np.int64)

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


def _distinct_materials(objects) -> tuple[list, np.ndarray]:
    """The distinct materials of ``objects`` (in order of first use) and each object's
    row among them."""
    mats = list(map(attrgetter("material"), objects))
    ids = list(map(id, mats))
    distinct = list(dict(zip(ids, mats, strict=True)).values())
    slot = {id(m): j for j, m in enumerate(distinct)}
    return distinct, np.fromiter(map(slot.__getitem__, ids), dtype=np.int64, count=len(ids))


def bounding_spheres(shapes: list[Shape], plain=None) -> list[tuple[np.ndarray, float] | None]:
    """Per shape, the ``(centre, radius)`` of :meth:`Shape.bounding_sphere`, or None for
    an unbounded shape; a plain sphere (exactly :class:`Sphere`) is its own bound, read
    from its attributes without building the record (the same two objects). The rows of
    ``plain`` (a :class:`~reference_tracer.bulk_objects.PlainSpheres` of these shapes)
    are left None: their bounds are its arrays."""
    if plain is None:
        return [(sh.centre, sh.radius) if type(sh) is Sphere else _bounding_sphere(sh)
                for sh in shapes]
    rest = np.ones(len(shapes), dtype=bool)
    rest[plain.index] = False
    out: list[tuple[np.ndarray, float] | None] = [None] * len(shapes)
    for i in np.flatnonzero(rest).tolist():
        sh = shapes[i]
        out[i] = (sh.centre, sh.radius) if type(sh) is Sphere else _bounding_sphere(sh)
    return out


def _bounding_sphere(shape: Shape) -> tuple[np.ndarray, float] | None:
    bs = shape.bounding_sphere()
    return None if bs is None else (bs.centre, bs.radius)


def _magnitudes(shapes: list[Shape], spheres: list, dtype, plain=None) -> np.ndarray:
    """:meth:`Shape.magnitude` of every shape, from its bounding sphere ``spheres[i]``
    (centre, radius) already computed; in one pass over the float64 centres where the
    shape keeps the base method (the same max and sum per shape), else by the shape's own
    method. The rows of ``plain`` (a :class:`~reference_tracer.bulk_objects.PlainSpheres`
    of these shapes) are taken from its arrays: the same numbers, the same max and sum."""
    out = np.zeros(len(shapes), dtype=dtype)
    base_method = {cls: cls.magnitude is Shape.magnitude for cls in set(map(type, shapes))}
    known = np.zeros(len(shapes), dtype=bool)
    if plain is not None and Sphere.magnitude is Shape.magnitude:
        out[plain.index] = np.max(np.abs(plain.centres), axis=1) + plain.radii
        known[plain.index] = True
    base = [i for i in np.flatnonzero(~known).tolist()
            if (bs := spheres[i]) is not None and base_method[type(shapes[i])]
            and bs[0].dtype == np.float64 and isinstance(bs[1], float)]
    if base:
        c = np.concatenate([spheres[i][0] for i in base], axis=1)
        out[base] = np.max(np.abs(c), axis=0) + np.array([spheres[i][1] for i in base])
        known[base] = True
    for i in np.flatnonzero(~known).tolist():
        out[i] = shapes[i].magnitude()
    return out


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
