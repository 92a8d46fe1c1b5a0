"""Correct peers: independent implementations that the suite must accept.

Two float64 implementations written here from their published formulas, not from the
reference tracer: :class:`Textbook` (the vector forms of a first optics course) and
:class:`PbrtStyle` (pbrt-v4's ``Reflect``, ``Refract``, ``FrDielectric``,
``SampleUniformSphere`` and ``Quadratic``, with pbrt's conventions adapted to the protocol
as :class:`optics_checks.protocol.Implementation` describes). With the Mitsuba 3 adapter
(:mod:`optics_checks.adapters.mitsuba`) they are the positive controls of the negative
controls in :mod:`optics_checks.controls`: every check they are applicable to must pass
them (``tests/optics_checks/test_peers.py``).
"""

from __future__ import annotations

import numpy as np


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=1, keepdims=True)


def _eta_column(eta, count: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(eta, dtype=np.float64), (count,)).reshape(-1, 1)


class Textbook:
    """The formulas as a textbook prints them, in float64.

    ``r = d − 2(d·n)n``; ``t = ηd + (η cos θi − √(1 − η²(1 − cos²θi)))n``; Fresnel from
    the amplitudes ``r_s``, ``r_p`` (Hecht §4.6) with the grazing limit ``R = 1`` where
    both are 0/0; the sphere by ``θ = arccos(1 − 2u₁)``, ``φ = 2πu₂``.
    """

    name = "peer: textbook float64"
    dtype = np.float64

    def reflect(self, d, n):
        d, n = np.asarray(d, np.float64), np.asarray(n, np.float64)
        return d - 2.0 * _dot(d, n) * n

    def refract(self, d, n, eta):
        d, n = np.asarray(d, np.float64), np.asarray(n, np.float64)
        e = _eta_column(eta, len(d))
        c = -_dot(d, n)
        k = 1.0 - e * e * (1.0 - c * c)
        tir = k[:, 0] < 0
        t = e * d + (e * c - np.sqrt(np.maximum(k, 0.0))) * n
        return t, tir

    def fresnel(self, cos_i, eta):
        c = np.asarray(cos_i, np.float64)
        e = np.broadcast_to(np.asarray(eta, np.float64), c.shape)
        k = 1.0 - e * e * (1.0 - c * c)
        ct = np.sqrt(np.maximum(k, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            rs = (e * c - ct) / (e * c + ct)
            rp = (c - e * ct) / (c + e * ct)
            r = 0.5 * (rs * rs + rp * rp)
        return np.where((k < 0) | ~np.isfinite(r), 1.0, r)

    def sample_sphere(self, u):
        u = np.asarray(u, np.float64)
        theta = np.arccos(1.0 - 2.0 * u[:, 0])
        phi = 2.0 * np.pi * u[:, 1]
        s = np.sin(theta)
        return np.stack([s * np.cos(phi), s * np.sin(phi), np.cos(theta)], axis=1)


_SPLIT = 134217729.0  # 2**27 + 1 (Dekker)


def _two_product(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = a * b
    ca, cb = _SPLIT * a, _SPLIT * b
    ah, bh = ca - (ca - a), cb - (cb - b)
    al, bl = a - ah, b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


class PbrtStyle:
    """pbrt-v4's formulas (``util/scattering.h``, ``util/sampling.h``, ``util/math.h``).

    Conventions adapted at the boundary: pbrt's ``wi`` points away from the surface
    (``wi = −d``) and its ``eta`` is ``n_t/n_i`` (``1/η``). Inside, pbrt's expressions:
    ``cos θt = √(1 − (1 − cos²θi)/η_pbrt²)`` (``FrDielectric``), TIR when
    ``sin²θt >= 1``, so ``R(cos θi = 0, η = 1) = 1`` (the other side of the η = 1 grazing
    convention), and ``Quadratic`` with ``DifferenceOfProducts`` (an FMA in pbrt, Dekker's
    exact products here) and ``q = −(b + copysign(√Δ, b))/2``.
    """

    name = "peer: pbrt-v4 style float64"
    dtype = np.float64
    conventions = {"fresnel_index_matched_grazing": 1.0}

    def reflect(self, d, n):
        wo = -np.asarray(d, np.float64)
        n = np.asarray(n, np.float64)
        return -wo + 2.0 * _dot(wo, n) * n  # pbrt Reflect(wo, n): r = −wo + 2(wo·n)n

    def refract(self, d, n, eta):
        wi, n = -np.asarray(d, np.float64), np.asarray(n, np.float64)
        e = 1.0 / _eta_column(eta, len(wi))  # pbrt's eta = n_t/n_i
        cos_i = _dot(n, wi)
        flip = cos_i < 0  # pbrt: the ray is inside, swap the media (not used in-domain)
        e = np.where(flip, 1.0 / e, e)
        cos_i = np.abs(cos_i)
        n = np.where(flip, -n, n)
        sin2_i = np.maximum(0.0, 1.0 - cos_i * cos_i)
        sin2_t = sin2_i / (e * e)
        tir = sin2_t[:, 0] >= 1.0
        cos_t = np.sqrt(np.maximum(0.0, 1.0 - sin2_t))
        return -wi / e + (cos_i / e - cos_t) * n, tir

    def fresnel(self, cos_i, eta):
        c = np.clip(np.asarray(cos_i, np.float64), -1.0, 1.0)
        e = 1.0 / np.broadcast_to(np.asarray(eta, np.float64), c.shape)
        e = np.where(c < 0, 1.0 / e, e)
        c = np.abs(c)
        sin2_t = (1.0 - c * c) / (e * e)
        cos_t = np.sqrt(np.maximum(0.0, 1.0 - sin2_t))
        with np.errstate(divide="ignore", invalid="ignore"):
            r_parl = (e * c - cos_t) / (e * c + cos_t)
            r_perp = (c - e * cos_t) / (c + e * cos_t)
        return np.where(sin2_t >= 1.0, 1.0, (r_parl * r_parl + r_perp * r_perp) / 2.0)

    def sample_sphere(self, u):
        u = np.asarray(u, np.float64)
        z = 1.0 - 2.0 * u[:, 0]
        r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        phi = 2.0 * np.pi * u[:, 1]
        return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)

    def solve_quadratic(self, coeffs):
        a, b, c = np.asarray(coeffs, np.float64).T
        p1, e1 = _two_product(b, b)
        p2, e2 = _two_product(4.0 * a, c)
        disc = (p1 - p2) + (e1 - e2)
        ok = disc >= 0
        root = np.sqrt(np.where(ok, disc, 0.0))
        q = -0.5 * (b + np.copysign(root, b))
        with np.errstate(divide="ignore", invalid="ignore"):
            t0, t1 = q / a, c / q
        # pbrt-v4's ``if (t0 > t1) swap(t0, t1)``, not np.minimum/np.maximum: at b = c = 0
        # t1 = 0/0 is NaN and pbrt keeps t0 = -0 (the double root 0 reported once), where
        # np.minimum would spread the NaN to both slots and drop a real root
        swap = t0 > t1
        lo, hi = np.where(swap, t1, t0), np.where(swap, t0, t1)
        return np.where(ok[:, None], np.stack([lo, hi], axis=1), np.nan)


#: The correct peers written here (the Mitsuba adapter is the third, where installed).
PEERS = (Textbook, PbrtStyle)
