"""Torus ``(√(x² + y²) − R)² + z² = r²`` in its local frame (axis ``z``, centre 0).

``R`` is the major radius (centre of the tube to the axis) and ``r < R`` the minor
(tube) radius; POV-Ray's ``torus { R, r }`` is the same surface with axis ``y``
(docs/povray-semantics.md §7).
"""

from __future__ import annotations

import numpy as np

from .. import precision
from ..roots import quartic
from ..vec import cols, column, dot, norm, normalize, orthonormal_basis, set_cols
from .base import BoundingSphere, Shape, ShapeParameterError, direction, length, point

#: Relative inflation of the bounding sphere used to cull rays before the quartic:
#: covers the rounding of the perpendicular distance (≈ eps·|o|) for origins up to
#: 1e9 bounding radii away, so a grazing hit on the outer equator is never culled.
_CULL_SLACK = 1e-6


#: Tangent tolerance of the quartic in units of ``R + r`` (``quartic``'s ``pair_tol``):
#: ``2√ε``. An exactly tangent ray's ``a0`` is zero to ~ε, which splits its double root
#: into a pair ``±i√ε``; accepting it admits near misses closer than ~``4ε(R+r)²/r``
#: (a few ulps), far below the spawn offset, so spawned rays never re-hit.
_PAIR_TOL = 2.0 * float(np.sqrt(np.finfo(np.float64).eps))


#: Relative margin of :meth:`Torus.occludes` (float64; 1e4·eps in a coarser precision):
#: a point counts as inside only deeper than ``_CERTAIN·r`` below the surface, an end as
#: outside only that far above it. The quartic's roots are good to ~1e-12 of ``R + r``,
#: six orders below, and such a chord's two crossings are ~3e-3·r apart (no double root).
_CERTAIN = 1e-6


#: Parts of a segment's stretch in the slab |z| ≤ r that :meth:`Torus.clears` bounds one
#: by one (4 clears most near misses in the reference scenes; the quartic costs ~30×).
_PIECES = 4


def _pair_tol(x: np.ndarray) -> float:
    """:data:`_PAIR_TOL` in the precision of ``x`` (``2√ε``)."""
    return 2.0 * float(np.sqrt(precision.of(x).eps))


