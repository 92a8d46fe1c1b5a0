"""Half-cylinder: the D-shaped solid of a semicircular lab block.

The capped cylinder ``|p⊥| ≤ r, 0 ≤ z ≤ H`` about the axis from ``base`` to ``top``
(see :mod:`reference_tracer.shapes.cylinder`), cut by the plane through the axis whose
outward normal is ``flat_normal``: the solid keeps ``f̂·(p − base) ≤ 0``. Its surface is
the flat rectangular face (through the axis), the curved half of the wall and two
half-disk caps.
"""

from __future__ import annotations

import numpy as np

from ..vec import column, cross, dot, norm, normalize
from .base import BoundingSphere, Shape, ShapeParameterError, direction, length, point
from .cylinder import Cylinder

#: ``|cos|`` of the angle between ``flat_normal`` and the axis above which the two are
#: not accepted as perpendicular (the normal is then re-orthogonalised exactly).
_PERPENDICULAR_TOL = 1e-9


class HalfCylinder(Shape):
    """The half of a capped cylinder on the side opposite ``flat_normal``.

    Parameters
    ----------
    base, top : array_like, shape (3,)
        Centres of the two caps; the axis is ``top − base``.
    radius : float
        Radius of the curved face.
    flat_normal : array_like, shape (3,)
        Outward normal of the flat face; it must be perpendicular to the axis.

    Raises
    ------
    ShapeParameterError
        If ``top == base`` or ``flat_normal`` is not perpendicular to the axis.

    Notes
    -----
    The solid is convex: the intersection of the slab ``0 ≤ z ≤ H``, the infinite solid
    cylinder and the half-space ``f̂·p ≤ f̂·base``. Its two roots are the ``max`` of the
    three entry parameters and the ``min`` of the three exits (``K = 2``); the first two
    come from :class:`Cylinder` (capped), the half-space one is a plane root computed as
    ``(c − f̂·o)/(f̂·d)`` with ``c = f̂·base`` (the form of :class:`Plane`, whose rounding is
    a few ulps of ``|o|`` and not of ``|o − base|``, so that a hit on the flat face near
    the world origin stays within :func:`reference_tracer.rays.spawn`'s offset; ``refine``
    projects flat-face points the same way, and rebuilds other points from the axis
    midpoint, the frame of the cylinder's roots, rather than from ``base``). A ray
    lying in the flat face's plane (``f̂·d = 0`` and ``f̂·o = c``) counts as inside the
    half-space: it grazes the flat face and its roots are the cylinder's.
    """

    kind = "half_cylinder"
    fields = {"base": point(), "top": point(), "radius": length(), "flat_normal": direction()}
    max_roots = 2
    closed = True
    convex = True

    def __init__(self, base, top, radius: float, flat_normal):
        self._cyl = Cylinder(base, top, radius, capped=True)
        self.base, self.top, self.axis = self._cyl.base, self._cyl.top, self._cyl.axis
        self.height, self.radius = self._cyl.height, self._cyl.radius
        f = normalize(column(flat_normal))
        if not float(norm(f)[0]) > 0.0:
            raise ShapeParameterError("flat_normal", "must be a non-zero vector")
        cos_fa = float(dot(f, self.axis)[0])
        if abs(cos_fa) > _PERPENDICULAR_TOL:
            raise ShapeParameterError(
                "flat_normal", f"must be perpendicular to the axis top - base (cos = {cos_fa:.3g})")
        self.flat_normal = normalize(f - cos_fa * self.axis)
        # in-plane unit vector completing (axis, flat_normal) to a frame: p⊥ = x ê + y f̂
        self.e = normalize(cross(self.flat_normal, self.axis))
        # points are measured from the axis midpoint, the frame Cylinder.roots uses
        self.mid = self._cyl.mid
        self.offset = float(dot(self.flat_normal, self.mid)[0])

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        c = self._cyl.roots(o, d)  # entry/exit of the capped solid cylinder
        g0 = dot(self.flat_normal, o) - self.offset  # signed height above the cut plane
        gd = dot(self.flat_normal, d)
        flat = gd == 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            t_p = -g0 / np.where(flat, 1.0, gd)
        inside = g0 <= 0.0
        # half-space g0 + t·gd ≤ 0: t ≥ t_p going down (gd < 0), t ≤ t_p going up
        inf = np.asarray(np.inf, dtype=t_p.dtype)  # keeps the render's precision
        h0 = np.where(flat, np.where(inside, -inf, inf), np.where(gd < 0.0, t_p, -inf))
        h1 = np.where(flat, np.where(inside, inf, -inf), np.where(gd > 0.0, t_p, inf))
        t0 = np.maximum(c[0], h0)
        t1 = np.minimum(c[1], h1)
        hit = np.isfinite(c[0]) & (t0 <= t1)
        return np.stack((np.where(hit, t0, np.inf), np.where(hit, t1, np.inf)))

    def _coords(self, p: np.ndarray):
        """Height ``z`` from the midpoint along the axis, in-plane ``x`` (ê) and ``y`` (f̂)."""
        q = p - self.mid
        return dot(q, self.axis), dot(q, self.e), dot(self.flat_normal, p) - self.offset

    def _part(self, z, x, y):
        """Nearest surface part: 0 flat face, 1 curved face, 2 base cap, 3 top cap."""
        rho = np.hypot(x, y)
        d_flat = np.abs(y)
        d_wall = np.abs(rho - self.radius)
        h2 = 0.5 * self.height
        d_base = np.abs(z + h2)
        d_top = np.abs(z - h2)
        return np.argmin(np.stack((d_flat, d_wall, d_base, d_top)), axis=0)

    def normal(self, p: np.ndarray) -> np.ndarray:
        z, x, y = self._coords(p)
        part = self._part(z, x, y)
        rho = np.hypot(x, y)
        safe = np.where(rho > 0.0, rho, 1.0)
        radial = (x / safe) * self.e + (y / safe) * self.flat_normal
        n = np.where(part == 0, self.flat_normal, radial)
        n = np.where(part == 2, -self.axis, n)
        return np.where(part == 3, self.axis, n)

    def refine(self, p: np.ndarray) -> np.ndarray:
        z, x, y = self._coords(p)
        part = self._part(z, x, y)
        r, h2 = self.radius, 0.5 * self.height
        # flat face inside its rectangle: the plane projection p − g f̂ (rounding a few ulps
        # of |p|, as Plane.refine); elsewhere rebuilt from the midpoint frame
        flat_in = (part == 0) & (np.abs(x) <= r) & (np.abs(z) <= h2)
        projected = p - y * self.flat_normal
        y = np.minimum(y, 0.0)  # onto the solid's side of the cut
        rho = np.hypot(x, y)
        safe = np.where(rho > 0.0, rho, 1.0)
        # flat: y = 0, |x| ≤ r; wall: onto the radius; caps: inside the half-disk
        scale = np.where(part == 1, r / safe, np.minimum(1.0, r / safe))
        x_new = np.where(part == 0, np.clip(x, -r, r), scale * x)
        y_new = np.where(part == 0, 0.0, scale * y)
        z_new = np.where(part == 2, -h2, np.where(part == 3, h2, np.clip(z, -h2, h2)))
        rebuilt = self.mid + z_new * self.axis + x_new * self.e + y_new * self.flat_normal
        return np.where(flat_in, projected, rebuilt)

    def contains(self, p: np.ndarray) -> np.ndarray:
        z, x, y = self._coords(p)
        return (np.hypot(x, y) < self.radius) & (np.abs(z) < 0.5 * self.height) & (y < 0.0)

    def bounding_sphere(self) -> BoundingSphere:
        return self._cyl.bounding_sphere()
