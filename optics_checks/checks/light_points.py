"""Where a multi-point light puts its samples: the protocol's ``light_points``.

A multi-point light's image is an average over its points, so a point set that is
merely "spread out" renders plausibly whatever its construction; these checks assert
the construction the protocol states (docs/function-checks.md §6):

* ``light_points_fibonacci`` — closed form, every point: the x coordinates are ``n``
  points ``1/n`` apart (mod 1), and stepping from a point to the next in x steps y by
  ``frac(1/φ) = φ − 1`` (mod 1) for all but the one wrap of the cycle, whose step is
  ``frac(−(n − 1)/φ)``; a toroidal shift changes neither. Tolerance ``64·u·(1 + n)``
  (``i/φ`` has magnitude up to n before its fractional part is taken). And the shift is
  uniform on the square: over 256 seeds, ``frac(y − x)`` of the ``n = 1`` point is
  uniform (Kolmogorov–Smirnov, p ≥ 1e-6; one draw for both axes puts it at ½).
* ``light_points_stratified`` — exactly one point per cell of the ``a × b`` grid, and
  the in-cell offsets of the two axes independent: Pearson's r of the x and y offsets
  over 4096 points (``scipy.stats.pearsonr``, two-sided), failing below p = 1e-6 per
  seed (a shared jitter gives r = 1).
* ``light_points_random`` — each axis uniform (Kolmogorov–Smirnov) and the axes
  independent (Pearson r), p ≥ 1e-6 per test and seed.
* ``light_points_sphere`` — a sphere light's sample directions (the protocol's
  ``sphere_light_points``), 4096 per strategy and seed: unit vectors (within ``16u``);
  for ``random``, ``stratified`` and ``fibonacci`` area-uniform (``z`` and φ uniform,
  Kolmogorov–Smirnov), for ``seed-naive`` the chapter's law (θ and φ uniform in [0, π]
  and [0, 2π)), θ or z independent of φ (Pearson r; not for the lattices, whose
  coordinates are dependent by construction), p ≥ 1e-6 per test; angles from
  ``atan2``, nothing clipped. A warped azimuth (φ = 2π/u₂, 2πu₂²), an area-uniform
  seed-naive light or a seed-naive law elsewhere fails.
"""

from __future__ import annotations

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome

#: φ − 1 = frac(1/φ), the Fibonacci lattice's step in y (docs/chapter-formulas.md §10).
STEP = (5.0 ** 0.5 - 1.0) / 2.0
FIB_SIZES = (1, 2, 3, 13, 89, 100, 610, 1000)
SEEDS = (1, 2, 3)
#: Seeds of the shift's own test (the n = 1 point of each).
SHIFT_SEEDS = tuple(range(1, 257))
STRAT_SIZES = (1, 7, 12, 64, 4096)
P_FLOOR = 1e-6


def _circular(d: np.ndarray) -> np.ndarray:
    """Distance of ``d`` to 0 on the unit circle (mod 1)."""
    d = np.mod(d, 1.0)
    return np.minimum(d, 1.0 - d)


def _inside(pts: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(pts)) and np.all(pts >= 0.0) and np.all(pts < 1.0))


def _outside(n: int, seed: int, cases: int, bound: float) -> Outcome:
    """The failure of a point set with a point outside ``[0, 1)²``."""
    return Outcome(False, float("inf"), bound, {"n": n, "seed": seed}, cases,
                   f"n = {n}, seed {seed}: a point outside [0, 1)²")


@check("light_points_fibonacci", "lights", {"light_points"},
       "Fibonacci light points: x steps of 1/n and y steps of frac(1/φ) between x-neighbours "
       "(one wrap step frac(−(n−1)/φ)), under any toroidal shift, n = 1..1000, 3 seeds")
