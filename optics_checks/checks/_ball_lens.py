"""Independent oracle of the ball-lens caustic: exact ray paths through a sphere in one plane.

A ray parallel to the axis at height h meets a sphere of radius R and index n at the
angle of incidence i = asin(h/R), refracts to r = asin(h/(nR)), crosses the chord and
leaves deviated by 2(i − r) (Snell's law, docs/chapter-formulas.md §11). Its flux is
multiplied by the unpolarised Fresnel transmittance (1 − R_F) at each surface (the same
R_F at both, by symmetry), written here from Hecht, not from the code under test.
Paths with k ≥ 1 internal reflections carry (1 − R_F)²·R_F^k and are traced the same
way (:func:`internal_flux_within`) to bound what they add near the axis.

Everything is written from scratch here (numpy float64 for the tables and the bounds,
mpmath for :func:`encircled_fraction_mp`, the tests' high-precision cross-check).
"""

from __future__ import annotations

import functools

import mpmath
import numpy as np


def fresnel_unpolarised(cos_i: np.ndarray, eta: float) -> np.ndarray:
    """(r_s² + r_p²)/2 for ``eta = n_i/n_t`` (Hecht, Optics §4.6)."""
    cos_t = np.sqrt(np.maximum(0.0, 1.0 - eta * eta * (1.0 - cos_i * cos_i)))
    rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    return 0.5 * (rs * rs + rp * rp)


