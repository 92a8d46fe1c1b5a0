"""Reflection, refraction and Fresnel reflectance, vectorised over ``(3, N)`` batches.

Conventions (docs/chapter-formulas.md §1, §11): ``d`` is the unit direction travelling toward the
surface, ``n`` the unit normal on the incident side (``d·n ≤ 0``), and
``eta = n_incident / n_transmitted`` (the chapter's ``n = n₁/n₂``; pbrt uses the
inverse).
"""

from __future__ import annotations

import numpy as np

from . import precision
from .precision import float_array
from .vec import dot


def reflect(d: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Mirror direction ``R = v − 2(v·N)N`` (docs/chapter-formulas.md §11, law of reflection)."""
    return d - (2.0 * dot(d, n)) * n


def refract(d: np.ndarray, n: np.ndarray, eta) -> tuple[np.ndarray, np.ndarray]:
    """Snell refraction of ``d`` through a surface of normal ``n``.

    ``T = n v + [n (E·N) − sqrt(1 − n²(1 − (E·N)²))] N`` with ``E = −v``
    (docs/chapter-formulas.md §11, vector form of Snell's law).

    Parameters
    ----------
    d, n : ndarray, shape (3, N)
        Unit incident direction and unit normal on the incident side (``d·n ≤ 0``;
        callers pass the facing normal of :class:`reference_tracer.hits.Hits`).
    eta : float or ndarray, shape (N,)
        Relative index ``n_incident / n_transmitted``.

    Returns
    -------
    t : ndarray, shape (3, N)
        Unit transmitted directions; where ``tir`` they are the mirror directions.
    tir : ndarray of bool, shape (N,)
        Total internal reflection: ``1 − n²(1 − (E·N)²) < 0`` (docs/chapter-formulas.md §11).
    """
    eta = np.asarray(eta, dtype=precision.of(d).dtype)
    cos_i = -dot(d, n)
    sin2_i = np.maximum(0.0, (1.0 - cos_i) * (1.0 + cos_i))
    k = 1.0 - eta * eta * sin2_i
    tir = k < 0.0
    cos_t = np.sqrt(np.where(tir, 0.0, k))
    t = eta * d + (eta * cos_i - cos_t) * n
    if np.any(tir):
        t = np.where(tir, reflect(d, n), t)
    return t, tir


def cos_transmitted(cos_i: np.ndarray, eta) -> tuple[np.ndarray, np.ndarray]:
    """``cos θt`` from ``cos θi`` (Snell), and the TIR mask ``eta·sin θi > 1``."""
    cos_i = float_array(cos_i)
    eta = np.asarray(eta, dtype=cos_i.dtype)
    sin2_i = np.maximum(0.0, (1.0 - cos_i) * (1.0 + cos_i))
    k = 1.0 - eta * eta * sin2_i
    tir = k < 0.0
    return np.sqrt(np.where(tir, 0.0, k)), tir


def fresnel(cos_i, eta) -> np.ndarray:
    """Unpolarised dielectric reflectance ``R = (r_s² + r_p²)/2``.

    ``r_s = (η cos θi − cos θt)/(η cos θi + cos θt)``,
    ``r_p = (cos θi − η cos θt)/(cos θi + η cos θt)`` with ``η = n_i/n_t`` (Hecht,
    *Optics*, §4.6). ``R = 1`` under total internal reflection. At ``η = 1`` there is
    no interface and ``R = 0`` for every angle, grazing included (the limit of ``R``
    as θi → 90° is 1 for η ≠ 1 but 0/0 at η = 1; Mitsuba takes 0, pbrt 1).
    """
    cos_i = np.abs(float_array(cos_i))
    eta = np.asarray(eta, dtype=cos_i.dtype)
    cos_t, tir = cos_transmitted(cos_i, eta)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_s = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
        r_p = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    r = 0.5 * (r_s * r_s + r_p * r_p)
    r = np.where(tir, 1.0, r)
    return np.where(eta == 1.0, 0.0, r)