def light_points_fibonacci(s: Subject) -> Outcome:
    worst, bound, bad, cases = 0.0, 0.0, None, 0
    for n in FIB_SIZES:
        tol = 64.0 * s.u * (1.0 + n)
        for seed in SEEDS:
            pts = s.light_points(n, "fibonacci", seed)
            cases += n
            if not _inside(pts):
                return _outside(n, seed, cases, tol)
            order = np.argsort(pts[:, 0], kind="stable")
            x, y = pts[order, 0], pts[order, 1]
            nxt = np.roll(np.arange(n), -1)
            ex = _circular(x[nxt] - x - 1.0 / n) if n > 1 else np.zeros(1)
            ey = _circular(y[nxt] - y - STEP)
            # one pair of the cycle is the wrap from i = n − 1 back to i = 0
            wrap = int(np.argmax(ey)) if n > 1 else 0
            ew = _circular(y[nxt[wrap]] - y[wrap] + (n - 1) * STEP)
            ey[wrap] = ew
            err = float(max(ex.max(), ey.max()))
            if err / tol > (worst / bound if bound else -1.0):
                worst, bound = err, tol
                bad = {"n": n, "seed": seed, "x_step_error": float(ex.max()),
                       "y_step_error": float(ey.max())}
    passed = worst <= bound
    msg = (f"worst step error {worst:.3g} (bound {bound:.3g}) at n = {bad['n']}, seed "
           f"{bad['seed']}" if bad else "")
    if not passed:
        msg += ": not the Fibonacci lattice ((i + ½)/n, frac(i/φ)) under a toroidal shift"
        return Outcome(passed, worst, bound, bad, cases, msg)
    # the shift itself: c uniform on the unit square (docs/scene-format.md), so over seeds
    # the one point of n = 1, (½ + c₁, c₂) mod 1, has frac(y − x) uniform; a shift along
    # the diagonal (c₁ = c₂, one draw for both axes) puts it at ½ for every seed
    from scipy import stats  # imported where used: its import is ~1 CPU-s per process

    one = np.array([s.light_points(1, "fibonacci", seed)[0] for seed in SHIFT_SEEDS])
    cases += len(one)
    if not _inside(one):
        return _outside(1, -1, cases, bound)
    p = float(stats.kstest(np.mod(one[:, 1] - one[:, 0], 1.0), "uniform").pvalue)
    if p < P_FLOOR:
        return Outcome(False, 1.0 - p, 1.0 - P_FLOOR, {"n": 1, "seeds": len(one), "p": p},
                       cases, f"{msg}; but over {len(one)} seeds the shift's components are "
                       f"dependent: frac(y − x) of the n = 1 point not uniform (KS p = {p:.3g}"
                       f" < {P_FLOOR:g}): not one toroidal shift c uniform on the square")
    return Outcome(passed, worst, bound, None, cases, msg)


def grid_shape(n: int) -> tuple[int, int]:
    """``(a, b)``: ``a`` the largest divisor of ``n`` not above √n, ``b = n/a``."""
    a = int(np.floor(np.sqrt(n)))
    while n % a:
        a -= 1
    return a, n // a


@check("light_points_stratified", "lights", {"light_points"},
       "stratified light points: exactly one point per cell of the a×b grid (n = 1..4096), "
       "x and y offsets independent (Pearson r, p ≥ 1e-6 per seed over 4096 points)")
def light_points_stratified(s: Subject) -> Outcome:
    cases, p_min, bad = 0, 1.0, None
    for n in STRAT_SIZES:
        a, b = grid_shape(n)
        for seed in SEEDS:
            pts = s.light_points(n, "stratified", seed)
            cases += n
            if not _inside(pts):
                return _outside(n, seed, cases, 0.5)
            i, j = np.floor(pts[:, 0] * a), np.floor(pts[:, 1] * b)
            counts = np.bincount((i * b + j).astype(np.int64), minlength=n)
            if counts.size != n or np.any(counts != 1):
                empty = int(np.sum(counts[:n] == 0))
                return Outcome(False, float(empty), 0.5, {"n": n, "seed": seed, "grid":
                                                          [a, b], "empty_cells": empty},
                               cases, f"n = {n}, seed {seed}: {empty} of the {a}×{b} cells "
                               "empty (not one point per cell)")
            if n >= 1024:
                from scipy import stats  # imported where used: its import is ~1 CPU-s per process

                r, p = stats.pearsonr(pts[:, 0] * a - i, pts[:, 1] * b - j)
                if p < p_min:
                    p_min, bad = float(p), {"n": n, "seed": seed, "r": float(r), "p": float(p)}
    passed = p_min >= P_FLOOR
    msg = f"one point per cell; smallest independence p = {p_min:.3g}"
    if not passed:
        msg += f" (r = {bad['r']:.3g}): the x and y offsets are not independent"
    return Outcome(passed, 1.0 - p_min, 1.0 - P_FLOOR, None if passed else bad, cases, msg)


RANDOM_SIZES = (1, 7, 4096)


@check("light_points_random", "lights", {"light_points"},
       "random light points: shape (n, 2) in [0, 1)², each axis uniform (Kolmogorov–Smirnov) "
       "and the axes independent (Pearson r) over 4096 points, p ≥ 1e-6 per seed")
