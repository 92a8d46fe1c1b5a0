"""The chapter's multi-point sources: sphere, tube and window lights (docs/chapter-formulas.md §10).

A source of N points is N point lights, each with its own shadow ray and attenuation,
carrying the full colour and averaged: ``L = (1/N) Σ L_i``. Points are placed once per
light (a fixed, seeded set shared by every pixel), so renders are deterministic and do
not depend on tiling. Strategies: ``random`` (area-uniform), ``stratified`` (jittered),
``fibonacci`` (spherical Fibonacci / Fibonacci lattice), ``seed-naive`` (the chapter's
θ-uniform sphere recipe, **biased**: points bunch at the poles), and ``grid``:
POV-Ray's ``area_light`` (window and tube only), which shades from the light's centre
and multiplies by the weighted average visibility of an n₁ × n₂ grid spanning the full
axes, edges included (docs/povray-semantics.md §4).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..fields import SceneError, Table, show
from ..limits import MAX_LIGHT_POINTS, MAX_SEED
from ..sampling import STRATEGIES, povray_grid_weights, sphere_points, square_points
from ..vec import column, norm, unit_and_length
from .attenuation import attenuation, read_attenuation
from .base import POINTS_PER_RECORD, Illumination, Light, ShadowTarget
from .point import toward


class AreaLight(Light):
    """A light made of several points: ``points`` (3, N), one of the shapes below."""

    kind = "area"

    def __init__(self, points, color, *, strategy, centre, attenuation_coeffs=(1.0, 0.0, 0.0),
                 shadows=True, grid=None):
        self.points = np.asarray(points, dtype=np.float64)
        self.color = np.asarray(color, dtype=np.float64)
        self.strategy = strategy
        self.attenuation = tuple(float(c) for c in attenuation_coeffs)
        self.casts_shadows = shadows
        self.centre = column(centre)  # the shape's centre: POV-Ray's grid shades from it
        # Strategy grid: (n1, n2, A1, A2) as the scene gave them, and the (N,) weights
        self.grid = None if grid is None else grid[:4]
        self.grid_weights = None if grid is None else grid[4]
        # A sphere holding every light point, for culling occluders (Light.bounds)
        mean = self.points.mean(axis=1, keepdims=True)
        self._bounds = mean, float(np.max(norm(self.points - mean))) * (1.0 + 1e-9)

    @property
    def shadow_rays_follow_shading(self) -> bool:
        return self.strategy != "grid"

    @property
    def n_points(self) -> int:
        return self.points.shape[1]

    @property
    def shadow_rays_per_point(self) -> int:
        return self.n_points if self.casts_shadows else 0

    def bounds(self) -> tuple[np.ndarray, float]:
        return self._bounds

    def povray(self, sdl, where, shadowless, look):
        if self.strategy == "grid":
            return [self._povray_grid(sdl, where, shadowless, look)]
        # N point lights of colour/N, each with its own attenuation
        # (docs/povray-semantics.md §4)
        n = self.n_points
        out = []
        for k in range(n):
            pos = self.points[:, k]
            scale, fade = sdl.fade_at(self.attenuation, where, pos, look)
            out.append(f"light_source {{ {sdl.vec(pos)} color rgb "
                       f"{sdl.vec(self.color * (scale / n))}{fade}{shadowless} }}")
        return out

    def _povray_grid(self, sdl, where, shadowless, look) -> str:
        """``area_light`` for the ``grid`` strategy (docs/povray-semantics.md §4: full-span
        grid, centre shading)."""
        c = self.centre.reshape(3)
        n1, n2, a1, a2 = self.grid
        if n2 == 1:  # a tube: POV-Ray needs a second axis; n2 = 1 puts no offset on it
            a2 = sdl.perpendicular(a1)
        if n1 == 1:
            a1 = sdl.perpendicular(a2)
        scale, fade = sdl.fade_at(self.attenuation, where, c, look)
        # no jitter, default adaptive = full subdivision → the recursive weights
        return (f"light_source {{ {sdl.vec(c)} color rgb {sdl.vec(self.color * scale)} "
                f"area_light {sdl.vec(a1)}, {sdl.vec(a2)}, {n1}, {n2}{fade}{shadowless} }}")

    def illuminate(self, p: np.ndarray) -> Iterator[Illumination]:
        """Records of :data:`POINTS_PER_RECORD` points, made one at a time (lights/base.py)."""
        if self.strategy == "grid":
            # POV-Ray area_light: shading and attenuation from the centre only.
            wi, d = toward(p, self.centre)
            shadows = _GridShadows(self, p) if self.casts_shadows else []
            yield Illumination(wi[:, None, :], attenuation(self.attenuation, d)[None, :], shadows)
            return
        share = 1.0 / self.n_points
        for a in range(0, self.n_points, POINTS_PER_RECORD):
            wk, dk = _toward_points(p, self.points[:, a : a + POINTS_PER_RECORD])
            shadows = [ShadowTarget(wk[:, None], dk[None])] if self.casts_shadows else []
            yield Illumination(wk, share * attenuation(self.attenuation, dk), shadows)


class _GridShadows:
    """The shadow rays of POV-Ray's grid toward every grid point, R at a time: a sized
    iterable of :class:`ShadowTarget` (3, R, 1, M), weighted by the grid weights."""

    def __init__(self, light: AreaLight, p: np.ndarray):
        self.light, self.p = light, p

    def __len__(self) -> int:
        return -(-self.light.n_points // POINTS_PER_RECORD)

    def __iter__(self) -> Iterator[ShadowTarget]:
        pts, w = self.light.points, self.light.grid_weights
        for a in range(0, self.light.n_points, POINTS_PER_RECORD):
            wk, dk = _toward_points(self.p, pts[:, a : a + POINTS_PER_RECORD])
            yield ShadowTarget(wk[:, :, None], dk[:, None], w[a : a + POINTS_PER_RECORD])


def _toward_points(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (3, k, M) and distances (k, M) from M points p (3, M) to k points q (3, k)."""
    return unit_and_length(q[:, :, None] - p[:, None, :])


