"""Ray batches and the one place where rounding error is handled: spawning.

A ray batch is an origin ``o`` and a unit direction ``d``, both ``(3, N)``.
Secondary rays start at a hit point moved off the surface by :func:`spawn`; after that
every intersection query uses ``t > 0``. There is no fixed epsilon anywhere in the
tracer: the offset is proportional to the magnitude of the hit point, which bounds the
absolute rounding error of a refined hit point (shapes project their hit points back
onto the surface, see :class:`reference_tracer.shapes.base.Shape`).
"""

from __future__ import annotations

import numpy as np

from . import precision
from .vec import dot

#: Offset of a spawned origin, in units of ``eps · max|p_i|``. A refined hit point is
#: within a few ulps of the surface; 256 ulps leaves a wide margin for the error of
#: the next root computation while staying far below any feature a float64 scene can
#: resolve (at |p| = 1 the offset is 5.7e-14).
SPAWN_ULPS = 256.0

#: Shadow rays stop this relative fraction short of the light, so a light placed on a
#: surface is not shadowed by that surface (float64; :func:`shadow_end` in general).
SHADOW_END = 1.0 - 1e-9


def shadow_end(x: np.ndarray) -> float:
    """:data:`SHADOW_END` in the precision of ``x``: ``1 − max(1e-9, 8ε)``."""
    return 1.0 - max(1e-9, 8.0 * precision.of(x).eps)


def offset_scale(p: np.ndarray, magnitude: np.ndarray | float = 0.0) -> np.ndarray:
    """The spawn offset length: ``SPAWN_ULPS·eps·max(max|p_i|, magnitude)``.

    ``magnitude`` is the size of the numbers the hit was computed from
    (:meth:`Shape.magnitude`), per point or scalar. ``eps`` is the precision of ``p``;
    a tiny absolute floor (1e-300 in float64) keeps the offset positive at the origin.
    """
    prec = precision.of(p)
    m = np.maximum(np.maximum(np.abs(p[0]), np.abs(p[1])), np.abs(p[2]))
    return SPAWN_ULPS * prec.eps * np.maximum(np.maximum(m, magnitude), prec.tiny)


def spawn(p: np.ndarray, n: np.ndarray, d: np.ndarray,
          magnitude: np.ndarray | float = 0.0) -> np.ndarray:
    """Origins for rays leaving hit points ``p`` with geometric normals ``n`` along ``d``.

    The origin moves along ``±n``, to the side ``d`` leaves on (pbrt-v4
    ``OffsetRayOrigin``), by :func:`offset_scale`.
    """
    # the side as ±1 in p's precision (np.where of two Python floats is float64, which
    # used to turn every secondary ray of a float32 render into float64)
    side = np.where(dot(n, d) >= 0.0, 1.0, -1.0).astype(p.dtype, copy=False)
    return p + (side * offset_scale(p, magnitude)) * n


def spawn_both(p: np.ndarray, n: np.ndarray, magnitude: np.ndarray | float = 0.0
               ) -> np.ndarray:
    """Both origins :func:`spawn` can give for hits ``p`` (3, M), as one (3, 2M) array:
    column ``i`` leaves along ``+n``, column ``M + i`` along ``−n``.

    ``spawn(p, n, d)[:, j]`` equals column ``i`` or ``M + i`` bit for bit (the side is
    ±1, so ``(±s)·n = ±(s·n)`` exactly): for many rays per hit, the offset is computed
    once per hit and each ray only picks its side.
    """
    step = offset_scale(p, magnitude) * n
    return np.concatenate((p + step, p - step), axis=1)