class Torus(Shape):
    """A torus of centre ``center``, unit axis ``axis`` and radii ``R > r > 0``.

    Notes
    -----
    ``roots`` follows docs/verification-methods.md §3: rays that miss the bounding sphere
    (radius ``R + r``) are culled; the others are moved to the point of their line
    nearest the centre (Wald, RTG II ch. 34; POV-Ray ``torus.cpp`` moves to the
    bounding sphere), expressed in the local frame in units of ``R + r``, so the
    quartic's coefficients are O(1) whatever the ray's origin distance. The quartic
    is then solved by :func:`reference_tracer.roots.quartic`, which polishes on this
    shifted polynomial.
    """

    kind = "torus"
    fields = {"center": point(), "axis": direction(), "major_radius": length(),
              "minor_radius": length()}
    max_roots = 4
    closed = True

    def __init__(self, center, axis, major_radius: float, minor_radius: float):
        self.centre = column(center)
        self.axis = normalize(column(axis))
        self.major = float(major_radius)
        self.minor = float(minor_radius)
        if not self.minor < self.major:
            raise ShapeParameterError(
                "minor_radius", f"must be < major_radius (got {self.minor} >= {self.major})"
            )
        self.u, self.v = orthonormal_basis(self.axis)
        self.bound = self.major + self.minor

    @classmethod
    def povray(cls, p, sdl):
        # docs/povray-semantics.md §7: POV-Ray's torus has axis y; map y to the axis with a
        # rotation matrix
        a = np.asarray(p["axis"], dtype=np.float64)
        a = a / np.linalg.norm(a)
        u = sdl.perpendicular(a)
        u = u / np.linalg.norm(u)
        w = np.cross(u, a)
        c = np.asarray(p["center"], dtype=np.float64)
        m = ", ".join(sdl.num(x) for x in (*u, *a, *w, *c))
        return (f"torus {{ {sdl.num(p['major_radius'])}, {sdl.num(p['minor_radius'])}",
                f" matrix <{m}>")

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        n = o.shape[1]
        out = np.full((4, n), np.inf, dtype=o.dtype)
        # cull with the bounding sphere (perpendicular distance of the line)
        oc = o - self.centre
        b_half = dot(oc, d)
        perp = oc - b_half * d
        idx = np.flatnonzero(norm(perp) <= self.bound * (1.0 + _CULL_SLACK))
        if idx.size == 0:
            return out
        # local frame, origin at the line's point nearest the centre, units of R + r
        p, dd = cols(perp, idx), cols(d, idx)
        s = 1.0 / self.bound
        x, y, z = dot(self.u, p) * s, dot(self.v, p) * s, dot(self.axis, p) * s
        dx, dy, dz = dot(self.u, dd), dot(self.v, dd), dot(self.axis, dd)
        big, small = self.major * s, self.minor * s
        # quartic (|p|² + R² − r²)² − 4R²(x² + y²) in t (|d| = 1); Hanrahan 1983
        e = x * dx + y * dy + z * dz
        k = x * x + y * y + z * z + (big - small) * (big + small)
        rho = np.hypot(x, y)
        core = np.hypot(rho - big, z)  # distance to the core circle
        a3 = 4.0 * e
        a2 = 4.0 * e * e + 2.0 * k - 4.0 * big * big * (dx * dx + dy * dy)
        a1 = 4.0 * e * k - 8.0 * big * big * (x * dx + y * dy)
        # a0 = k² − 4R²ρ², factored: k − 2Rρ = (core − r)(core + r)
        a0 = (core - small) * (core + small) * (k + 2.0 * big * rho)
        t = quartic((a3, a2, a1, a0), pair_tol=_pair_tol(a0))
        set_cols(out, idx, -b_half[idx] + self.bound * t)
        return out

    def occludes(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray) -> np.ndarray:
        """Segments that cross the torus's mid-plane well inside the tube and end well
        outside it: such a segment leaves the solid between the two, away from both
        ends, so the quartic finds that crossing in ``(0, t_max)`` (Shape.occludes).
        "Well" is :data:`_CERTAIN` of ``r`` plus the rounding of the coordinates."""
        eps = precision.of(o).eps
        oc = o - self.centre
        finite = np.isfinite(t_max)
        end = np.where(finite, t_max, 0.0)
        margin = self.minor * max(_CERTAIN, 1e4 * eps) + 64.0 * eps * (
            np.max(np.abs(oc), axis=0) + end)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = -dot(self.axis, oc) / dot(self.axis, d)
            inside = (t > 0.0) & (t < t_max) & (
                self._core_distance(oc + t * d) < self.minor - margin)
            end_out = ~finite | (self._core_distance(oc + end * d) > self.minor + margin)
        return inside & end_out

    def clears(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray) -> np.ndarray:
        """Segments that surely miss the torus (Shape.clears), seen in the meridian
        half-plane (ρ, z) = (distance to the axis, height), where the torus is the disc
        ``(ρ − R)² + z² ≤ r²`` and a segment's ρ(t) is convex, z(t) affine:

        * it never enters the slab ``|z| ≤ r``;
        * it starts in the slab on the hole's side, ``ρ < h(z) = R − √(r² − z²)``, and
          ends that side of the tangent line of the convex h∘z at its start: the chord of
          the convex ρ(t) then stays below the tangent, hence below h (the rays of the
          torus's own points on its inner half, which the outer-half rule of
          :meth:`supports` leaves to the quartic);
        * on each of :data:`_PIECES` parts of its stretch in the slab, the box of its ρ
          and z ranges (ρ is largest at an end, smallest at its nearest approach to the
          axis) keeps farther than r from the core point (R, 0).

        Margins: :data:`_CERTAIN` of r plus 64ε of the coordinates (and of the slope's
        terms), as :meth:`occludes`.
        """
        eps = precision.of(o).eps
        r, big = self.minor, self.major
        oc = o - self.centre
        z0, dz = dot(self.axis, oc), dot(self.axis, d)
        op, dp = oc - z0 * self.axis, d - dz * self.axis
        fuzz = 64.0 * eps * (np.max(np.abs(oc), axis=0) + big + r)
        sure = r * max(_CERTAIN, 1e4 * eps)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            rz = r + sure + fuzz  # the slab, widened by the margin
            ta, tb = (-rz - z0) / dz, (rz - z0) / dz
            flat = dz == 0.0
            lo = np.where(flat, 0.0, np.maximum(np.minimum(ta, tb), 0.0))
            hi = np.where(flat, np.where(np.abs(z0) < rz, t_max, -1.0),
                          np.minimum(np.maximum(ta, tb), t_max))
            clear = lo > hi
            fin = np.isfinite(hi) & ~clear
            # the hole's side, from a start in the slab
            w0 = np.sqrt(np.maximum((r - z0) * (r + z0), 0.0))
            h0 = big - w0
            m0 = fuzz + 64.0 * eps * r * r / w0  # √ of a small r² − z² is less exact
            rise = (z0 / w0) * dz * hi  # the tangent's rise over the stretch
            start = (lo == 0.0) & (norm(op) < h0 - m0)
            end = norm(op + hi * dp) < h0 + rise - (m0 + sure + 64.0 * eps * np.abs(rise))
            clear |= fin & start & end
            todo = np.flatnonzero(fin & ~clear)
            if todo.size:
                clear[todo] = self._pieces_clear(cols(op, todo), cols(dp, todo), z0[todo],
                                                 dz[todo], lo[todo], hi[todo],
                                                 fuzz[todo] + sure)
        return clear

    def _pieces_clear(self, op, dp, z0, dz, lo, hi, margin) -> np.ndarray:
        """Whether every one of :data:`_PIECES` parts of ``[lo, hi]`` keeps its (ρ, z) box
        farther than ``r + margin`` (+ the rounding of ρ at t) from the core point."""
        eps = precision.of(op).eps
        pp = dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]
        t_near = np.where(pp > 0.0, -dot(op, dp) / np.where(pp > 0.0, pp, 1.0), lo)
        margin = margin + 64.0 * eps * hi
        clear = np.ones(lo.size, dtype=bool)
        a, rho_a = lo, norm(op + lo * dp)
        for k in range(1, _PIECES + 1):
            b = lo + (hi - lo) * (k / _PIECES)
            rho_b = norm(op + b * dp)
            rho_c = norm(op + np.clip(t_near, a, b) * dp)
            za, zb = z0 + a * dz, z0 + b * dz
            off_z = np.maximum(0.0, np.maximum(np.minimum(za, zb), -np.maximum(za, zb)))
            off_rho = np.maximum(0.0, np.maximum(self.major - np.maximum(rho_a, rho_b),
                                                 np.minimum(rho_c, np.minimum(rho_a, rho_b))
                                                 - self.major))
            clear &= np.hypot(off_rho, off_z) > self.minor + margin
            a, rho_a = b, rho_b
        return clear

    def supports(self, p: np.ndarray) -> np.ndarray:
        """The outer half of the tube (distance to the axis ≥ R, with a margin for the
        rounding of a refined point: ``max(1e-9, 64ε)·R`` and 64ε of its coordinates).
        There the tangent plane touches
        the torus's support: the torus is the set of points within r of the core circle,
        whose support along a unit n is ``R·|n across the axis| + r``, and p·n equals it
        exactly when p is on the outer half (docs/adding-a-shape.md §1)."""
        eps = precision.of(p).eps
        rho = self._axial(p - self.centre)[1]
        slack = max(1e-9, 64.0 * eps) * self.major + 64.0 * eps * np.max(np.abs(p), axis=0)
        return rho >= self.major + slack

    def _axial(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Height along the axis and distance from the axis of ``centre + q``."""
        z = dot(self.axis, q)
        return z, norm(q - z * self.axis)

    def _core_distance(self, q: np.ndarray) -> np.ndarray:
        """Distance from ``centre + q`` to the core circle (NaN where q is not finite)."""
        z, rho = self._axial(q)
        return np.hypot(rho - self.major, z)

    def _tube(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Core-circle point nearest ``p`` and the offset ``p − core``."""
        q = p - self.centre
        planar = normalize(q - dot(q, self.axis) * self.axis)
        # on the axis every core point is nearest: take the frame's u
        planar = np.where(np.any(planar != 0.0, axis=0), planar, self.u)
        core = self.centre + self.major * planar
        return core, p - core

    def normal(self, p: np.ndarray) -> np.ndarray:
        # ∇ of the distance to the core circle: parallel to ∇f of the quartic on the surface
        return normalize(self._tube(p)[1])

    def refine(self, p: np.ndarray) -> np.ndarray:
        core, off = self._tube(p)
        return core + self.minor * normalize(off)

    def contains(self, p: np.ndarray) -> np.ndarray:
        return norm(self._tube(p)[1]) < self.minor

    def bounding_sphere(self) -> BoundingSphere:
        return BoundingSphere(self.centre, self.bound)