def _common(t: Table, shape_kind: str):
    strategy = t.string("strategy", "stratified", STRATEGIES)
    if strategy == "seed-naive" and shape_kind != "sphere":
        raise SceneError(f"{t.name('strategy')} 'seed-naive' is the chapter's sphere recipe; "
                         f"a {shape_kind} light cannot use it")
    if strategy == "grid" and shape_kind == "sphere":
        raise SceneError(f"{t.name('strategy')} 'grid' is POV-Ray's rectangular area_light; "
                         "use a window or tube light for it")
    if strategy == "grid":
        if t.has("samples"):
            raise SceneError(f"{t.name('samples')} does not apply to strategy 'grid' "
                             "(give grid = [n1, n2])")
        n = 0
    else:
        n = t.integer("samples", 16, min=1, max=MAX_LIGHT_POINTS)
    seed = t.integer("seed", 0, min=0, max=MAX_SEED)
    kw = dict(color=t.color("color", [1.0, 1.0, 1.0]), strategy=strategy,
              attenuation_coeffs=read_attenuation(t), shadows=t.boolean("shadows", True))
    return strategy, n, np.random.default_rng(seed), kw


def _grid(t: Table, centre, a1, a2, dims_default):
    raw = t.raw("grid", dims_default)
    if (not isinstance(raw, list) or len(raw) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in raw)):
        raise SceneError(f"{t.name('grid')} must be two integers >= 1 (got {show(raw)})")
    n1, n2 = raw
    if n1 * n2 > MAX_LIGHT_POINTS:  # checked before any point is allocated
        raise SceneError(f"{t.name('grid')} {show(raw)} gives {show(n1 * n2)} light points, "
                         f"over the limit of {MAX_LIGHT_POINTS:,}")
    u = np.arange(n1) / (n1 - 1) - 0.5 if n1 > 1 else np.zeros(1)
    v = np.arange(n2) / (n2 - 1) - 0.5 if n2 > 1 else np.zeros(1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    pts = centre[:, None] + a1[:, None] * uu.ravel() + a2[:, None] * vv.ravel()
    w = np.outer(povray_grid_weights(n1), povray_grid_weights(n2)).ravel()
    return pts, (n1, n2, np.asarray(a1, dtype=np.float64), np.asarray(a2, dtype=np.float64), w)


class SphereLight(AreaLight):
    """Points on a sphere ``r_lum = r_sphère + R ŝ`` (docs/chapter-formulas.md §10)."""

    kind = "sphere"

    @classmethod
    def from_table(cls, t: Table) -> SphereLight:
        centre = t.vector("center")
        radius = t.number("radius", min=0.0, min_exclusive=True)
        strategy, n, rng, kw = _common(t, "sphere")
        pts = centre[:, None] + radius * sphere_points(n, strategy, rng)
        return cls(pts, centre=centre, **kw)


class TubeLight(AreaLight):
    """Points on the segment ``r₁ + u (r₂ − r₁)`` (docs/chapter-formulas.md §10)."""

    kind = "tube"

    @classmethod
    def from_table(cls, t: Table) -> TubeLight:
        a, b = t.vector("start"), t.vector("end")
        if np.array_equal(a, b):
            raise SceneError(f"{t.name('end')} must differ from start")
        strategy, n, rng, kw = _common(t, "tube")
        centre = 0.5 * (a + b)
        if strategy == "grid":
            pts, grid = _grid(t, centre, b - a, np.zeros(3), [16, 1])
            return cls(pts, centre=centre, grid=grid, **kw)
        u = square_points(n, strategy, rng)[:, 0]
        return cls(a[:, None] + (b - a)[:, None] * u, centre=centre, **kw)


class WindowLight(AreaLight):
    """Points on the rectangle ``r_c + (u − ½) A₁ + (w − ½) A₂`` (docs/chapter-formulas.md §10).

    ``axis1`` and ``axis2`` are the full edge vectors, as POV-Ray's ``area_light``.
    """

    kind = "window"

    @classmethod
    def from_table(cls, t: Table) -> WindowLight:
        centre = t.vector("center")
        a1 = t.vector("axis1", nonzero=True)
        a2 = t.vector("axis2", nonzero=True)
        if np.linalg.norm(np.cross(a1, a2)) <= 1e-12 * np.linalg.norm(a1) * np.linalg.norm(a2):
            raise SceneError(f"{t.name('axis2')} must not be parallel to axis1")
        strategy, n, rng, kw = _common(t, "window")
        if strategy == "grid":
            pts, grid = _grid(t, centre, a1, a2, [8, 8])
            return cls(pts, centre=centre, grid=grid, **kw)
        uv = square_points(n, strategy, rng) - 0.5
        pts = centre[:, None] + a1[:, None] * uv[:, 0] + a2[:, None] * uv[:, 1]
        return cls(pts, centre=centre, **kw)
