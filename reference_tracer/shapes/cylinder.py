"""Cylinder ``|p⊥| = r, 0 ≤ z ≤ H`` about the axis from ``base`` to ``top``.

``z = (p − base)·â`` is the height along the unit axis ``â``, ``p⊥`` the part of
``p − base`` perpendicular to it. Capped (a closed solid, as POV-Ray's default) or an
open tube (POV-Ray's ``open``); docs/povray-semantics.md §7.
"""

from __future__ import annotations

import math

import numpy as np

from .. import precision
from ..roots import quadratic_general_half_b
from ..vec import column, cross, dot, norm, normalize
from .base import BoundingSphere, Shape, ShapeParameterError, flag, length, point

#: Below this ``sin`` of the ray–axis angle a ray is treated as parallel to the axis:
#: its wall crossings would lie beyond 1e150 radii, past any representable height
#: (float64; in general √tiny of the precision, :func:`_axial`).
_AXIAL = 1e-150


def _axial(x: np.ndarray) -> float:
    return math.sqrt(precision.of(x).tiny)  # 1e-150 in float64


def slab(z0: np.ndarray, dz: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Parameter interval where ``lo ≤ z0 + t·dz ≤ hi`` (empty as ``(inf, −inf)``).

    A ray with ``dz = ±0`` is inside for every ``t`` or for none (no 0/0).
    """
    flat = dz == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / np.where(flat, 1.0, dz)
    t_a, t_b = (lo - z0) * inv, (hi - z0) * inv
    inside = (z0 >= lo) & (z0 <= hi)
    inf = np.asarray(np.inf, dtype=t_a.dtype)  # keeps the render's precision
    t0 = np.where(flat, np.where(inside, -inf, inf), np.minimum(t_a, t_b))
    t1 = np.where(flat, np.where(inside, inf, -inf), np.maximum(t_a, t_b))
    return t0, t1


class Cylinder(Shape):
    """A cylinder of radius ``radius`` from ``base`` to ``top``; ``capped`` closes it.

    Notes
    -----
    The wall quadratic ``A t² + 2B t + C`` (``A = |d⊥|²``, ``B = o⊥·d⊥``,
    ``C = |o⊥|² − r²``) is solved from the line's point nearest the axis midpoint,
    with the reduced discriminant in the geometric form
    ``B² − AC = A r² − ((o × d)·â)² = (√A r − |w|)(√A r + |w|)`` (Lagrange's identity;
    the cylinder analogue of Haines et al., RTG ch. 7). The capped solid is the
    intersection of the infinite solid cylinder with the slab ``0 ≤ z ≤ H``, so its
    two roots are ``max`` of the entries and ``min`` of the exits: no rim is counted
    twice, and a ray parallel to the axis (``A = 0``) needs no division.
    """

    kind = "cylinder"
    fields = {"base": point(), "top": point(), "radius": length(), "capped": flag(True)}
    max_roots = 2

    def __init__(self, base, top, radius: float, capped: bool = True):
        self.base = column(base)
        self.top = column(top)
        axis = self.top - self.base
        self.height = float(norm(axis)[0])
        if not self.height > 0.0:
            raise ShapeParameterError("top", "must differ from base")
        self.axis = normalize(axis)
        self.radius = float(radius)
        self.capped = bool(capped)
        self.closed = self.capped
        self.convex = self.capped
        self.mid = self.base + 0.5 * self.height * self.axis

    @classmethod
    def povray(cls, p, sdl):
        op = "" if p.get("capped", True) else " open"
        return (f"cylinder {{ {sdl.vec(p['base'])}, {sdl.vec(p['top'])}, "
                f"{sdl.num(p['radius'])}{op}", "")

    def _local(self, o: np.ndarray, d: np.ndarray):
        """Shift to the point nearest the midpoint; return its shift, z, dz, o⊥, d⊥."""
        om = o - self.mid
        t_c = -dot(om, d)
        o2 = om + t_c * d
        z = dot(o2, self.axis)
        dz = dot(d, self.axis)
        return t_c, z, dz, o2 - z * self.axis, d - dz * self.axis, o2

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        t_c, z, dz, o_p, d_p, o2 = self._local(o, d)
        h2 = 0.5 * self.height
        r = self.radius
        sin_a = norm(cross(d, self.axis))  # √A, accurate for near-axis rays
        a = sin_a * sin_a
        b_half = dot(o_p, d_p)
        w = np.abs(dot(cross(o2, d), self.axis))
        disc = (sin_a * r - w) * (sin_a * r + w)
        rho = norm(o_p)
        c = (rho - r) * (rho + r)
        wall = quadratic_general_half_b(a, b_half, c, disc)
        if self.capped:
            # infinite solid cylinder ∩ slab 0 ≤ z ≤ H
            axial = sin_a < _axial(sin_a)  # A = 0 (or so small that q/A would overflow)
            inf = np.asarray(np.inf, dtype=wall.dtype)
            w0 = np.where(axial, np.where(c <= 0.0, -inf, inf), wall[0])
            w1 = np.where(axial, np.where(c <= 0.0, inf, -inf), wall[1])
            w1 = np.where(np.isfinite(wall[1]) | axial, w1, -np.inf)
            s0, s1 = slab(z, dz, -h2, h2)
            t0, t1 = np.maximum(w0, s0), np.minimum(w1, s1)
            hit = t0 <= t1
            return np.stack((np.where(hit, t0 + t_c, np.inf), np.where(hit, t1 + t_c, np.inf)))
        # open tube: wall roots within the height
        finite = np.isfinite(wall)
        zt = z + np.where(finite, wall, 0.0) * dz
        keep = finite & (zt >= -h2) & (zt <= h2)
        return np.sort(np.where(keep, wall + t_c, np.inf), axis=0)

    def _parts(self, p: np.ndarray):
        q = p - self.base
        z = dot(q, self.axis)
        q_p = q - z * self.axis
        return z, q_p, norm(q_p)

    def _on_cap(self, z, rho):
        """Whether the nearest surface part is a cap, and which (+1 top, −1 base)."""
        top = z >= 0.5 * self.height
        d_cap = np.where(top, np.abs(z - self.height), np.abs(z))
        cap = self.capped & (d_cap < np.abs(rho - self.radius))
        return cap, np.where(top, 1.0, -1.0).astype(z.dtype, copy=False)

    def normal(self, p: np.ndarray) -> np.ndarray:
        z, q_p, rho = self._parts(p)
        cap, side = self._on_cap(z, rho)
        radial = q_p / np.where(rho > 0.0, rho, 1.0)
        return np.where(cap, side * self.axis, radial)

    def refine(self, p: np.ndarray) -> np.ndarray:
        z, q_p, rho = self._parts(p)
        cap, side = self._on_cap(z, rho)
        safe = np.where(rho > 0.0, rho, 1.0)
        # cap: onto its plane, inside the rim; wall: onto the radius, within the height
        z_new = np.where(cap, np.where(side > 0.0, self.height, 0.0), np.clip(z, 0.0, self.height))
        scale = np.where(cap, np.minimum(1.0, self.radius / safe), self.radius / safe)
        return self.base + z_new * self.axis + scale * q_p

    def contains(self, p: np.ndarray) -> np.ndarray:
        if not self.capped:
            return super().contains(p)
        z, _, rho = self._parts(p)
        return (rho < self.radius) & (z > 0.0) & (z < self.height)

    def bounding_sphere(self) -> BoundingSphere:
        return BoundingSphere(self.mid, float(np.hypot(0.5 * self.height, self.radius)))
