"""Warps from the unit square to the sphere.

``u`` has shape ``(N, 2)`` of uniform variates in [0, 1); results are unit vectors of
shape ``(3, N)``.
"""

from __future__ import annotations

import numpy as np


def uniform_sphere(u: np.ndarray) -> np.ndarray:
    """Area-uniform points: ``z = 1 − 2u``, ``φ = 2πv`` (formula sheet §10.1, hat-box theorem)."""
    u = np.asarray(u, dtype=np.float64)
    z = 1.0 - 2.0 * u[:, 0]
    r = np.sqrt(np.maximum(0.0, (1.0 - z) * (1.0 + z)))
    phi = 2.0 * np.pi * u[:, 1]
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def seed_naive_sphere(u: np.ndarray) -> np.ndarray:
    """The chapter's recipe: θ uniform in [0, π], φ uniform in [0, 2π) (formula sheet §10.1).

    **Biased**: its density per unit area is ``1/(2π² sin θ)``, so points bunch at the
    poles (28.7 % within |z| > 0.9 instead of 10 %). Kept so the bias can be shown.
    """
    u = np.asarray(u, dtype=np.float64)
    theta = np.pi * u[:, 0]
    phi = 2.0 * np.pi * u[:, 1]
    s = np.sin(theta)
    return np.stack((s * np.cos(phi), s * np.sin(phi), np.cos(theta)))
