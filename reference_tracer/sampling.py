"""Warps from the unit square to the sphere.

``u`` has shape ``(N, 2)`` of uniform variates in [0, 1); results are unit vectors of
shape ``(3, N)``.
"""

from __future__ import annotations

import numpy as np

from .precision import float_array


def uniform_sphere(u: np.ndarray) -> np.ndarray:
    """Area-uniform points: ``z = 1 − 2u``, ``φ = 2πv`` (hat-box theorem).

    docs/chapter-formulas.md §10.1.
    """
    u = float_array(u)
    z = 1.0 - 2.0 * u[:, 0]
    r = np.sqrt(np.maximum(0.0, (1.0 - z) * (1.0 + z)))
    phi = 2.0 * np.pi * u[:, 1]
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def seed_naive_sphere(u: np.ndarray) -> np.ndarray:
    """The chapter's recipe: θ uniform in [0, π], φ uniform in [0, 2π).

    docs/chapter-formulas.md §10.1.

    **Biased**: its density per unit area is ``1/(2π² sin θ)``, so points bunch at the
    poles (28.7 % within |z| > 0.9 instead of 10 %). Kept so the bias can be shown.
    """
    u = float_array(u)
    theta = np.pi * u[:, 0]
    phi = 2.0 * np.pi * u[:, 1]
    s = np.sin(theta)
    return np.stack((s * np.cos(phi), s * np.sin(phi), np.cos(theta)))


# Point sets on the unit square ----------------------------------------------------------
#: Placement strategies of the chapter's multi-point lights (docs/chapter-formulas.md §10).
STRATEGIES = ("random", "stratified", "fibonacci", "grid", "seed-naive")

_GOLDEN = (1.0 + 5.0 ** 0.5) / 2.0


def grid_shape(n: int) -> tuple[int, int]:
    """``(a, b)`` with ``a·b = n`` and ``a`` the largest divisor of n not above √n."""
    a = int(n ** 0.5)
    while n % a:
        a -= 1
    return a, n // a


def square_points(n: int, strategy: str, rng: np.random.Generator) -> np.ndarray:
    """``n`` points in [0, 1)², shape (n, 2), placed by ``strategy``.

    ``random``: independent uniform. ``stratified``: one jittered point per cell of an
    ``a × b`` grid (:func:`grid_shape`). ``fibonacci``: the Fibonacci lattice
    ``((i + ½)/n, frac(i/φ))`` shifted by one random Cranley–Patterson rotation.
    """
    if strategy == "random":
        return rng.random((n, 2))
    if strategy == "stratified":
        a, b = grid_shape(n)
        i, j = np.divmod(np.arange(n), b)
        jitter = rng.random((n, 2))
        return np.stack(((i + jitter[:, 0]) / a, (j + jitter[:, 1]) / b), axis=1)
    if strategy == "fibonacci":
        i = np.arange(n)
        pts = np.stack(((i + 0.5) / n, np.mod(i / _GOLDEN, 1.0)), axis=1)
        return np.mod(pts + rng.random(2), 1.0)
    raise ValueError(f"no unit-square point set for strategy {strategy!r}")


def povray_grid_weights(n: int) -> np.ndarray:
    """Weights (summing to 1) of POV-Ray's recursive area-light average along one axis.

    POV-Ray averages the four corners of a region and, with the default ``adaptive``,
    always splits it at the floor/ceil of its midpoints (docs/povray-semantics.md §4). The
    weights are separable; they are uniform for n = 2^k and not otherwise (n = 10 gives
    .0625 .125 .125 .125 .0625 twice).
    """
    w = np.zeros(n)

    def visit(lo: int, hi: int, share: float) -> None:
        if hi - lo <= 1:
            w[lo] += share / 2.0
            w[hi] += share / 2.0
            return
        mid = (lo + hi) / 2.0
        left_hi, right_lo = int(np.floor(mid)), int(np.ceil(mid))
        visit(lo, left_hi, share / 2.0)
        visit(right_lo, hi, share / 2.0)

    if n == 1:
        w[0] = 1.0
    else:
        visit(0, n - 1, 1.0)
    return w


def sphere_points(n: int, strategy: str, rng: np.random.Generator) -> np.ndarray:
    """``n`` unit vectors (3, n) on the sphere by ``strategy`` (not ``grid``)."""
    if strategy == "seed-naive":
        return seed_naive_sphere(rng.random((n, 2)))
    return uniform_sphere(square_points(n, strategy, rng))
