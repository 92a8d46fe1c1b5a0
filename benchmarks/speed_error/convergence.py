"""Convergence of the multi-point light estimator against its closed-form limit.

The tracer's own lights are built from scene-table dictionaries
(``SphereLight.from_table(Table(d, "lights[0]"))``) and evaluated at receivers on a
plane through :meth:`~reference_tracer.lights.area.AreaLight.illuminate`, exactly as
the integrator does (docs/chapter-formulas.md §10):

``E_N(p) = Σ_records factor · max(0, n·wi) · V``, with ``V`` the weighted visibility of
the record's shadow targets, here analytic (an opaque half-plane,
:class:`~optics_checks.analytic.HalfPlaneOccluder`); no rendering.

Integrands: ``smooth`` (the light wholly above the horizon, unoccluded), ``horizon``
(the receiving plane cuts the sphere: a clamped cosine) and ``edge`` (receivers in the
half-plane's penumbra: a visibility discontinuity). The reference is the estimator's
own N → ∞ limit: :func:`~optics_checks.analytic.shell_irradiance` for the sphere and
:func:`~optics_checks.analytic.window_irradiance` for the window, both semi-analytic
or quadrature to ~1e-12. ``grid`` (POV-Ray's centre-shaded rule) is also compared with
its own limit :func:`~optics_checks.analytic.grid_limit` to separate its bias from its
discretisation error.

Error: relative RMSE ``sqrt(mean over seeds and receivers of ((E_N − E)/E)²)``; the
slope is the least-squares fit (``scipy.stats.linregress``) of log RMSE on log N over
``fit_range``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import stats as sps

from optics_checks import analytic

#: The chapter's soft-shadow light (docs/chapter-formulas.md §10 figures): R = 2 at (0, 0, 10),
#: C_quad = 0.005.
SPHERE = {"type": "sphere", "center": [0.0, 0.0, 10.0], "radius": 2.0,
          "attenuation": [1.0, 0.0, 0.005]}
#: A 4 × 4 window at the same place, turned 30° about z so that the occluder's edge (along y)
#: is not aligned with the point sets' axes (an aligned edge favours lattices unfairly).
_C30, _S30 = 4.0 * math.cos(math.pi / 6.0), 4.0 * math.sin(math.pi / 6.0)
WINDOW = {"type": "window", "center": [0.0, 0.0, 10.0], "axis1": [_C30, _S30, 0.0],
          "axis2": [-_S30, _C30, 0.0], "attenuation": [1.0, 0.0, 0.005]}
LIGHTS = {"sphere": SPHERE, "window": WINDOW}

#: Strategies per light shape (``grid`` is window/tube only, ``seed-naive`` sphere only).
STRATEGIES = {"sphere": ("random", "stratified", "fibonacci", "seed-naive"),
              "window": ("random", "stratified", "fibonacci", "grid")}

OCCLUDER = analytic.HalfPlaneOccluder(height=5.0, edge=0.0)
UP = (0.0, 0.0, 1.0)

#: Receivers in the occluder's penumbra (its edge is the line x = 0, z = 5).
_EDGE = [(-1.2, 0, 0), (-0.9, -1.5, 0), (-0.5, 0.5, 0), (-0.2, 2.0, 0), (0.3, -0.4, 0),
         (0.6, -2.0, 0), (1.0, 1.0, 0), (1.3, 0.0, 0)]

#: Receivers per integrand: (points, normal, occluded).
RECEIVERS = {
    "sphere": {
        "smooth": ([(0, 0, 0), (3, 1, 0), (6, -2, 0), (-2, 4, 0)], UP, False),
        "horizon": ([(0, 5, 10.8), (4, 0, 9.5), (-3, -3, 11), (2.5, 2.5, 10.2)], UP, False),
        "edge": (_EDGE, UP, True),
    },
    "window": {
        "smooth": ([(0, 0, 0), (3, 1, 0), (6, -2, 0), (-2, 4, 0)], UP, False),
        "edge": (_EDGE, UP, True),
    },
}


@dataclass(frozen=True)
class ConvergenceConfig:
    """What to run: N values (powers of two up to ``n_max``), seeds and the fit range."""

    n_max: int = 4096
    seeds: int = 16
    fit_range: tuple[int, int] = (16, 4096)

    @property
    def ns(self) -> list[int]:
        return [1 << k for k in range(int(math.log2(self.n_max)) + 1)]


QUICK = ConvergenceConfig(n_max=1024, seeds=16, fit_range=(16, 1024))
FULL = ConvergenceConfig()


@dataclass
class Series:
    """RMSE against N for one (light, strategy, integrand)."""

    light: str
    strategy: str
    integrand: str
    ns: list[int]
    rmse: list[float]
    bias: list[float]  # relative mean error (signed), averaged over receivers
    slope: float = float("nan")
    slope_stderr: float = float("nan")
    rmse_own_limit: list[float] | None = None  # grid only: against POV-Ray's own limit
    slope_own_limit: float = float("nan")

    def rmse_at(self, n: int) -> float:
        return self.rmse[self.ns.index(n)]


@dataclass
class ConvergenceResult:
    """All series, the configuration and the references used."""

    config: ConvergenceConfig
    series: list[Series] = field(default_factory=list)
    references: dict = field(default_factory=dict)

    def get(self, light: str, strategy: str, integrand: str) -> Series:
        for s in self.series:
            if (s.light, s.strategy, s.integrand) == (light, strategy, integrand):
                return s
        raise KeyError((light, strategy, integrand))


def make_light(kind: str, strategy: str, n: int, seed: int):
    """The tracer's light of ``kind`` with ``n`` points (``grid``: ``√n × √n``) and ``seed``.

    Parameters
    ----------
    kind : {"sphere", "window"}
        Light shape.
    strategy : str
        Placement strategy.
    n : int
        Number of points (a perfect square for ``grid``).
    seed : int
        The light's ``seed`` key.

    Returns
    -------
    reference_tracer.lights.area.AreaLight
        The light, built through the scene-table reader.
    """
    from reference_tracer.fields import Table
    from reference_tracer.lights.area import SphereLight, WindowLight

    d = dict(LIGHTS[kind], strategy=strategy, seed=seed)
    if strategy == "grid":
        k = math.isqrt(n)
        if k * k != n:
            raise ValueError("grid needs a square number of points")
        d["grid"] = [k, k]
    else:
        d["samples"] = n
    cls = SphereLight if kind == "sphere" else WindowLight
    return cls.from_table(Table(d, "lights[0]"))


def estimate(light, points: np.ndarray, normals: np.ndarray,
             occluded: np.ndarray, occluder=OCCLUDER) -> np.ndarray:
    """The estimator ``Σ factor · max(0, n·wi) · V`` at receivers ``points`` (3, M).

    Parameters
    ----------
    light : reference_tracer.lights.area.AreaLight
        The light.
    points, normals : ndarray, shape (3, M)
        Receivers and their unit normals.
    occluded : ndarray of bool, shape (M,)
        Which receivers see the occluder.
    occluder : HalfPlaneOccluder
        The occluder.

    Returns
    -------
    ndarray, shape (M,)
        Irradiance per unit light colour (the integrator's light term without kd).
    """
    from reference_tracer.integrator import MIN_COS_LIGHT

    m = points.shape[1]
    total = np.zeros(m)
    for ill in light.illuminate(points):
        # A record covers k light points: arrays (k, M); a shadow target holds R rays
        # per sample, (R, k, M) (reference_tracer.lights.base).
        cos = np.einsum("ij,ikj->kj", normals, ill.wi)
        term = ill.factor * np.where(cos > MIN_COS_LIGHT, cos, 0.0)
        if ill.shadows:
            vis = np.zeros(ill.factor.shape)
            for target in ill.shadows:
                shape = target.t_max.shape
                q = points[:, None, None, :] + target.wi * target.t_max
                v = np.where(occluded, occluder.visible(
                    np.broadcast_to(points[:, None, None, :], q.shape).reshape(3, -1),
                    q.reshape(3, -1)).reshape(shape), 1.0)
                w = target.weight if np.isscalar(target.weight) else \
                    np.asarray(target.weight)[:, None, None]
                vis += (v * w).sum(axis=0)
            term = term * vis
        total += term.sum(axis=0)
    return total


def _receivers(kind: str):
    pts, nrm, occ, groups = [], [], [], []
    for name, (plist, normal, occluded) in RECEIVERS[kind].items():
        for p in plist:
            pts.append(p)
            nrm.append(normal)
            occ.append(occluded)
            groups.append(name)
    return (np.array(pts, dtype=np.float64).T, np.array(nrm, dtype=np.float64).T,
            np.array(occ), np.array(groups))


def references(kind: str) -> dict[str, np.ndarray]:
    """Limits per receiver: ``chapter`` (the estimator's limit) and, for the window, ``grid``.

    Parameters
    ----------
    kind : {"sphere", "window"}
        Light shape.

    Returns
    -------
    dict
        ``{"chapter": (M,), "grid": (M,) (window only), "groups": (M,)}``.
    """
    pts, nrm, occ, groups = _receivers(kind)
    light = LIGHTS[kind]
    coeffs = tuple(light["attenuation"])
    chapter, grid = [], []
    for j in range(pts.shape[1]):
        o = OCCLUDER if occ[j] else None
        if kind == "sphere":
            chapter.append(analytic.shell_irradiance(light["center"], light["radius"], pts[:, j],
                                                     nrm[:, j], coeffs, o))
        else:
            args = (light["center"], light["axis1"], light["axis2"], pts[:, j], nrm[:, j],
                    coeffs, o)
            chapter.append(analytic.window_irradiance(*args))
            grid.append(analytic.grid_limit(*args))
    out = {"chapter": np.array(chapter), "groups": groups}
    if grid:
        out["grid"] = np.array(grid)
    return out


def _fit(ns, rmse, fit_range) -> tuple[float, float]:
    lo, hi = fit_range
    sel = [(n, e) for n, e in zip(ns, rmse, strict=True) if lo <= n <= hi and e > 0]
    if len(sel) < 3:
        return float("nan"), float("nan")
    x = np.log([n for n, _ in sel])
    y = np.log([e for _, e in sel])
    r = sps.linregress(x, y)
    return float(r.slope), float(r.stderr)


def run_convergence(config: ConvergenceConfig = FULL,
                    progress: Callable[[int], None] | None = None) -> ConvergenceResult:
    """Run every (light, strategy) over N and seeds; fit the slopes.

    Parameters
    ----------
    config : ConvergenceConfig
        N range, number of seeds, fit range.
    progress : callable, optional
        Called with the number of (strategy, N, seed) evaluations just done.

    Returns
    -------
    ConvergenceResult
        One :class:`Series` per (light, strategy, integrand).
    """
    result = ConvergenceResult(config)
    for kind in ("sphere", "window"):
        pts, nrm, occ, groups = _receivers(kind)
        refs = references(kind)
        result.references[kind] = {g: refs["chapter"][groups == g].tolist()
                                   for g in RECEIVERS[kind]}
        for strategy in STRATEGIES[kind]:
            seeds = 1 if strategy == "grid" else config.seeds
            ns = ([k * k for k in range(1, math.isqrt(config.n_max) + 1)
                   if (k & (k - 1)) == 0] if strategy == "grid" else config.ns)
            rel = {g: [] for g in RECEIVERS[kind]}
            own = {g: [] for g in RECEIVERS[kind]}
            for n in ns:
                errs = []
                for seed in range(seeds):
                    est = estimate(make_light(kind, strategy, n, seed), pts, nrm, occ)
                    errs.append(est)
                    if progress is not None:
                        progress(1)
                est = np.array(errs)  # (seeds, M)
                for g in RECEIVERS[kind]:
                    m = groups == g
                    rel[g].append((est[:, m] - refs["chapter"][m]) / refs["chapter"][m])
                    if strategy == "grid":
                        own[g].append((est[:, m] - refs["grid"][m]) / refs["grid"][m])
            for g in RECEIVERS[kind]:
                rmse = [float(np.sqrt(np.mean(e ** 2))) for e in rel[g]]
                bias = [float(np.mean(e)) for e in rel[g]]
                s = Series(kind, strategy, g, list(ns), rmse, bias)
                if strategy == "grid":
                    s.rmse_own_limit = [float(np.sqrt(np.mean(e ** 2))) for e in own[g]]
                    s.slope_own_limit, _ = _fit(ns, s.rmse_own_limit, config.fit_range)
                else:
                    s.slope, s.slope_stderr = _fit(ns, rmse, config.fit_range)
                result.series.append(s)
    return result


def total_evaluations(config: ConvergenceConfig) -> int:
    """How many light evaluations :func:`run_convergence` makes (for a progress bar).

    Parameters
    ----------
    config : ConvergenceConfig
        The configuration.

    Returns
    -------
    int
        The count.
    """
    n_grid = len([k for k in range(1, math.isqrt(config.n_max) + 1) if (k & (k - 1)) == 0])
    stochastic = sum(len(STRATEGIES[k]) for k in STRATEGIES) - 1
    return stochastic * config.seeds * len(config.ns) + n_grid