def light_points_random(s: Subject) -> Outcome:
    from scipy import stats  # imported where used: its import is ~1 CPU-s per process

    cases, p_min, bad = 0, 1.0, None
    for n in RANDOM_SIZES:
        for seed in SEEDS:
            pts = s.light_points(n, "random", seed)
            cases += n
            if not _inside(pts):
                return _outside(n, seed, cases, 0.5)
            if n < 1024:
                continue
            tests = {"x uniform": stats.kstest(pts[:, 0], "uniform").pvalue,
                     "y uniform": stats.kstest(pts[:, 1], "uniform").pvalue,
                     "x, y independent": stats.pearsonr(pts[:, 0], pts[:, 1])[1]}
            for what, p in tests.items():
                if p < p_min:
                    p_min, bad = float(p), {"n": n, "seed": seed, "test": what, "p": float(p)}
    passed = p_min >= P_FLOOR
    msg = f"smallest p = {p_min:.3g}" + ("" if passed else f" ({bad['test']}, seed "
                                            f"{bad['seed']}): not independent uniform points")
    return Outcome(passed, 1.0 - p_min, 1.0 - P_FLOOR, None if passed else bad, cases, msg)


#: Directions per strategy and seed of ``light_points_sphere``, its unit-length constant.
SPHERE_ROWS = 4096
C_SPHERE_UNIT = 16.0
SPHERE_STRATEGIES = ("random", "stratified", "fibonacci", "seed-naive")


def _sphere_tests(v: np.ndarray, strategy: str) -> dict[str, float]:
    """The p-values of ``strategy``'s law for directions ``v`` (n, 3)."""
    from scipy import stats  # imported where used: its import is ~1 CPU-s per process

    # polar angle from +z and azimuth, docs/chapter-formulas.md §10.1 (atan2: no clipping)
    theta = np.arctan2(np.hypot(v[:, 0], v[:, 1]), v[:, 2])
    phi = np.mod(np.arctan2(v[:, 1], v[:, 0]), 2.0 * np.pi)
    polar, what = ((theta / np.pi, "θ") if strategy == "seed-naive"
                   else ((1.0 - v[:, 2]) / 2.0, "z"))
    tests = {f"{what} uniform": stats.kstest(polar, "uniform").pvalue,
             "φ uniform": stats.kstest(phi / (2.0 * np.pi), "uniform").pvalue}
    if strategy in ("random", "seed-naive"):
        tests[f"{what}, φ independent"] = stats.pearsonr(polar, phi)[1]
    return tests


@check("light_points_sphere", "lights", {"sphere_light_points"},
       "a sphere light's sample directions, 4096 per strategy and seed: unit vectors, "
       "area-uniform for random/stratified/fibonacci (z, φ), θ and φ uniform for "
       "seed-naive (Kolmogorov–Smirnov; Pearson r for the random ones), p ≥ 1e-6 per test")
def light_points_sphere(s: Subject) -> Outcome:
    cases, p_min, bad, worst_len = 0, 1.0, None, 0.0
    bound_len = C_SPHERE_UNIT * s.u
    for strategy in SPHERE_STRATEGIES:
        for seed in SEEDS:
            v = s.sphere_light_points(SPHERE_ROWS, strategy, seed)
            cases += len(v)
            if not np.all(np.isfinite(v)):
                return Outcome(False, float("inf"), bound_len, {"strategy": strategy,
                               "seed": seed}, cases, f"{strategy}, seed {seed}: a "
                               "non-finite direction")
            worst_len = max(worst_len, float(np.max(np.abs(np.linalg.norm(v, axis=1) - 1.0))))
            for what, p in _sphere_tests(v, strategy).items():
                if p < p_min:
                    p_min, bad = float(p), {"strategy": strategy, "seed": seed,
                                            "test": what, "p": float(p)}
    if worst_len > bound_len:
        return Outcome(False, worst_len, bound_len, {"length_error": worst_len}, cases,
                       f"| |v| − 1 | = {worst_len:.3g} > {bound_len:.3g}: not unit vectors")
    passed = p_min >= P_FLOOR
    msg = f"unit within {worst_len:.3g}; smallest p = {p_min:.3g}"
    if not passed:
        msg += (f" ({bad['test']}, {bad['strategy']}, seed {bad['seed']}): not the "
                "strategy's law")
    return Outcome(passed, 1.0 - p_min, 1.0 - P_FLOOR, None if passed else bad, cases, msg)
