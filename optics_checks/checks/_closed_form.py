"""Closed-form ray optics for predicting where things appear in an image.

The predictions of the geometric render checks are made here, from the scene's numbers
and the textbook laws, in float64 numpy over (N, 3) rows of ray directions; no
implementation is called. Conventions: ``d`` travels toward the surface, ``n`` is the
unit normal on the incident side, ``eta = n_incident / n_transmitted``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Secondary rays may start this many units of roundoff × (1 + max|p|) off the surface,
#: on the side they leave toward: Mitsuba 3 offsets spawned rays by its ``RayEpsilon`` =
#: 1500·2⁻²⁴ relative to the hit point's magnitude (float32); pbrt-v4 bounds the offset
#: by the intersection's error, far less. The geometric checks add the edge shift such an
#: offset causes (traced in closed form, :func:`spawned`) to their bounds: for a float64
#: renderer it is ~1e-10 px, for a float32 one a few hundredths of a pixel.
SPAWN_ULPS = 1536.0


def spawned(p: np.ndarray, toward: np.ndarray, u: float) -> np.ndarray:
    """``p`` moved by ``SPAWN_ULPS·u·(1 + max|p|)`` along the unit normal ``toward``."""
    size = 1.0 + np.max(np.abs(p), axis=-1, keepdims=True)
    return p + SPAWN_ULPS * u * size * np.asarray(toward, dtype=np.float64)


def unit(v: np.ndarray) -> np.ndarray:
    """Rows of ``v`` scaled to unit length."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reflect(d: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Mirror direction ``d − 2(d·n)n`` (law of reflection, docs/chapter-formulas.md §11)."""
    return d - 2.0 * np.sum(d * n, axis=-1, keepdims=True) * n


def refract(d: np.ndarray, n: np.ndarray, eta: float) -> tuple[np.ndarray, np.ndarray]:
    """Snell's law in vector form (docs/chapter-formulas.md §11) and the TIR mask.

    ``t = η d + (η cos θi − √(1 − η² sin² θi)) n`` with ``cos θi = −d·n``.
    """
    cos_i = -np.sum(d * n, axis=-1, keepdims=True)
    k = 1.0 - eta * eta * (1.0 - cos_i * cos_i)
    tir = k[..., 0] < 0.0
    t = eta * d + (eta * cos_i - np.sqrt(np.maximum(k, 0.0))) * n
    return t, tir


def plane_distance(o: np.ndarray, d: np.ndarray, point, normal) -> np.ndarray:
    """Ray parameter where ``o + t d`` meets the plane (NaN if parallel or behind)."""
    nrm = np.asarray(normal, dtype=np.float64)
    den = d @ nrm
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((np.asarray(point, dtype=np.float64) - o) @ nrm) / den
    return np.where(t > 0.0, t, np.nan)


def sphere_distance(o: np.ndarray, d: np.ndarray, center, radius: float) -> np.ndarray:
    """Nearest positive ray parameter on a sphere (unit ``d``), NaN on a miss."""
    oc = o - np.asarray(center, dtype=np.float64)
    b = np.sum(oc * d, axis=-1)
    c = np.sum(oc * oc, axis=-1) - radius * radius
    disc = b * b - c
    with np.errstate(invalid="ignore"):
        t = -b - np.sqrt(disc)
    return np.where((disc >= 0.0) & (t > 0.0), t, np.nan)


def sphere_n_dot_h(o: np.ndarray, d: np.ndarray, center, radius: float,
                   light) -> np.ndarray:
    """Blinn's ``N·H`` where unit rays ``(o, d)`` first hit a sphere lit by a point
    light (docs/chapter-formulas.md §3); NaN on a miss."""
    t = sphere_distance(o, d, center, radius)
    p = o + t[..., None] * d
    n = (p - np.asarray(center)) / radius
    h = unit(unit(np.asarray(light) - p) + unit(o - p))
    return np.sum(n * h, axis=-1)


@dataclass(frozen=True)
class HalfPlane:
    """An emitter edge: the line through ``point`` along unit ``along`` in a plane of unit
    normal ``normal``; the lit side is toward ``across = normal × along``."""

    point: tuple[float, float, float]
    along: tuple[float, float, float]
    normal: tuple[float, float, float]

    @property
    def across(self) -> np.ndarray:
        return np.cross(self.normal, self.along)

    def margin(self, p: np.ndarray) -> np.ndarray:
        """Signed distance of points ``p`` (in the plane) from the edge, > 0 on the lit side."""
        return (p - np.asarray(self.point)) @ self.across

    def landing(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Where rays ``o + t d`` meet the emitter's plane (NaN rows where they do not)."""
        t = plane_distance(o, d, self.point, self.normal)
        return o + t[..., None] * d

    def rectangle(self, length: float, width: float) -> dict[str, list[float]]:
        """``corner, edge1, edge2`` of a ``length`` × ``width`` lit rectangle along the edge,
        with ``edge1 × edge2`` along ``normal`` (the side a one-sided emitter lights)."""
        a, c = np.asarray(self.along), self.across
        corner = np.asarray(self.point) - 0.5 * length * a
        return {"corner": corner.tolist(), "edge1": (length * a).tolist(),
                "edge2": (width * c).tolist()}


def rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """``v`` rotated by ``angle`` (radians) about the unit ``axis`` (Rodrigues)."""
    v, k = np.asarray(v, dtype=np.float64), unit(np.asarray(axis, dtype=np.float64))
    return (v * np.cos(angle) + np.cross(k, v) * np.sin(angle)
            + k * (k @ v) * (1.0 - np.cos(angle)))
