"""Photon emission: from each light toward a target's bounding sphere (docs/caustics.md §2).

A photon is a ray with a *base power*: the flux it stands for, before the transmittances
of its path and before the light's distance attenuation (applied where it is stored,
:mod:`.tracing`). The direct term of a light of colour C gives a surface facing it the
irradiance C·F(d) (docs/chapter-formulas.md §6–§7); photons are normalised to give the
same irradiance where nothing is in the way:

* directional light: origins uniform on a disc perpendicular to the light covering the
  target's bounding sphere, base power ``C·A/N`` (A the disc's area);
* point and spot light: directions uniform in the cone subtended by the bounding sphere
  (solid angle Ω), base power ``C·Ω/N``, times the spot profile; at storage
  ``× F(ℓ)·ℓ²`` with ℓ the photon's path length;
* multi-point sources (sphere, tube, window): each point a point light of share w_j,
  photon i leaving point ``i mod n``.

Directions come from a :class:`numpy.random.Generator` seeded by (seed, light, target),
drawn chunk by chunk in a fixed order: the map depends on the seed only.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..lights.area import AreaLight
from ..lights.base import Light
from ..lights.directional import DirectionalLight
from ..lights.point import PointLight
from ..lights.spot import SpotLight

#: Photons per emitted chunk: memory is bounded by the chunk, not by the photon count.
CHUNK = 65_536


@dataclass
class Emitted:
    """One chunk of photons from one light: structure of arrays, ``N`` photons."""

    o: np.ndarray  # (3, N)
    d: np.ndarray  # (3, N) unit
    base: np.ndarray  # (3, N) base power
    spread: bool  # True: multiply by F(ℓ)·ℓ² at storage (point-like emitters)


def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing the unit ``axis`` (3,) to an orthonormal frame."""
    a = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, a)
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _cone(q: np.ndarray, centre: np.ndarray, radius: float, u: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions (3, N) uniform in the cone from points ``q`` (3, N) around a sphere,
    and the cone's solid angle (N,); the whole sphere of directions from inside it."""
    v = centre[:, None] - q
    dist = np.sqrt(np.sum(v * v, axis=0))
    inside = dist <= radius
    cos_a = np.where(inside, -1.0, np.sqrt(np.maximum(0.0, 1.0 - (radius / np.where(
        inside, 1.0, dist)) ** 2)))
    axis = np.where(inside, np.array([[0.0], [0.0], [1.0]]), v / np.where(dist > 0, dist, 1.0))
    # uniform in solid angle: cos θ uniform on [cos α, 1]
    cos_t = 1.0 - u[0] * (1.0 - cos_a)
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t))
    phi = 2.0 * np.pi * u[1]
    # per-photon frames (axis varies only between points of a multi-point light)
    ref = np.where(np.abs(axis[0]) < 0.9, np.array([[1.0], [0.0], [0.0]]),
                   np.array([[0.0], [1.0], [0.0]]))
    e1 = np.cross(axis, ref, axis=0)
    e1 /= np.sqrt(np.sum(e1 * e1, axis=0))
    e2 = np.cross(axis, e1, axis=0)
    d = cos_t * axis + sin_t * (np.cos(phi) * e1 + np.sin(phi) * e2)
    return d, 2.0 * np.pi * (1.0 - cos_a)


def emit(light: Light, centre: np.ndarray, radius: float, count: int, reach: float,
         rng: np.random.Generator) -> Iterator[Emitted]:
    """Chunks of ``count`` photons from ``light`` toward the sphere (``centre`` (3,),
    ``radius``); ``reach`` is a distance beyond which nothing lies (directional start)."""
    color = np.asarray(light.color, dtype=np.float64)[:, None]
    for a in range(0, count, CHUNK):
        n = min(CHUNK, count - a)
        u = rng.random((2, n))
        if isinstance(light, DirectionalLight):
            axis = light.direction.reshape(3)
            e1, e2 = _frame(axis)
            r = radius * np.sqrt(u[0])
            phi = 2.0 * np.pi * u[1]
            start = centre - axis * (radius + reach)
            o = start[:, None] + r * np.cos(phi) * e1[:, None] + r * np.sin(phi) * e2[:, None]
            d = np.broadcast_to(axis[:, None], (3, n)).copy()
            yield Emitted(o, d, np.broadcast_to(color * (np.pi * radius * radius / count),
                                                (3, n)).copy(), False)
        elif isinstance(light, PointLight | SpotLight):
            q = np.broadcast_to(light.position.reshape(3, 1), (3, n))
            d, omega = _cone(q, centre, radius, u)
            base = color * (omega / count)
            if isinstance(light, SpotLight):
                base = base * light.profile_factor(light.axis.reshape(3) @ d)
            yield Emitted(q.copy(), d, base, True)
        elif isinstance(light, AreaLight):
            k = light.n_points
            j = np.arange(a, a + n) % k
            per_point = count // k + (np.arange(k) < count % k)  # photons from each point
            share = (light.grid_weights if light.grid_weights is not None
                     else np.full(k, 1.0 / k))
            q = light.points[:, j]
            d, omega = _cone(q, centre, radius, u)
            yield Emitted(q.copy(), d, color * (share[j] * omega / per_point[j]), True)
        else:
            raise ValueError(f"photons: light kind {light.kind!r} does not emit photons")
