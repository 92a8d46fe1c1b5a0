"""Photon tracing: specular paths from the lights to the diffuse surfaces (docs/caustics.md §3).

Each generation of photons is one batch through :meth:`World.intersect`. At a hit:

* on a surface with ``kd > 0``, a photon that has been reflected or refracted at least
  once is *stored* (a caustic photon; the direct term already has the light that comes
  straight from the light), with power ``base × throughput × F(ℓ)·ℓ²`` (point-like
  lights, ℓ the path length) or ``base × throughput`` (directional);
* it continues by mirror reflection with weight ``kr`` and by refraction with the
  filter ``S = kt·color`` (once per object or once per surface crossing, as the
  scene's ``[shading] filter``), the chapter's weights (docs/chapter-formulas.md §2, §11);
  under total internal reflection the share kt goes to the reflected photon, as in the
  integrator. With ``fresnel = true`` the weights are ``kr·R`` and ``S·(1 − kr·R)``, R
  the unpolarised Fresnel reflectance (docs/caustics.md §3).

Both branches are followed (no Russian roulette: the map is deterministic for a seed);
a branch whose throughput falls below ``min_weight`` or past ``max_bounces`` ends.
Generations larger than :data:`MAX_BATCH` are split, so memory is bounded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lights.attenuation import attenuation
from ..media import Media, grow
from ..optics import fresnel, reflect, refract
from ..vec import cols, dot
from ..world import World
from .emission import Emitted
from .settings import PhotonSettings

#: Photons per traced batch.
MAX_BATCH = 65_536


@dataclass
class Flight:
    """Photons in flight (structure of arrays, N photons)."""

    o: np.ndarray  # (3, N)
    d: np.ndarray  # (3, N)
    base: np.ndarray  # (3, N) base power (emission.py)
    tp: np.ndarray  # (3, N) throughput of the path so far
    length: np.ndarray  # (N,) path length so far
    bounces: np.ndarray  # (N,) specular events so far
    stack: np.ndarray  # (D, N) media (reference_tracer.media)
    depth: np.ndarray  # (N,)

    @property
    def size(self) -> int:
        return self.length.shape[0]

    def take(self, idx: np.ndarray) -> Flight:
        return Flight(cols(self.o, idx), cols(self.d, idx), cols(self.base, idx),
                      cols(self.tp, idx), self.length[idx], self.bounces[idx],
                      cols(self.stack, idx), self.depth[idx])


def _concat(parts: list[Flight]) -> Flight | None:
    parts = [p for p in parts if p is not None and p.size]
    if not parts:
        return None
    if len(parts) == 1:
        return parts[0]
    rows = max(p.stack.shape[0] for p in parts)
    return Flight(*(np.concatenate([getattr(p, k) for p in parts], axis=-1)
                    for k in ("o", "d", "base", "tp", "length", "bounces")),
                  np.concatenate([grow(p.stack, rows) for p in parts], axis=1),
                  np.concatenate([p.depth for p in parts]))


@dataclass
class Stored:
    """Photons stored on diffuse surfaces (N,) rows."""

    position: np.ndarray  # (N, 3)
    direction: np.ndarray  # (N, 3) incoming, unit
    power: np.ndarray  # (N, 3)
    bounces: np.ndarray  # (N,)


class Tracer:
    """Follows photon batches through one world."""

    def __init__(self, world: World, settings: PhotonSettings, filter_mode: str):
        self.world = world
        self.settings = settings
        self.filter_mode = filter_mode
        self.media = Media(world)
        self.dtype = world.dtype

    def trace(self, em: Emitted, light_attenuation: tuple[float, float, float] | None,
              target: int) -> list[Stored]:
        """Stored photons of one emitted chunk; only photons whose first hit is ``target``
        count (photons toward another target are that target's, so no flux counts twice)."""
        n = em.o.shape[1]
        stack, depth = self.media.starting(em.o[:, :1], n)
        f = Flight(em.o.astype(self.dtype), em.d.astype(self.dtype), em.base,
                   np.ones((3, n)), np.zeros(n), np.zeros(n, dtype=np.int64), stack, depth)
        out: list[Stored] = []
        pending = [(f, True)]
        while pending:
            g, first = pending.pop()
            if g.size > MAX_BATCH:
                half = np.arange(g.size) < g.size // 2
                pending += [(g.take(np.flatnonzero(~half)), first),
                            (g.take(np.flatnonzero(half)), first)]
                continue
            nxt = self._step(g, first, target, light_attenuation, em.spread, out)
            if nxt is not None:
                pending.append((nxt, False))
        return out

    def _step(self, g: Flight, first: bool, target: int, att, spread: bool,
              out: list[Stored]) -> Flight | None:
        hits = self.world.intersect(g.o, g.d)
        keep = np.flatnonzero(hits.obj == target) if first else np.arange(hits.size)
        if keep.size == 0:
            return None
        g = g.take(hits.ray[keep])
        length = g.length + hits.t[keep]
        point = cols(hits.point, keep)
        facing = cols(hits.facing, keep)
        entering = hits.front[keep]
        obj = hits.obj[keep]
        tab = self.world.table

        # Storage on diffuse surfaces, after at least one specular event
        store = np.flatnonzero((tab.kd[obj] > 0.0) & (g.bounces > 0))
        if store.size:
            p = cols(g.base, store) * cols(g.tp, store)
            if spread:  # F(ℓ)·ℓ²: the point light's irradiance law along the whole path
                ell = length[store]
                p = p * (attenuation(att, ell) * ell * ell)
            out.append(Stored(cols(point, store).T.astype(np.float64),
                              cols(g.d, store).T.astype(np.float64), p.T.copy(),
                              g.bounces[store].copy()))

        # Specular continuation (docs/chapter-formulas.md §11)
        go = g.bounces < self.settings.max_bounces
        kr = np.where(go, tab.kr[obj], 0.0)
        kt = np.where(go, tab.kt[obj], 0.0)
        refl_w = np.tile(kr, (3, 1))
        children = []
        t_sel = np.flatnonzero(kt > 0.0)
        if t_sel.size:
            o_idx = obj[t_sel]
            n_face = cols(facing, t_sel)
            new_stack, new_depth, n1, n2 = self.media.cross(
                cols(g.stack, t_sel), g.depth[t_sel], o_idx, entering[t_sel],
                cols(point, t_sel), n_face)
            eta = n1 / n2
            dt = cols(g.d, t_sel)
            t_dir, tir = refract(dt, n_face, eta)
            matched = eta == 1.0
            t_dir = np.where(matched, dt, t_dir)
            tir &= ~matched
            filt = cols(tab.filter, o_idx).astype(np.float64)
            if self.filter_mode == "object":  # the product rule, docs/chapter-formulas.md §2
                filt = np.where(entering[t_sel] | ~tab.closed[o_idx], filt, 1.0)
            if self.settings.fresnel:
                # kr·R reflected, S·(1 − kr·R) transmitted, docs/caustics.md §3
                r = fresnel(-dot(dt, n_face), eta)
                refl_w[:, t_sel] *= r
                filt = filt * (1.0 - kr[t_sel] * r)
            refl_w[:, t_sel[tir]] += kt[t_sel[tir]]  # TIR: kt goes to the mirror ray
            ok = np.flatnonzero(~tir)
            children.append(self._child(g, hits, keep, t_sel[ok], cols(t_dir, ok),
                                        cols(filt, ok), length, cols(new_stack, ok),
                                        new_depth[ok]))
        r_sel = np.flatnonzero(np.any(refl_w > 0.0, axis=0))
        if r_sel.size:
            d_r = reflect(cols(g.d, r_sel), cols(facing, r_sel))
            children.append(self._child(g, hits, keep, r_sel, d_r, cols(refl_w, r_sel),
                                        length, cols(g.stack, r_sel), g.depth[r_sel]))
        return _concat(children)

    def _child(self, g: Flight, hits, keep, sel, d_new, weight, length, stack, depth
               ) -> Flight | None:
        """Photons leaving hits ``sel`` along ``d_new`` with the path weight × ``weight``,
        those whose throughput stays at or above ``min_weight``."""
        if sel.size == 0:
            return None
        tp = cols(g.tp, sel) * weight
        a = np.flatnonzero(tp.max(axis=0) >= max(self.settings.min_weight, 1e-300))
        if a.size == 0:
            return None
        s = sel[a]
        d_a = cols(d_new, a)
        return Flight(hits.spawn(d_a, keep[s]), d_a, cols(g.base, s), cols(tp, a), length[s],
                      g.bounces[s] + 1, cols(stack, a), depth[a])
