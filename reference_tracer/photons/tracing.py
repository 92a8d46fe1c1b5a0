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
from ..rays import spawn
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

    def part(self, a: int, b: int) -> Flight:
        """Photons ``a:b``, as views (no copy: a split generation reads its halves)."""
        return Flight(self.o[:, a:b], self.d[:, a:b], self.base[:, a:b], self.tp[:, a:b],
                      self.length[a:b], self.bounces[a:b], self.stack[:, a:b],
                      self.depth[a:b])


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


def _pick(a: np.ndarray, idx: np.ndarray, n: int) -> np.ndarray:
    """``cols(a, idx)`` for indices ``idx`` into a batch of ``n``, sorted and unique (from
    :func:`numpy.flatnonzero`): ``a`` itself, not a copy, when they are all of 0…n−1."""
    return a if idx.size == n else cols(a, idx)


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
            if g.size > MAX_BATCH:  # the first half first, as views
                h = g.size // 2
                pending += [(g.part(h, g.size), first), (g.part(0, h), first)]
                continue
            nxt = self._step(g, first, target, light_attenuation, em.spread, out)
            if nxt is not None:
                pending.append((nxt, False))
        return out

    def _step(self, g: Flight, first: bool, target: int, att, spread: bool,
              out: list[Stored]) -> Flight | None:
        hits = self.world.intersect(g.o, g.d)
        if hits.size == 0:
            return None
        # keep: the hits that go on (None: all of them, read in place)
        keep = None
        if first:
            on_target = hits.obj == target
            if not on_target.all():
                keep = np.flatnonzero(on_target)
                if keep.size == 0:
                    return None
        if keep is None:
            rays, t, point, normal = hits.ray, hits.t, hits.point, hits.normal
            facing, entering, obj = hits.facing, hits.front, hits.obj
        else:
            rays, t, point, normal = hits.ray[keep], hits.t[keep], cols(hits.point, keep), \
                cols(hits.normal, keep)
            facing, entering, obj = cols(hits.facing, keep), hits.front[keep], hits.obj[keep]
        if rays.size < g.size:  # else every photon hit: rays is 0…N−1
            g = g.take(rays)
        length = g.length + t
        m = length.size
        tab = self.world.table
        magnitude = tab.magnitude[obj]
        spawn_at = (point, normal, magnitude)

        # Storage on diffuse surfaces, after at least one specular event
        store = np.flatnonzero((tab.kd[obj] > 0.0) & (g.bounces > 0))
        if store.size:
            p = _pick(g.base, store, m) * _pick(g.tp, store, m)
            if spread:  # F(ℓ)·ℓ²: the point light's irradiance law along the whole path
                ell = _pick(length, store, m)
                p = p * (attenuation(att, ell) * ell * ell)
            out.append(Stored(_pick(point, store, m).T.astype(np.float64),
                              _pick(g.d, store, m).T.astype(np.float64), p.T.copy(),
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
            n_face = _pick(facing, t_sel, m)
            new_stack, new_depth, n1, n2 = self.media.cross(
                _pick(g.stack, t_sel, m), _pick(g.depth, t_sel, m), o_idx,
                _pick(entering, t_sel, m), _pick(point, t_sel, m), n_face)
            eta = n1 / n2
            dt = _pick(g.d, t_sel, m)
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
            k = t_sel.size
            children.append(self._child(g, spawn_at, t_sel[ok], _pick(t_dir, ok, k),
                                        _pick(filt, ok, k), length, _pick(new_stack, ok, k),
                                        _pick(new_depth, ok, k)))
        r_sel = np.flatnonzero(np.any(refl_w > 0.0, axis=0))
        if r_sel.size:
            d_r = reflect(_pick(g.d, r_sel, m), _pick(facing, r_sel, m))
            children.append(self._child(g, spawn_at, r_sel, d_r, _pick(refl_w, r_sel, m),
                                        length, _pick(g.stack, r_sel, m),
                                        _pick(g.depth, r_sel, m)))
        return _concat(children)

    def _child(self, g: Flight, spawn_at, sel, d_new, weight, length, stack, depth
               ) -> Flight | None:
        """Photons leaving hits ``sel`` along ``d_new`` with the path weight × ``weight``,
        those whose throughput stays at or above ``min_weight``.

        ``sel`` indexes the hits of ``g`` (sorted, as every selection here comes from
        :func:`numpy.flatnonzero`); ``d_new``, ``weight``, ``stack`` and ``depth`` are
        per entry of ``sel``.
        """
        if sel.size == 0:
            return None
        m = g.size
        tp = _pick(g.tp, sel, m) * weight
        a = np.flatnonzero(tp.max(axis=0) >= max(self.settings.min_weight, 1e-300))
        if a.size == 0:
            return None
        s = sel[a]
        k = sel.size
        d_a = _pick(d_new, a, k)
        point, normal, magnitude = spawn_at
        o = spawn(_pick(point, s, m), _pick(normal, s, m), d_a, _pick(magnitude, s, m))
        return Flight(o, d_a, _pick(g.base, s, m), _pick(tp, a, k), _pick(length, s, m),
                      g.bounces[s] + 1, _pick(stack, a, k), _pick(depth, a, k))
