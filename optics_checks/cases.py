"""Deterministic case generators shared by the checks (and mirrored by :mod:`strategies`).

Directions are built from a normal, a tangent and an angle of incidence, so every band of
angles (normal, moderate, grazing, near-critical) is covered on purpose rather than by
luck.
"""

from __future__ import annotations

import numpy as np

#: Relative indices ``eta = n_i/n_t`` covering both sides of 1, the index-matched case and
#: extremes (germanium ~4, diamond 2.42, glass 1.5, water 1.333, a 1e-4 contrast).
ETAS = (0.25, 1 / 2.42, 1 / 1.5, 1 / 1.333, 1 / 1.0001, 1.0, 1.0001, 1.333, 1.5, 2.42, 4.0)

#: Angle bands: name -> (low, high, spacing) of the angle of incidence in radians, or of
#: the distance to 90° for "grazing" (logarithmic spacing there).
ANGLE_BANDS = {
    "normal": (0.0, 1e-6, "linear"),
    "moderate": (1e-6, 1.4, "linear"),
    "steep": (1.4, np.pi / 2 - 1e-2, "linear"),
    "grazing": (1e-9, 1e-2, "log"),
}

#: Closeness exponents of every near-special-point sweep: ``10^-k`` for k = 1..15.
APPROACH_EXPONENTS = tuple(range(1, 16))


def approach(x0: float, sides: tuple[int, ...] = (-1, 1),
             exponents: tuple[int, ...] = APPROACH_EXPONENTS) -> np.ndarray:
    """``x0 ± 10^-k`` for every ``k`` of ``exponents``: a special point approached from
    the given ``sides`` at every scale of closeness (float64, in order of ``k``).

    The one generator of the near-special sweeps: ``η = 1 ± 10^-k``, the critical angle
    ``± 10^-k``, sampler inputs within ``10^-k`` of 0 and 1, ``|d·n| = 10^-k``.
    """
    return np.array([x0 + sgn * 10.0 ** -k for k in exponents for sgn in sides])


#: Offsets from the critical angle (radians) on both sides, from far to very close, in the
#: main refraction table (10^-13..10^-15 are in :func:`near_special_incidences`, which
#: approaches the critical angle of every η > 1 of :data:`ETAS` at 10^-1..10^-15; kept at
#: 12 here so that the seeded random rows of the table stay the same).
CRITICAL_OFFSETS = tuple(approach(0.0, sides=(1,), exponents=tuple(range(1, 13))))


