"""Cone ``|q⊥| = k ζ, 0 ≤ ζ ≤ H`` with apex ``A``, base centre ``B`` and ``k = r/H``.

``ζ = (p − A)·û`` is the depth below the apex along ``û = (B − A)/H`` and ``q⊥`` the
part of ``p − A`` perpendicular to ``û``. Capped by the base disc (a closed solid,
POV-Ray's default for ``cone { B, r, A, 0 }``) or open; docs/povray-semantics.md §7.
"""

from __future__ import annotations

import numpy as np

from ..roots import quadratic_general_half_b
from ..vec import column, cross, dot, norm, normalize
from .base import BoundingSphere, Shape, ShapeParameterError, flag, length, point
from .cylinder import slab


class Cone(Shape):
    """A cone of base centre ``base``, base radius ``radius`` and apex ``apex``.

    Notes
    -----
    With ``Q(v) = |v⊥|² − k² v_ζ²`` the wall is ``Q(o + t d) = A t² + 2B t + C = 0``.
    It is solved from the line's point nearest the apex, with the reduced discriminant
    in the geometric form ``B² − AC = k²|w⊥|² − w_ζ²`` for ``w = o × d`` (Lagrange's
    identity for the form ``diag(1, 1, −k²)``: ``(oᵀMd)² − (oᵀMo)(dᵀMd) =
    −det M (o×d)ᵀM⁻¹(o×d)``), and ``A``, ``C`` as products of sums and differences.
    ``A = 0`` (a ray parallel to a surface line) leaves the linear root. The capped
    solid is the convex single-nappe cone ``Q ≤ 0, ζ ≥ 0`` intersected with the
    half-space ``ζ ≤ H``; along a line the nappe is
    ``[t0, t1]`` (``A > 0``), ``[t1, ∞)`` or ``(−∞, t0]`` (``A < 0``, by the sign of
    ``d_ζ``), or a half-line from the linear root (``A = 0``). A ray through the apex
    has ``w = 0``, a double root there.
    """

    kind = "cone"
    fields = {"base": point(), "apex": point(), "radius": length(), "capped": flag(True)}
    max_roots = 2

    def __init__(self, base, apex, radius: float, capped: bool = True):
        self.base = column(base)
        self.apex = column(apex)
        axis = self.base - self.apex
        self.height = float(norm(axis)[0])
        if not self.height > 0.0:
            raise ShapeParameterError("apex", "must differ from base")
        self.u = normalize(axis)
        self.radius = float(radius)
        self.k = self.radius / self.height
        self.capped = bool(capped)
        self.closed = self.capped
        self.convex = self.capped

    @classmethod
    def povray(cls, p, sdl):
        op = "" if p.get("capped", True) else " open"
        return (f"cone {{ {sdl.vec(p['base'])}, {sdl.num(p['radius'])}, {sdl.vec(p['apex'])}, "
                f"0{op}", "")

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        k, h = self.k, self.height
        # shift to the line's point nearest the apex
        oa = o - self.apex
        t_c = -dot(oa, d)
        o2 = oa + t_c * d
        zo, dz = dot(o2, self.u), dot(d, self.u)
        o_p, d_p = o2 - zo * self.u, d - dz * self.u
        w = cross(o2, d)
        w_z = dot(w, self.u)
        w_p = norm(w - w_z * self.u)
        s_d = norm(cross(d, self.u))  # |d⊥|, accurate for near-axis rays
        rho = norm(o_p)
        a = (s_d - k * np.abs(dz)) * (s_d + k * np.abs(dz))
        b_half = dot(o_p, d_p) - k * k * zo * dz
        c = (rho - k * np.abs(zo)) * (rho + k * np.abs(zo))
        disc = (k * w_p - np.abs(w_z)) * (k * w_p + np.abs(w_z))
        # A < 0: the line crosses both nappes, so Δ ≥ 0 (rounding only)
        disc = np.where(a < 0.0, np.maximum(disc, 0.0), disc)
        r = quadratic_general_half_b(a, b_half, c, disc)
        if not self.capped:
            finite = np.isfinite(r)
            zt = zo + np.where(finite, r, 0.0) * dz
            keep = finite & (zt >= 0.0) & (zt <= h)
            return np.sort(np.where(keep, r + t_c, np.inf), axis=0)
        # single nappe Q ≤ 0, ζ ≥ 0 along the line, as an interval [lo, hi]
        two = np.isfinite(r[1])
        one = np.isfinite(r[0]) & ~two  # A = 0, or q/A overflowed: a root at infinity
        inf = np.full_like(a, np.inf)
        down = dz > 0.0  # ζ grows along the ray
        pos = (a > 0.0) & two
        mid = zo + 0.5 * np.where(pos, r[0] + r[1], 0.0) * dz
        pos &= mid >= 0.0  # else the segment is inside the other nappe
        neg = (a < 0.0) & two
        lin_lo = one & down & (b_half < 0.0)
        lin_hi = one & ~down & (b_half > 0.0)
        lo = np.select([pos, neg & down, neg, lin_lo, lin_hi], [r[0], r[1], -inf, r[0], -inf], inf)
        hi = np.select([pos, neg & down, neg, lin_lo, lin_hi], [r[1], inf, r[0], inf, r[0]], -inf)
        # ∩ half-space ζ ≤ H (the base plane)
        s0, s1 = slab(zo, dz, -np.inf, h)
        t0, t1 = np.maximum(lo, s0), np.minimum(hi, s1)
        hit = (t0 <= t1) & np.isfinite(t0) & np.isfinite(t1)
        return np.stack((np.where(hit, t0 + t_c, np.inf), np.where(hit, t1 + t_c, np.inf)))

    def _parts(self, p: np.ndarray):
        q = p - self.apex
        z = dot(q, self.u)
        q_p = q - z * self.u
        return z, q_p, norm(q_p)

    def _on_cap(self, z, rho):
        """Whether the base disc is nearer than the wall (distances in the meridian plane)."""
        d_wall = np.abs(rho - self.k * z) / np.hypot(1.0, self.k)
        return self.capped & (np.abs(z - self.height) < d_wall)

    def normal(self, p: np.ndarray) -> np.ndarray:
        z, q_p, rho = self._parts(p)
        radial = q_p / np.where(rho > 0.0, rho, 1.0)
        # ∇(|q⊥| − kζ) / |…|; at the apex itself the axis direction −û
        wall = (radial - self.k * self.u) / np.hypot(1.0, self.k)
        wall = np.where(rho > 0.0, wall, -self.u)
        return np.where(self._on_cap(z, rho), self.u, wall)

    def refine(self, p: np.ndarray) -> np.ndarray:
        z, q_p, rho = self._parts(p)
        cap = self._on_cap(z, rho)
        safe = np.where(rho > 0.0, rho, 1.0)
        # wall: orthogonal projection onto the generator (k, 1)/√(1+k²) in the meridian plane
        s = (self.k * rho + z) / (1.0 + self.k * self.k)
        z_w = np.clip(s, 0.0, self.height)
        z_new = np.where(cap, self.height, z_w)
        rho_new = np.where(cap, np.minimum(rho, self.radius), self.k * z_w)
        return self.apex + z_new * self.u + (rho_new / safe) * q_p

    def contains(self, p: np.ndarray) -> np.ndarray:
        if not self.capped:
            return super().contains(p)
        z, _, rho = self._parts(p)
        return (rho < self.k * z) & (z < self.height)

    def bounding_sphere(self) -> BoundingSphere:
        # The smallest sphere holding the base circle and the apex: centred on the axis
        # at c = (h² − r²)/(2h) above the base, radius √(c² + r²) = h − c, when that is
        # above the base (h > r); else the base circle's own sphere. It is 7 % smaller than the
        # sphere about the axis midpoint for the reference scene's h = 3, r = 1.
        h, r = self.height, self.radius
        c = (h * h - r * r) / (2.0 * h)
        if c <= 0.0:
            return BoundingSphere(self.base, r)
        return BoundingSphere(self.base + (c / h) * (self.apex - self.base), float(np.hypot(c, r)))
