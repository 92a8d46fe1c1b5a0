"""The Whitted integrator, run wavefront-style: each generation of rays as one batch.

Per generation: nearest hit → background for misses → hit points, normals and
materials → direct light with shadow rays (docs/chapter-formulas.md §2, §3) → reflected and
refracted children (§11). Every stage runs on the whole batch; per-pixel sums are
accumulated in a fixed order, so the image does not depend on how pixels are batched
or split among workers.

Recursion depth (docs/chapter-formulas.md §11): camera rays are at level 1; a hit at level L
spawns children only if L < ``max_depth``, at level L + 1 (or L for an index-matched
transmission under the ``povray`` convention). A ray past the limit contributes black,
as in SIMRenderer and POV-Ray. Rays whose weight (the largest channel of their
throughput) falls below ``min_weight`` are not spawned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .media import Media
from .optics import reflect, refract
from .rays import SHADOW_END, spawn
from .scene import Scene
from .stats import RenderStats
from .vec import dot, normalize
from .world import World

#: Lights count only where ``N·L̂`` exceeds this (POV-Ray's ``ComputeOneDiffuseLight``
#: uses the same 1e-10; it keeps a highlight off a terminator where N·L̂ is rounding noise).
MIN_COS_LIGHT = 1e-10



@dataclass
class Generation:
    """One generation of rays in flight: structure of arrays, ``N`` rays."""

    o: np.ndarray  # (3, N)
    d: np.ndarray  # (3, N) unit
    weight: np.ndarray  # (3, N) throughput
    pixel: np.ndarray  # (N,) flat pixel index
    level: np.ndarray  # (N,) recursion level, camera rays = 1
    stack: np.ndarray  # (MEDIUM_STACK, N) object indices of the media entered, -1 = none
    depth: np.ndarray  # (N,) number of media on the stack

    @property
    def size(self) -> int:
        return self.pixel.shape[0]

    def take(self, idx: np.ndarray) -> Generation:
        return Generation(self.o[:, idx], self.d[:, idx], self.weight[:, idx], self.pixel[idx],
                          self.level[idx], self.stack[:, idx], self.depth[idx])


def concat(gens: list[Generation]) -> Generation | None:
    gens = [g for g in gens if g is not None and g.size]
    if not gens:
        return None
    if len(gens) == 1:
        return gens[0]
    return Generation(
        np.concatenate([g.o for g in gens], axis=1), np.concatenate([g.d for g in gens], axis=1),
        np.concatenate([g.weight for g in gens], axis=1),
        np.concatenate([g.pixel for g in gens]), np.concatenate([g.level for g in gens]),
        np.concatenate([g.stack for g in gens], axis=1), np.concatenate([g.depth for g in gens]),
    )


class Integrator:
    """Shades batches of camera rays for one scene."""

    def __init__(self, scene: Scene, world: type[World] = World):
        self.scene = scene
        self.world = world(scene)
        self.image = scene.image
        self.trace_reflection = scene.needs_reflection
        self.trace_transmission = scene.needs_transmission
        self.media = Media(self.world)

    def camera_generation(self, o: np.ndarray, d: np.ndarray, pixels: np.ndarray) -> Generation:
        n = pixels.shape[0]
        stack, depth = self.media.starting(o[:, :1], n)  # solids containing the camera
        return Generation(np.ascontiguousarray(o, dtype=np.float64), d, np.ones((3, n)), pixels,
                          np.ones(n, dtype=np.int64), stack, depth)

    def render_pixels(self, o: np.ndarray, d: np.ndarray, pixels: np.ndarray,
                      n_pixels: int, first_pixel: int, stats: RenderStats) -> np.ndarray:
        """Radiance ``(3, n_pixels)`` for pixels ``first_pixel … first_pixel + n_pixels − 1``."""
        acc = np.zeros((3, n_pixels))
        gen: Generation | None = self.camera_generation(o, d, pixels)
        stats.camera_rays += gen.size
        while gen is not None and gen.size:
            gen = self.step(gen, acc, first_pixel, stats)
        return acc

    # One generation ---------------------------------------------------------------
    def step(self, g: Generation, acc: np.ndarray, first_pixel: int,
             stats: RenderStats) -> Generation | None:
        """Shade one generation into ``acc`` and return the next one (None: done)."""
        tab = self.world.table
        t, obj = self.world.nearest(g.o, g.d)
        local_pixel = g.pixel - first_pixel
        n_acc = acc.shape[1]

        # Background for the rays that escape
        miss = obj < 0
        if miss.any():
            bg = self.image.background
            if np.any(bg):
                w = g.weight[:, miss] * bg[:, None]
                for c in range(3):
                    acc[c] += np.bincount(local_pixel[miss], w[c], minlength=n_acc)
        hit = np.flatnonzero(~miss)
        if hit.size == 0:
            return None
        g = g.take(hit)
        obj = obj[hit]
        local_pixel = local_pixel[hit]
        p = g.o + t[hit] * g.d

        # Hit points refined onto their surfaces, outward geometric normals
        n_geo = np.empty_like(p)
        for i in np.unique(obj):
            m = obj == i
            shape = self.world.shapes[i]
            p_i = shape.refine(p[:, m])
            p[:, m] = p_i
            n_geo[:, m] = shape.normal(p_i)
        front = dot(g.d, n_geo) < 0.0
        # N faces the incoming ray (docs/chapter-formulas.md §1)
        n_face = np.where(front, n_geo, -n_geo)

        # Direct illumination (docs/chapter-formulas.md §3)
        color = tab.color[:, obj]
        local = self.direct(p, n_geo, n_face, -g.d, obj, front, color, stats)
        contrib = g.weight * local
        for c in range(3):
            acc[c] += np.bincount(local_pixel, contrib[c], minlength=n_acc)

        # Children: reflection and refraction (docs/chapter-formulas.md §11)
        can_recurse = g.level < self.image.max_depth
        if not can_recurse.any() or not (self.trace_reflection or self.trace_transmission):
            return None
        reflect_w = np.where(can_recurse, tab.kr[obj], 0.0)
        refracted = None
        if self.trace_transmission:
            refracted, tir_extra = self.transmit(g, p, n_geo, n_face, front, obj, can_recurse,
                                                 stats)
            reflect_w = reflect_w + tir_extra
        reflected = self.reflected(g, p, n_geo, n_face, obj, reflect_w, stats)
        return concat([reflected, refracted])

    def reflected(self, g, p, n_geo, n_face, obj, weight, stats) -> Generation | None:
        """Mirror rays of the hits with ``weight > 0`` (kr, plus kt under TIR)."""
        sel = np.flatnonzero(weight > 0.0)
        if sel.size == 0:
            return None
        w = g.weight[:, sel] * weight[sel]
        keep = w.max(axis=0) >= self.image.min_weight
        sel, w = sel[keep], w[:, keep]
        if sel.size == 0:
            return None
        d_new = reflect(g.d[:, sel], n_face[:, sel])
        stats.reflected_rays += sel.size
        o_new = spawn(p[:, sel], n_geo[:, sel], d_new, self.world.table.magnitude[obj[sel]])
        return Generation(o_new, d_new, w, g.pixel[sel], g.level[sel] + 1, g.stack[:, sel],
                          g.depth[sel])

    def direct(self, p, n_geo, n_face, e, obj, front, color, stats) -> np.ndarray:
        """Ambient + Σ lights F·[S_d max(0, N·L̂) + S_s max(0, N·H)^n].

        docs/chapter-formulas.md §3.
        """
        tab = self.world.table
        out = (tab.ka[obj] * color) * self.scene.ambient[:, None]
        if not self.scene.lights:
            return out
        m = p.shape[1]
        kd_col = tab.kd[obj] * color
        ks_col = tab.ks_color[:, obj]
        shin = tab.n[obj]
        spec_cols = np.flatnonzero(np.any(ks_col > 0.0, axis=0))
        shin_s = shin[spec_cols]
        magnitude = tab.magnitude[obj]
        lit_origin = None
        for light in self.scene.lights:
            col = light.color[:, None]
            bounds = light.bounds()
            masks = known = None  # extended light: which objects may shadow which points
            if light.casts_shadows and bounds is not None and bounds[1] > 0.0:
                masks, known = self.world.occluder_masks(
                    p, *bounds, own=obj, front=front,
                    along_shading=light.shadow_rays_follow_shading)
            shared_origin = None
            if light.shadow_rays_per_point > 1 and light.shadow_rays_follow_shading:
                # A lit entry (N·L̂ > 0) leaves on the side N faces: all its shadow rays
                # start from the same offset point, so spawn once per shading point.
                if lit_origin is None:
                    lit_origin = spawn(p, n_geo, n_face, magnitude)
                shared_origin = lit_origin
            for ill in light.illuminate(p):
                # Entry l of the record lights shading point l % m (lights/base.py):
                # view the record as k light points × m shading points.
                k = ill.wi.shape[1] // m
                wi = ill.wi.reshape(3, k, m)
                cos_l = wi[0] * n_face[0] + wi[1] * n_face[1] + wi[2] * n_face[2]
                factor = ill.factor.reshape(k, m)
                lit = (cos_l > MIN_COS_LIGHT) & (factor > 0.0)
                act = np.flatnonzero(lit)
                if act.size == 0:
                    continue
                w = np.where(lit, factor, 0.0)  # (k, m): attenuation × profile × share
                vis = None  # (3, k, m) shadow-ray transmittance; None where all 1
                if ill.shadows and self.scene.objects:
                    ma = act % m
                    v = self.visibility(p, n_geo, magnitude, shared_origin, ma, ill, act,
                                        stats, masks)
                    if known is not None:  # filters of solids the rays surely leave
                        v = known[:, ma] if v is None else v * known[:, ma]
                    if v is not None:
                        vis = np.ones((3, k * m))
                        vis[:, act] = v
                        vis = vis.reshape(3, k, m)
                # Σ_j F_j max(0, N·L̂_j) and Σ_j F_j (N·H_j)^n, summed over the record's
                # light points in a fixed order (the same sums under any tiling)
                wc = w * np.maximum(cos_l, 0.0)
                diffuse = _sum_points(wc, vis)
                light_sum = kd_col * diffuse
                if spec_cols.size:
                    # Blinn half vector H = normalize(E + L̂) (docs/chapter-formulas.md §3)
                    ws, nf = wi[:, :, spec_cols], n_face[:, spec_cols]
                    h = normalize((e[:, None, spec_cols] + ws).reshape(3, -1)).reshape(ws.shape)
                    cos_h = np.maximum(h[0] * nf[0] + h[1] * nf[1] + h[2] * nf[2], 0.0)
                    spec = _sum_points(w[:, spec_cols] * _power(cos_h, shin_s),
                                       None if vis is None else vis[:, :, spec_cols])
                    light_sum[:, spec_cols] += ks_col[:, spec_cols] * spec
                out += col * light_sum
        return out

    def visibility(self, p, n_geo, magnitude, origin, ma, ill, act, stats,
                   point_masks=None) -> np.ndarray | None:
        """Weighted shadow-ray transmittance ``(3, A)`` of the active entries ``act``.

        Each shadow target holds R rays per illumination entry (ray r serves entry
        r % L); they are traced as one batch and averaged back per entry in ray order.
        ``p``, ``n_geo``, ``magnitude``, ``origin`` and ``point_masks`` are per shading
        point; ``ma`` maps each active entry to its shading point, and only the rays
        actually traced gather from them. ``origin`` (3, M), when given, is each point's
        spawned shadow-ray origin (all its rays leave on the lit side); otherwise rays are
        spawned one by one. ``point_masks`` (per object) rule out occluders
        (:meth:`World.occluder_masks`). None for a shadowless light, and where no
        entry needed a shadow ray (visibility 1).
        """
        if not ill.shadows or not self.scene.objects:
            return None
        n_entries, n_act = ill.wi.shape[1], act.size
        # Entries whose cone toward the light meets no object need no shadow ray at all
        traced = None
        if point_masks is not None and all(mk is not None for mk in point_masks):
            traced = np.zeros(p.shape[1], dtype=bool)
            for mk in point_masks:
                traced |= mk
            traced = traced[ma]
        if traced is not None and not traced.any() and all(
                np.isscalar(t.weight) and t.weight == 1.0 and t.wi.shape[1] == n_entries
                for t in ill.shadows):
            return None  # one unit-weight ray per entry, none needed: visibility 1
        vis = np.zeros((3, n_act))
        for target in ill.shadows:
            reps = target.wi.shape[1] // n_entries
            rays = (np.arange(reps)[:, None] * n_entries + act[None, :]).ravel()
            tr = np.ones((3, rays.size))
            sub = None if traced is None else np.flatnonzero(np.tile(traced, reps))
            if sub is None or sub.size:
                rs = rays if sub is None else rays[sub]
                wi = target.wi[:, rs]
                pts = ma[np.arange(rays.size) % n_act if sub is None else sub % n_act]
                if origin is not None:
                    o = origin[:, pts]
                else:
                    o = spawn(p[:, pts], n_geo[:, pts], wi, magnitude[pts])
                maybe = None if point_masks is None else [
                    None if mk is None else mk[pts] for mk in point_masks]
                t = self.world.transmittance(o, wi, target.t_max[rs] * SHADOW_END,
                                             self.scene.filter_mode, maybe)
                if sub is None:
                    tr = t
                else:
                    tr[:, sub] = t
                stats.shadow_rays += rs.size
            if not (np.isscalar(target.weight) and target.weight == 1.0):
                tr = tr * (target.weight if np.isscalar(target.weight)
                           else target.weight[rays])
            for r in range(reps):
                vis += tr[:, r * n_act : (r + 1) * n_act]
        return vis

    def transmit(self, g, p, n_geo, n_face, front, obj, can_recurse, stats):
        """Refracted children and, where TIR, the weight moved to the reflected ray.

        The indices on both sides come from the ray's media (:mod:`reference_tracer.media`).
        Open shapes (disk, tube) filter but do not refract.
        """
        tab = self.world.table
        kt = tab.kt[obj]
        sel = np.flatnonzero(can_recurse & (kt > 0.0))
        if sel.size == 0:
            return None, 0.0
        o_idx = obj[sel]
        closed = tab.closed[o_idx]
        entering = front[sel]
        new_stack, new_depth, n1, n2 = self.media.cross(
            g.stack[:, sel], g.depth[sel], o_idx, entering, p[:, sel], n_face[:, sel])
        eta = n1 / n2

        d = g.d[:, sel]
        t_dir, tir = refract(d, n_face[:, sel], eta)
        matched = eta == 1.0
        t_dir = np.where(matched, d, t_dir)
        tir &= ~matched

        # Filter: once per object (on entering) or once per surface crossing
        filt = tab.filter[:, o_idx]
        if self.scene.filter_mode == "object":
            filt = np.where(entering | ~closed, filt, 1.0)
        w = g.weight[:, sel] * filt
        level = g.level[sel] + 1
        if self.image.depth_convention == "povray":
            level = np.where(matched, g.level[sel], level)

        # Total internal reflection: the transmitted share goes to the reflected ray
        tir_extra = np.zeros(g.size)
        tir_extra[sel[tir]] = kt[sel[tir]]

        ok = ~tir & (w.max(axis=0) >= self.image.min_weight)
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            return None, tir_extra
        stats.refracted_rays += idx.size
        s = sel[idx]
        o_new = spawn(p[:, s], n_geo[:, s], t_dir[:, idx], tab.magnitude[obj[s]])
        return Generation(o_new, t_dir[:, idx], w[:, idx],
                          g.pixel[s], level[idx], new_stack[:, idx], new_depth[idx]), tir_extra


def _sum_points(x: np.ndarray, vis: np.ndarray | None) -> np.ndarray:
    """``Σ_j x_j·vis_j`` over the k light points of ``x`` (k, M), in order j = 0…k−1.

    Returns (M,) without visibility, (3, M) with ``vis`` (3, k, M).
    """
    if vis is None:
        acc = x[0].copy()
        for j in range(1, x.shape[0]):
            acc += x[j]
        return acc
    acc = x[0] * vis[:, 0]
    for j in range(1, x.shape[0]):
        acc += x[j] * vis[:, j]
    return acc


def _power(x: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``x ** n`` for ``x`` (k, M) and exponents ``n`` (M,); exact squaring when n is a
    common small integer (the usual shininess), which is several times faster than pow.
    """
    if n.size and np.all(n == n[0]) and float(n[0]).is_integer() and 0 < n[0] <= 4096:
        e = int(n[0])
        result, base = None, x
        while e:
            if e & 1:
                result = base if result is None else result * base
            e >>= 1
            if e:
                base = base * base
        return result
    return x ** n