def random_unit(rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` uniformly distributed unit vectors, shape (count, 3)."""
    v = rng.standard_normal((count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def tangent(n: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A random unit vector perpendicular to each row of ``n`` (N, 3)."""
    a = random_unit(rng, len(n))
    t = a - np.sum(a * n, axis=1, keepdims=True) * n
    return t / np.linalg.norm(t, axis=1, keepdims=True)


def incident(n: np.ndarray, theta: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Unit directions travelling toward the surface at angle ``theta`` from ``-n``."""
    tg = tangent(n, rng)
    d = -np.cos(theta)[:, None] * n + np.sin(theta)[:, None] * tg
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def band_angles(band: str, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` angles of incidence (radians) in a band of :data:`ANGLE_BANDS`."""
    lo, hi, spacing = ANGLE_BANDS[band]
    if band == "grazing":
        return np.pi / 2 - 10.0 ** rng.uniform(np.log10(lo), np.log10(hi), count)
    return rng.uniform(lo, hi, count)


def critical_angles(eta: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """Angles on both sides of ``asin(1/eta)`` at :data:`CRITICAL_OFFSETS` plus random jitter."""
    tc = np.arcsin(1.0 / eta)
    off = np.array(CRITICAL_OFFSETS)
    ang = np.concatenate([tc - off, tc + off])
    ang = ang[(ang > 0) & (ang < np.pi / 2)]
    extra = tc + rng.uniform(-1e-3, 1e-3, max(0, count - len(ang)))
    return np.concatenate([ang, extra])


def refraction_cases(seed: int = 20260613, per_band: int = 40
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Directions, normals and relative indices covering every band for every eta.

    Returns
    -------
    d, n : ndarray, shape (N, 3)
    eta : ndarray, shape (N,)
    """
    rng = np.random.default_rng(seed)
    ds, ns, es = [], [], []
    for eta in ETAS:
        angles = [band_angles(b, per_band, rng) for b in ANGLE_BANDS]
        if eta > 1:
            angles.append(critical_angles(eta, per_band, rng))
        theta = np.concatenate(angles)
        n = random_unit(rng, len(theta))
        ds.append(incident(n, theta, rng))
        ns.append(n)
        es.append(np.full(len(theta), eta))
    # Axis-aligned normals and directions: exact zeros in the inputs.
    n = np.tile(np.eye(3), (2, 1)) * np.repeat([1.0, -1.0], 3)[:, None]
    d = -n
    ds.append(d)
    ns.append(n)
    es.append(np.full(len(n), 1.5))
    return np.concatenate(ds), np.concatenate(ns), np.concatenate(es)


def cosines(seed: int = 20260614, per_band: int = 30) -> np.ndarray:
    """Cosines of incidence over all bands, with the exact endpoints 0 and 1."""
    rng = np.random.default_rng(seed)
    theta = np.concatenate([band_angles(b, per_band, rng) for b in ANGLE_BANDS])
    return np.concatenate([[0.0, 1.0], np.cos(theta)])


#: Cosines of incidence of the near-η = 1 sweep: 30°, 60°, 80°, 89°, 89.99°, normal
#: incidence, ``10^-k`` (k = 1..15) and exactly grazing.
NEAR_ONE_COSINES = (*np.cos(np.radians([30.0, 60.0, 80.0, 89.0, 89.99])), 1.0,
                    *approach(0.0, sides=(1,)), 0.0)
#: ``η > 1`` whose critical angle is approached at ``± 10^-k`` (k = 1..15): η = 1 + 10^-k
#: and every η > 1 of :data:`ETAS`.
NEAR_ONE_CRITICAL = (*approach(1.0, sides=(1,), exponents=(1, 3, 5, 7, 9, 11, 13, 15)),
                     *(e for e in ETAS if e > 1))


def _toward(cos_i: np.ndarray, tilted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(d, n)`` at the given cosines of incidence: ``n = e_z`` (then ``d·n = −cos θi``
    exactly) or, where ``tilted``, ``n = (0, 0.6, 0.8)``; the tangent is ``e_x``."""
    n = np.where(tilted[:, None], [0.0, 0.6, 0.8], [0.0, 0.0, 1.0])
    s = np.sqrt((1.0 - cos_i) * (1.0 + cos_i))
    d = s[:, None] * np.array([1.0, 0.0, 0.0]) - cos_i[:, None] * n
    return d, n


def near_special_incidences() -> tuple[np.ndarray, np.ndarray]:
    """``(cos θi, η)`` approaching η = 1 and the critical angle from both sides.

    ``η = 1 ± 10^-k`` (k = 1..15, and 1) at every cosine of :data:`NEAR_ONE_COSINES`
    (grazing down to ``cos θi = 10^-15`` and 0), and ``θc ± 10^-k`` for the ``η`` of
    :data:`NEAR_ONE_CRITICAL` (where the angle stays in [0, 90°]).
    """
    etas = (*approach(1.0), 1.0)
    cos_i = [np.array(NEAR_ONE_COSINES)] * len(etas)
    eta = [np.full(len(NEAR_ONE_COSINES), e) for e in etas]
    for e in NEAR_ONE_CRITICAL:
        theta = np.arcsin(1.0 / e) + approach(0.0)
        theta = theta[(theta >= 0) & (theta <= np.pi / 2)]
        cos_i.append(np.cos(theta))
        eta.append(np.full(len(theta), e))
    return np.concatenate(cos_i), np.concatenate(eta)


def near_special_refraction_cases() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(d, n, η)`` of :func:`near_special_incidences`; rows alternate between an axis
    normal and a tilted one."""
    c, e = near_special_incidences()
    d, n = _toward(c, np.arange(len(c)) % 2 == 1)
    return d, n, e
