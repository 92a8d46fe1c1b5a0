"""The Whitted integrator, run wavefront-style: each generation of rays as one batch.

Per generation: nearest hit → background for misses → hit points, normals and
materials → direct light with shadow rays (docs/chapter-formulas.md §2, §3) → reflected and
refracted children (§11). Every stage runs on the whole batch; per-pixel sums are
exact (:mod:`reference_tracer.pixel_sums`), so the image does not depend on how pixels
are batched, split at the ray cap or among workers.

Recursion depth (docs/chapter-formulas.md §11): camera rays are at level 1; a hit at level L
spawns children only if L < ``max_depth``, at level L + 1 (or L for an index-matched
transmission under the ``povray`` convention). A ray past the limit contributes black,
as in SIMRenderer and POV-Ray. Rays whose weight (the largest channel of their
throughput) falls below ``min_weight`` are not spawned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import limits, pixel_sums, precision
from .hits import Hits
from .lights.base import POINTS_PER_RECORD
from .media import Media, grow
from .optics import reflect, refract
from .ray_tree import check_ray_tree
from .scene import Scene
from .shadows import Visibility
from .stats import RenderStats
from .vec import cols, dot, normalize, set_cols
from .world import World

#: Lights count only where ``N·L̂`` exceeds this (POV-Ray's ``ComputeOneDiffuseLight``
#: uses the same 1e-10; it keeps a highlight off a terminator where N·L̂ is rounding noise).
MIN_COS_LIGHT = 1e-10

#: Share of a batch's hits with a highlight above which the highlight is computed for
#: every hit rather than gathered for those (measured on the sphere-light scene).
SPEC_DENSE = 0.5



@dataclass
class Generation:
    """One generation of rays in flight: structure of arrays, ``N`` rays."""

    o: np.ndarray  # (3, N)
    d: np.ndarray  # (3, N) unit
    weight: np.ndarray  # (3, N) throughput
    pixel: np.ndarray  # (N,) flat pixel index
    level: np.ndarray  # (N,) recursion level, camera rays = 1
    stack: np.ndarray  # (D, N) object indices of the media entered, -1 = none (media.py)
    depth: np.ndarray  # (N,) number of media on the stack

    @property
    def size(self) -> int:
        return self.pixel.shape[0]

    def take(self, idx: np.ndarray) -> Generation:
        return Generation(cols(self.o, idx), cols(self.d, idx), cols(self.weight, idx),
                          self.pixel[idx], self.level[idx], cols(self.stack, idx), self.depth[idx])


def concat(gens: list[Generation]) -> Generation | None:
    gens = [g for g in gens if g is not None and g.size]
    if not gens:
        return None
    if len(gens) == 1:
        return gens[0]
    rows = max(g.stack.shape[0] for g in gens)  # medium stacks may have grown apart
    return Generation(
        np.concatenate([g.o for g in gens], axis=1), np.concatenate([g.d for g in gens], axis=1),
        np.concatenate([g.weight for g in gens], axis=1),
        np.concatenate([g.pixel for g in gens]), np.concatenate([g.level for g in gens]),
        np.concatenate([grow(g.stack, rows) for g in gens], axis=1),
        np.concatenate([g.depth for g in gens]),
    )


def split(g: Generation) -> list[Generation]:
    """Two parts of a generation: by pixel ranges (each pixel's rays stay together, in
    order, so its sums are unchanged), or, for rays of one pixel only, by halves."""
    lo, hi = int(g.pixel.min()), int(g.pixel.max())
    if lo == hi:
        half = np.arange(g.size) < g.size // 2
    else:
        half = g.pixel <= (lo + hi) // 2
    return [g.take(np.flatnonzero(half)), g.take(np.flatnonzero(~half))]


#: Working-set budget of one render process in bytes, the final image excluded.
MEMORY_BUDGET = limits.MEMORY_BUDGET


def ray_cap(scene: Scene, budget: int = MEMORY_BUDGET, tree: bool = False) -> int:
    """Rays per generation whose temporaries fit in a quarter of ``budget``.

    Per ray: its state (origin, direction, weight, pixel, level, medium stack of at most
    one row per closed transparent solid), its hit, and for the costliest light k
    samples (~30 floats each) with R shadow rays per sample (~15 floats and one culling
    byte per object each, unless the World queries a BVH: ``tree``, :attr:`World.tree`).
    """
    n_obj = len(scene.objects)
    if tree:
        n_obj = 0  # a BVH, no culling masks; its pairs are bounded apart (bvh.MAX_PAIRS)
    rows = sum(o.material.kt > 0 and o.shape.closed for o in scene.objects)
    per_light = [1 * 240 + 1 * (120 + n_obj)]
    for light in scene.lights:
        k = min(POINTS_PER_RECORD, light.shadow_rays_per_point or 1)
        r = POINTS_PER_RECORD if not light.shadow_rays_follow_shading else 1
        k = 1 if r > 1 else k
        per_light.append(k * 240 + k * r * (120 + n_obj))
    per_ray = 8 * (30 + max(rows, 8)) + max(per_light)
    return max(1024, (budget // 4) // per_ray)


class Integrator:
    """Shades batches of camera rays for one scene."""

    def __init__(self, scene: Scene, world: type[World] = World):
        check_ray_tree(scene)  # time bounded by design: a tree too large is refused here
        self.scene = scene
        self.world = world(scene)
        self.dtype = dtype = self.world.dtype
        self.image = scene.image
        # the lights and constant colours in the render's precision
        self.lights = [precision.cast_attributes(light, dtype) for light in scene.lights]
        self.ambient = scene.ambient.astype(dtype)
        self.background = scene.image.background.astype(dtype)
        #: Floating-point error handling of a render: float64 keeps numpy's defaults (its
        #: code guards every division); float32 meets overflow and underflow where
        #: float64 has range to spare, and reports them as inf/0 without warnings.
        self.errstate = {} if dtype == np.float64 else {"all": "ignore"}
        self.trace_reflection = scene.needs_reflection
        self.trace_transmission = scene.needs_transmission
        self.media = Media(self.world)
        self.max_rays = ray_cap(scene, tree=self.world.tree is not None)
        # Caustics (docs/caustics.md): only a scene with [photons] builds a map, once,
        # before tiling; its targets then cast opaque shadows (the caustic replaces the
        # filtered shadow, as POV-Ray's photons).
        self.photons = None
        self.shadow_world = self.world
        if scene.photons is not None:
            from .photons.caustics import photon_map, shadow_world

            self.photons = photon_map(self.world, scene)
            self.shadow_world = shadow_world(scene, world)

    def camera_generation(self, o: np.ndarray, d: np.ndarray, pixels: np.ndarray) -> Generation:
        n = pixels.shape[0]
        stack, depth = self.media.starting(o[:, :1], n)  # solids containing the camera
        return Generation(np.ascontiguousarray(o, dtype=self.dtype),
                          d.astype(self.dtype, copy=False),
                          np.ones((3, n), dtype=self.dtype), pixels, np.ones(n, dtype=np.int64),
                          stack, depth)

    def render_pixels(self, o: np.ndarray, d: np.ndarray, pixels: np.ndarray,
                      n_pixels: int, first_pixel: int, stats: RenderStats) -> np.ndarray:
        """Radiance ``(3, n_pixels)`` for pixels ``first_pixel … first_pixel + n_pixels − 1``."""
        acc = pixel_sums.PixelSums(n_pixels, self.dtype)
        gen = self.camera_generation(o, d, pixels)
        stats.camera_rays += gen.size
        # Depth first; a generation over the ray cap is split (see :func:`split`), so
        # memory is set by the cap, not by how the ray tree branches.
        pending = [gen]
        while pending:
            g = pending.pop()
            if g.size > self.max_rays:
                pending.extend(reversed(split(g)))
                continue
            nxt = self.step(g, acc, first_pixel, stats)
            if nxt is not None and nxt.size:
                pending.append(nxt)
        return acc.total()

    # One generation ---------------------------------------------------------------
    def step(self, g: Generation, acc: pixel_sums.PixelSums, first_pixel: int,
             stats: RenderStats) -> Generation | None:
        """Shade one generation into ``acc`` and return the next one (None: done)."""
        hits = self.world.intersect(g.o, g.d)
        local_pixel = g.pixel - first_pixel
        # acc: the tile's exact per-pixel sums (pixel_sums.py)

        # Background for the rays that escape
        bg = self.background
        if hits.size < g.size and np.any(bg):
            miss = np.ones(g.size, dtype=bool)
            miss[hits.ray] = False
            miss = np.flatnonzero(miss)
            w = cols(g.weight, miss) * bg[:, None]
            # each term into its ray's pixel; acc's sums are exact, so no grouping of
            # a pixel's rays (tiles, splits at the ray cap) changes its bits
            acc.add(local_pixel[miss], w)
        if hits.size == 0:
            return None
        g = g.take(hits.ray)
        contrib = g.weight * self.direct(hits, -g.d, stats)
        if self.photons is not None:
            from .photons.caustics import caustic

            contrib = contrib + g.weight * caustic(self.photons, hits, self.dtype)
        # direct light and caustic of each hit, into its ray's pixel (exactly)
        acc.add(local_pixel[hits.ray], contrib)

        # Children: reflection and refraction (docs/chapter-formulas.md §11)
        can_recurse = g.level < self.image.max_depth
        if not can_recurse.any() or not (self.trace_reflection or self.trace_transmission):
            return None
        reflect_w = np.where(can_recurse, hits.kr, 0.0)
        refracted = None
        if self.trace_transmission:
            refracted, tir_extra = self.transmit(g, hits, can_recurse, stats)
            reflect_w = reflect_w + tir_extra
        return concat([self.reflected(g, hits, reflect_w, stats), refracted])

    def reflected(self, g: Generation, hits: Hits, weight: np.ndarray,
                  stats: RenderStats) -> Generation | None:
        """Mirror rays of the hits with ``weight > 0`` (kr, plus kt under TIR)."""
        sel = np.flatnonzero(weight > 0.0)
        if sel.size == 0:
            return None
        w = cols(g.weight, sel) * weight[sel]
        keep = w.max(axis=0) >= self.image.min_weight
        sel, w = cols(sel, keep), cols(w, keep)
        if sel.size == 0:
            return None
        d_new = reflect(cols(g.d, sel), cols(hits.facing, sel))
        stats.reflected_rays += sel.size
        return Generation(hits.spawn(d_new, sel), d_new, w, g.pixel[sel], g.level[sel] + 1,
                          cols(g.stack, sel), g.depth[sel])

    def direct(self, hits: Hits, e: np.ndarray, stats: RenderStats) -> np.ndarray:
        """Ambient + Σ lights F·[S_d max(0, N·L̂) + S_s max(0, N·H)^n].

        The chapter's direct term, docs/chapter-formulas.md §3.

        ``e`` (3, M) points from the hits toward the eye. Light samples come in records
        of shape (k, M) (lights/base.py); their visibility from :class:`Visibility`.
        """
        color = hits.color
        out = (hits.ka * color) * self.ambient[:, None]
        if not self.lights:
            return out
        n = hits.facing
        s_d = hits.kd * color
        s_s = hits.specular
        spec = np.flatnonzero(np.any(s_s > 0.0, axis=0))  # hits with a highlight
        # Where most hits have one, the highlight is computed on every column instead of
        # gathering them: the others add S_s·x = 0·x = +0 (x is finite), the same bits
        every = spec.size >= SPEC_DENSE * hits.size
        for light in self.lights:
            visibility = Visibility(self.shadow_world, light, hits, self.scene.filter_mode, stats)
            for ill in light.illuminate(hits.point):
                l_hat = ill.wi  # (3, k, M)
                n_dot_l = dot(l_hat, n)
                lit = (n_dot_l > MIN_COS_LIGHT) & (ill.factor > 0.0)
                if not lit.any():
                    continue
                f = np.where(lit, ill.factor, 0.0)  # (k, M): attenuation × profile × share
                vis = visibility(ill, lit)  # (3, k, M) or None (all 1)
                # Σ_j F_j V_j max(0, N·L̂_j) and Σ_j F_j V_j max(0, N·H_j)^n, summed over
                # the record's light points in a fixed order (the same under any tiling)
                # (f·N·L̂ without max(0, ·): f is 0 where N·L̂ ≤ 0, and a −0 term adds
                # nothing to the pixel's sum, so the image's bits are the same)
                light_sum = s_d * _sum_points(f * n_dot_l, vis)
                if every:
                    light_sum += s_s * _sum_points(
                        f * _blinn(e, l_hat, n, hits.shininess), vis)
                elif spec.size:
                    set_cols(light_sum, spec, cols(light_sum, spec) + cols(s_s, spec) * _sum_points(
                        cols(f, spec) * _blinn(cols(e, spec), cols(l_hat, spec), cols(n, spec),
                                               hits.shininess[spec]),
                        None if vis is None else cols(vis, spec)))
                out += light.color[:, None] * light_sum
        return out

    def transmit(self, g: Generation, hits: Hits, can_recurse: np.ndarray,
                 stats: RenderStats) -> tuple[Generation | None, np.ndarray | float]:
        """Refracted children and, where TIR, the weight moved to the reflected ray.

        The indices on both sides come from the ray's media (:mod:`reference_tracer.media`).
        Open shapes (disk, tube) filter but do not refract.
        """
        kt = hits.kt
        sel = np.flatnonzero(can_recurse & (kt > 0.0))
        if sel.size == 0:
            return None, 0.0
        o_idx = hits.obj[sel]
        entering = hits.front[sel]
        n_face = cols(hits.facing, sel)
        new_stack, new_depth, n1, n2 = self.media.cross(
            cols(g.stack, sel), g.depth[sel], o_idx, entering, cols(hits.point, sel), n_face)
        eta = n1 / n2

        d = cols(g.d, sel)
        t_dir, tir = refract(d, n_face, eta)
        matched = eta == 1.0
        t_dir = np.where(matched, d, t_dir)
        tir &= ~matched

        # Filter: once per object (on entering) or once per surface crossing
        tab = hits.table  # rows of the transmitting hits only
        filt = cols(tab.filter, o_idx)
        if self.scene.filter_mode == "object":
            filt = np.where(entering | ~tab.closed[o_idx], filt, 1.0)
        w = cols(g.weight, sel) * filt
        level = g.level[sel] + 1
        if self.image.depth_convention == "povray":
            level = np.where(matched, g.level[sel], level)

        # Total internal reflection: the transmitted share goes to the reflected ray
        tir_extra = np.zeros(g.size, dtype=self.dtype)
        tir_extra[sel[tir]] = kt[sel[tir]]

        ok = np.flatnonzero(~tir & (w.max(axis=0) >= self.image.min_weight))
        if ok.size == 0:
            return None, tir_extra
        stats.refracted_rays += ok.size
        s = sel[ok]
        t_ok = cols(t_dir, ok)
        return Generation(hits.spawn(t_ok, s), t_ok, cols(w, ok), g.pixel[s],
                          level[ok], cols(new_stack, ok), new_depth[ok]), tir_extra


def _blinn(e: np.ndarray, l_hat: np.ndarray, n: np.ndarray, shininess: np.ndarray
           ) -> np.ndarray:
    """``max(0, N·H)^n`` (k, M) with the half vector ``H = normalize(E + L̂)``
    (docs/chapter-formulas.md §3), for eye directions ``e`` (3, M) and light directions
    ``l_hat`` (3, k, M)."""
    h = normalize((e[:, None, :] + l_hat).reshape(3, -1)).reshape(l_hat.shape)
    return _power(np.maximum(dot(h, n), 0.0), shininess)


def _sum_points(x: np.ndarray, vis: np.ndarray | None) -> np.ndarray:
    """``Σ_j x_j·vis_j`` over the k light points of ``x`` (k, M), in order j = 0…k−1.

    Returns (M,) without visibility, (C, M) with ``vis`` (C, k, M). The products are
    one array operation; the sum is an explicit loop (numpy may sum an axis pairwise).
    """
    terms = x if vis is None else x * vis  # (k, M) or (C, k, M)
    acc = terms[..., 0, :].copy()
    for j in range(1, x.shape[0]):
        acc += terms[..., j, :]
    return acc


def _power(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``x ** n`` for ``x`` (k, M) and exponents ``n`` (M,).

    Integer exponents 1…4096 (the usual shininess) go by exact repeated squaring,
    several times faster than pow; each distinct exponent is done on its own columns,
    so a hit's value never depends on which other hits share its batch (tiling).
    """
    if n.size == 0 or np.all(n == n[0]):
        return _power_uniform(x, n)
    out = np.empty_like(x)
    for e in np.unique(n):
        which = np.flatnonzero(n == e)
        out[:, which] = _power_uniform(cols(x, which), n[which])
    return out


def _power_uniform(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    """:func:`_power` when every exponent is the same."""
    if n.size and float(n[0]).is_integer() and 0 < n[0] <= 4096:
        e = int(n[0])
        result, base = None, x
        while e:
            if e & 1:
                result = base if result is None else result * base
            e >>= 1
            if e:
                base = base * base
        return result
    return x ** n[:1]  # one broadcast exponent: the same routine whatever the batch's size