def _entry(h: np.ndarray, n: float, radius: float
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """What a ray's path shares for every number of internal reflections: its height,
    its angles of incidence and refraction, and the Fresnel transmittance of a surface."""
    h = np.asarray(h, dtype=np.float64)
    i = np.arcsin(h / radius)
    r = np.arcsin(h / (n * radius))
    t_f = 1.0 - fresnel_unpolarised(np.cos(i), 1.0 / n)
    return h, i, r, t_f


def _exit(entry: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], z_screen: float,
          k: int, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`landing` of the paths of ``entry`` (:func:`_entry`)."""
    _, i, r, t_f = entry
    # entry point at polar angle π + i from +z (on the lit side), measured in the x-z plane
    theta = np.pi - i  # angle of the entry point from +z, toward +x
    # each chord advances the point by π − 2r, turning toward the axis (−x side)
    theta_out = theta - (k + 1) * (np.pi - 2.0 * r)
    x2, z2 = radius * np.sin(theta_out), radius * np.cos(theta_out)
    dev = 2.0 * (i - r) + k * (np.pi - 2.0 * r)  # total deviation from +z toward −x
    ex, ez = -np.sin(dev), np.cos(dev)
    flux = t_f * t_f * (1.0 - t_f) ** k
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (z_screen - z2) / ez
        x = np.where((ez > 0) & (t >= 0), x2 + t * ex, np.nan)
    return x, flux


def landing(h: np.ndarray, n: float, z_screen: float, k: int = 0, radius: float = 1.0
            ) -> tuple[np.ndarray, np.ndarray]:
    """Signed landing height on the screen ``z = z_screen`` of the ray entering at height
    ``h`` (light along +z, sphere at the origin) after ``k`` internal reflections, and
    its flux factor; NaN where the ray leaves backward (never reaches the screen)."""
    return _exit(_entry(h, n, radius), z_screen, k, radius)


#: Heights of the midpoint rule in h² (each sample an equal area of the disc), by count.
@functools.lru_cache(maxsize=4)
def _disc(n: float, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    u = (np.arange(samples) + 0.5) / samples  # h² uniform: each sample is an equal area
    entry = _entry(np.sqrt(u), n, 1.0)
    for a in entry:
        a.setflags(write=False)  # shared by every caller
    return entry


#: :func:`encircled_fraction`'s values, by (rho, n, z_screen, k, samples): each is a pure
#: function of its key, so a value is computed once per process (at most this many kept).
_FRACTIONS: dict[tuple[float, float, float, int, int], float] = {}
_FRACTIONS_KEPT = 4096


def encircled_fractions(rhos, n: float, z_screen: float, k: int = 0,
                        samples: int = 400_000) -> list[float]:
    """:func:`encircled_fraction` at each radius of ``rhos``, from one tracing of the
    disc's paths (the same values, bit for bit, as one call per radius)."""
    keys = [(rho, n, z_screen, k, samples) for rho in rhos]
    missing = [key for key in keys if key not in _FRACTIONS]
    if missing:
        x, flux = _exit(_disc(n, samples), z_screen, k, 1.0)
        ax = np.abs(x)
        for key in missing:
            if len(_FRACTIONS) >= _FRACTIONS_KEPT:
                del _FRACTIONS[next(iter(_FRACTIONS))]  # the oldest
            inside = ax < key[0]
            _FRACTIONS[key] = float(np.sum(np.where(inside, flux, 0.0)) / samples)
    return [_FRACTIONS[key] for key in keys]


def encircled_fraction(rho: float, n: float, z_screen: float, k: int = 0,
                       samples: int = 400_000) -> float:
    """Fraction of the flux entering the ball's disc that lands within ``rho`` of the axis
    on the screen by paths of ``k`` internal reflections (midpoint rule in h², which
    is area-uniform on the disc)."""
    return encircled_fractions((rho,), n, z_screen, k, samples)[0]


@functools.lru_cache(maxsize=64)
def _longer_paths(n: float, z_screen: float, k: int) -> float:
    """Disc-averaged flux of the paths with ``k`` internal reflections."""
    _, f = _exit(_disc(n, 100_000), z_screen, k, 1.0)
    return float(f.mean())


def internal_flux_within_many(rhos, n: float, z_screen: float, k_max: int = 8
                              ) -> list[float]:
    """:func:`internal_flux_within` at each radius of ``rhos`` (each path count traced
    once for all of them; the same values, bit for bit)."""
    per_k = [encircled_fractions(rhos, n, z_screen, k) for k in range(1, k_max + 1)]
    tail = _longer_paths(n, z_screen, k_max + 1)
    return [sum(f[j] for f in per_k) + tail for j in range(len(per_k[0]) if per_k else
                                                            len(rhos))]


def internal_flux_within(rho: float, n: float, z_screen: float, k_max: int = 8) -> float:
    """Bound on the flux fraction within ``rho`` from paths with 1…k_max internal
    reflections, plus the whole flux of the longer ones (at most R_F^(k_max+1))."""
    return internal_flux_within_many((rho,), n, z_screen, k_max)[0]


@functools.lru_cache(maxsize=16)
def direct_transmittance(n: float) -> float:
    """Disc-averaged direct transmittance (two Fresnel transmissions)."""
    _, f = _exit(_disc(n, 400_000), 0.0, 0, 1.0)
    return float(f.mean())


def paraxial_focus(n: float, radius: float = 1.0) -> float:
    """f = nR / (2(n − 1)) from the centre (ball-lens effective focal length)."""
    return n * radius / (2.0 * (n - 1.0))


def encircled_fraction_mp(rho: float, n: float, z_screen: float, dps: int = 25) -> float:
    """:func:`encircled_fraction` (k = 0) by mpmath: the edge heights where the landing
    radius equals ``rho`` are found by bisection and the flux integrated between them."""
    with mpmath.workdps(dps):
        n_, z_, rho_ = mpmath.mpf(n), mpmath.mpf(z_screen), mpmath.mpf(rho)

        def path(h):
            i, r = mpmath.asin(h), mpmath.asin(h / n_)
            th = mpmath.pi - i - (mpmath.pi - 2 * r)
            x2, z2 = mpmath.sin(th), mpmath.cos(th)
            dev = 2 * (i - r)
            x = x2 + (z_ - z2) / mpmath.cos(dev) * (-mpmath.sin(dev))
            ci, ct = mpmath.cos(i), mpmath.cos(r)
            eta = 1 / n_
            rs = (eta * ci - ct) / (eta * ci + ct)
            rp = (ci - eta * ct) / (ci + eta * ct)
            t = 1 - (rs * rs + rp * rp) / 2
            return x, t * t

        def g(h):
            return abs(path(h)[0]) - rho_

        grid = [mpmath.mpf(j) / 1000 for j in range(1, 1000)]
        edges = [mpmath.mpf(0)]
        for a, b in zip(grid[:-1], grid[1:], strict=True):
            if (g(a) < 0) != (g(b) < 0):
                edges.append(mpmath.findroot(g, (a, b), solver="bisect"))
        edges.append(mpmath.mpf(1))
        total = mpmath.mpf(0)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            if g((a + b) / 2) < 0:
                total += mpmath.quad(lambda h: path(h)[1] * 2 * h, [a, b])
        return float(total)


def nephroid(t: np.ndarray, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """x = (R/4)(3 cos t − cos 3t), y = (R/4)(3 sin t − sin 3t): the caustic of parallel light
    in a circular mirror of radius R (cusp at R/2 on the axis, t = 0)."""
    return (radius / 4.0 * (3 * np.cos(t) - np.cos(3 * t)),
            radius / 4.0 * (3 * np.sin(t) - np.sin(3 * t)))

