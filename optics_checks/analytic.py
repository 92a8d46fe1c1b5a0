"""Closed-form (and semi-analytic) irradiance references for area lights.

Two emitter models appear here and they must not be confused:

1. **Lambertian emitters** of radiance ``L`` (the textbook area light). The irradiance
   at a point of a plane with unit normal ``n`` is ``E = ∫ L max(0, n·ω) dω`` over the
   solid angle the emitter subtends: :func:`sphere_lambertian`, :func:`disk_coaxial`,
   :func:`rectangle_corner` and :func:`polygon_lambert`.
2. **The chapter's multi-point lights** (docs/chapter-formulas.md §10): N point lights, each of full
   colour, averaged, ``E_N = (1/N) Σ A(d_i) max(0, n·L̂_i) V_i`` with
   ``A(d) = 1/(C_const + C_lin d + C_quad d²)`` (§6). There is no 1/d² unless the
   attenuation puts one in, no emitter cosine, and a sphere light's far-side points shine
   too. Its N → ∞ limit is the *area average* of point-light irradiance over the
   emitter: :func:`shell_irradiance` (sphere: uniform spherical shell of point sources)
   and :func:`window_irradiance` (rectangle). These are the references the estimator
   of :mod:`reference_tracer.lights.area` converges to (``random``, ``stratified``,
   ``fibonacci``); ``seed-naive`` and ``grid`` converge to something else.

Which reference is closed form and which is computed is stated per function:
"closed form" means an elementary expression; "semi-analytic" means the integral
was reduced analytically to one dimension and finished with ``scipy.integrate.quad``;
"quadrature" means ``scipy.integrate.dblquad`` on the 2-D integrand.

Visibility: :class:`HalfPlaneOccluder` is an opaque half-plane ``{z = height, x < edge}``
(infinite in y). A light point q above it is visible from a receiver p below it iff
``m·(q − p) ≥ 0`` for the normal ``m`` of the plane through p and the edge line, so the
shadow-edge integrands keep closed or semi-analytic references.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "HalfPlaneOccluder",
    "attenuation",
    "disk_coaxial",
    "grid_limit",
    "polygon_lambert",
    "rectangle_corner",
    "shell_irradiance",
    "shell_irradiance_closed",
    "sphere_lambertian",
    "window_irradiance",
    "window_irradiance_closed",
]

NO_ATTENUATION = (1.0, 0.0, 0.0)


def attenuation(coeffs, d):
    """``A(d) = 1/(C_const + C_lin·d + C_quad·d²)`` (docs/chapter-formulas.md §6).

    Parameters
    ----------
    coeffs : tuple of float
        ``(C_const, C_lin, C_quad)``.
    d : float or ndarray
        Distances.

    Returns
    -------
    float or ndarray
        The attenuation factor.
    """
    c, lin, q = (float(x) for x in coeffs)
    return 1.0 / (c + lin * np.asarray(d) + q * np.asarray(d) ** 2)


# Lambertian emitters ---------------------------------------------------------------------
def sphere_lambertian(radiance, radius, distance, cos_beta):
    """Irradiance from a Lambertian sphere of radiance ``L``, horizon clipping included.

    With ``sin α = R/D`` and ``β`` the angle between the normal and the direction to the
    centre (docs/verification-methods.md §6; Snyder 1996, *Area light sources for real-time
    graphics*; Lagarde & de Rousiers 2014, *Moving Frostbite to PBR*, eq. 15):

    * wholly above the horizon (``cos²β > sin²α``, ``cos β > 0``):
      ``E = π L sin²α cos β``;
    * straddling the horizon: with ``x = √(1/sin²α − 1)`` and ``y = −x cot β``,
      ``E/L = (cos β acos y − x sin β √(1 − y²)) sin²α + atan(sin β √(1 − y²)/x)``;
    * wholly below: 0.

    Parameters
    ----------
    radiance : float
        Emitted radiance ``L``.
    radius, distance : float
        Sphere radius ``R`` and centre distance ``D > R``.
    cos_beta : float
        Cosine of the angle between the receiver normal and the direction to the centre.

    Returns
    -------
    float
        The irradiance ``E``.
    """
    if not distance > radius > 0.0:
        raise ValueError("need distance > radius > 0")
    s2 = (radius / distance) ** 2
    cb = float(np.clip(cos_beta, -1.0, 1.0))
    if cb * cb > s2:
        return math.pi * radiance * s2 * max(cb, 0.0)  # wholly above (E = π L sin²α cos β) or below
    sb = math.sqrt(max(0.0, 1.0 - cb * cb))
    x = math.sqrt(1.0 / s2 - 1.0)
    y = -x * cb / sb
    sy = sb * math.sqrt(max(0.0, 1.0 - y * y))
    e = (cb * math.acos(y) - x * sy) * s2 + math.atan(sy / x)  # Snyder 1996 / Lagarde 2014 eq. 15
    return radiance * max(e, 0.0)


def disk_coaxial(radiance, radius, height):
    """Irradiance on the axis of a Lambertian disk facing the point: ``E = π L R²/(R² + h²)``.

    Source: Howell's catalogue of configuration factors, case B-13
    (docs/verification-methods.md §6).

    Parameters
    ----------
    radiance, radius, height : float
        ``L``, disk radius ``R`` and distance ``h`` from the point to the disk centre.

    Returns
    -------
    float
        The irradiance.
    """
    return math.pi * radiance * radius ** 2 / (radius ** 2 + height ** 2)


def rectangle_corner(radiance, a, b, height):
    """Irradiance below a corner of a parallel Lambertian ``a × b`` rectangle at height ``h``.

    ``E = π L F`` with ``A = a/h``, ``B = b/h`` and
    ``F = (1/2π)[A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))]``
    (Howell's catalogue, case B-3; docs/verification-methods.md §6).

    Parameters
    ----------
    radiance, a, b, height : float
        ``L``, rectangle sides and height above the receiving plane.

    Returns
    -------
    float
        The irradiance.
    """
    A, B = a / height, b / height
    sa, sb = math.sqrt(1.0 + A * A), math.sqrt(1.0 + B * B)
    f = (A / sa * math.atan(B / sa) + B / sb * math.atan(A / sb)) / (2.0 * math.pi)
    return math.pi * radiance * f


def _clip_polygon(vertices: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Sutherland–Hodgman clip of a polygon (K, 3) to the half-space ``n·(x − p) ≥ 0``."""
    out = []
    k = len(vertices)
    for i in range(k):
        a, b = vertices[i], vertices[(i + 1) % k]
        da, db = float(normal @ (a - point)), float(normal @ (b - point))
        if da >= 0.0:
            out.append(a)
        if (da >= 0.0) != (db >= 0.0):
            out.append(a + (b - a) * (da / (da - db)))
    return np.array(out).reshape(-1, 3)


def polygon_lambert(radiance, vertices, point, normal):
    """Irradiance from a planar Lambertian polygon: Lambert's formula ``E = (L/2)|Σ Θᵢ n·Γᵢ|``.

    ``uᵢ`` are the unit vectors from the point to the vertices, ``Θᵢ = acos(uᵢ·uᵢ₊₁)``
    and ``Γᵢ = unit(uᵢ × uᵢ₊₁)`` (Lambert 1760; Arvo 1995, *Applications of irradiance
    tensors*, eq. 4; docs/verification-methods.md §6). The polygon is first clipped to the
    receiver's upper half-space, so a polygon cut by the horizon is handled.

    Parameters
    ----------
    radiance : float
        ``L``.
    vertices : array_like, shape (K, 3)
        The polygon's vertices in order (either orientation).
    point, normal : array_like, shape (3,)
        The receiving point and its unit normal.

    Returns
    -------
    float
        The irradiance.
    """
    p = np.asarray(point, dtype=np.float64)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    v = _clip_polygon(np.asarray(vertices, dtype=np.float64), p, n)
    if len(v) < 3:
        return 0.0
    u = v - p
    u = u / np.linalg.norm(u, axis=1)[:, None]
    u2 = np.roll(u, -1, axis=0)
    theta = np.arccos(np.clip(np.einsum("ij,ij->i", u, u2), -1.0, 1.0))
    cross = np.cross(u, u2)
    cn = np.linalg.norm(cross, axis=1)
    gamma = np.divide(cross, cn[:, None], out=np.zeros_like(cross), where=cn[:, None] > 0)
    return 0.5 * radiance * abs(float(np.sum(theta * (gamma @ n))))  # Lambert's formula


# Visibility -------------------------------------------------------------------------------
@dataclass(frozen=True)
class HalfPlaneOccluder:
    """An opaque half-plane ``{z = height, x < edge}``, infinite in y.

    Used for the shadow-edge integrand: the receivers lie below it and the light above.
    """

    height: float = 5.0
    edge: float = 0.0

    def plane_normal(self, p) -> np.ndarray:
        """``m`` (3,) with q visible from p iff ``m·(q − p) ≥ 0`` (for ``q_z > height > p_z``).

        The crossing of segment p→q with ``z = height`` is at
        ``x = p_x + (height − p_z)(q_x − p_x)/(q_z − p_z)``; it is visible iff that is
        ``≥ edge``; multiplying by ``q_z − p_z > 0`` gives the linear form.
        """
        p = np.asarray(p, dtype=np.float64).reshape(3)
        return np.array([self.height - p[2], 0.0, -(self.edge - p[0])])

    def visible(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Visibility (0/1) of points ``q`` (3, M) from receivers ``p`` (3, M), elementwise."""
        p = np.asarray(p, dtype=np.float64)
        q = np.asarray(q, dtype=np.float64)
        dz = q[2] - p[2]
        crosses = (p[2] - self.height) * (q[2] - self.height) < 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            x = p[0] + (self.height - p[2]) * (q[0] - p[0]) / np.where(dz != 0, dz, 1.0)
        return np.where(crosses & (x < self.edge), 0.0, 1.0)


# The chapter's sphere light: a uniform shell of point sources ---------------------------------
def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(a, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(a, e1)


def _arc_integral(lin: tuple[float, float, float], conds: list[tuple[float, float, float]]):
    """``∫ (a + b cos φ + c sin φ) dφ`` over the φ ∈ [0, 2π) where every condition ≥ 0.

    Each condition is ``α + β cos φ + γ sin φ ≥ 0``; its boundary points are
    ``ψ ± acos(−α/r)``, ``r = hypot(β, γ)``, ``ψ = atan2(γ, β)``. Between consecutive
    boundary points membership is constant, and the integrand has the antiderivative
    ``aφ + b sin φ − c cos φ``.
    """
    cuts = [0.0, 2.0 * math.pi]
    for al, be, ga in conds:
        r = math.hypot(be, ga)
        if r > 0.0 and abs(al) < r:
            psi = math.atan2(ga, be)
            w = math.acos(-al / r)
            cuts += [(psi + w) % (2.0 * math.pi), (psi - w) % (2.0 * math.pi)]
    cuts.sort()
    a, b, c = lin
    total = 0.0
    for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
        if hi - lo <= 0.0:
            continue
        mid = 0.5 * (lo + hi)
        if all(al + be * math.cos(mid) + ga * math.sin(mid) >= 0.0 for al, be, ga in conds):
            total += a * (hi - lo) + b * (math.sin(hi) - math.sin(lo)) - c * (math.cos(hi)
                                                                              - math.cos(lo))
    return total


def _kinks(forms: list[tuple[np.ndarray, float, float]], radius: float) -> list[float]:
    """z in (−1, 1) where a condition ``α0 + α1 z ± R√(1−z²)k⊥`` starts cutting the circle."""
    out = []
    for (a0, a1), kperp in forms:
        qa = a1 * a1 + (radius * kperp) ** 2
        qb = 2.0 * a0 * a1
        qc = a0 * a0 - (radius * kperp) ** 2
        disc = qb * qb - 4.0 * qa * qc
        if qa > 0.0 and disc >= 0.0:
            for s in (-1.0, 1.0):
                z = (-qb + s * math.sqrt(disc)) / (2.0 * qa)
                if -1.0 < z < 1.0:
                    out.append(z)
    return sorted(out)


def shell_irradiance_closed(radius, distance, cos_beta, coeffs=NO_ATTENUATION):
    """The chapter's sphere light limit in closed form, sphere wholly above the horizon.

    ``E = (1/4π) ∫∫ A(ρ) n·(q − p)/ρ dΩ`` over the whole sphere (both sides shine), with
    ``ρ² = D² + R² + 2DRz``. When every point is above the horizon (``D cos β ≥ R``) the
    φ integral gives ``2π cos β (D + Rz)`` and, with ``u = ρ``,
    ``E = cos β/(4D²R) ∫_{D−R}^{D+R} (u² + D² − R²) A(u) du``; for ``C_lin = 0`` this is
    ``cos β/(4D²R)[u/q + (D² − R² − c/q)·atan(u√(q/c))/√(cq)]`` (derived here), and with
    no attenuation ``E = cos β (1 − R²/(3D²))/c``.

    Parameters
    ----------
    radius, distance : float
        ``R`` and the centre distance ``D``.
    cos_beta : float
        Cosine between the receiver normal and the direction to the centre;
        ``D cos β ≥ R`` is required.
    coeffs : tuple of float
        ``(C_const, C_lin, C_quad)`` with ``C_lin = 0``.

    Returns
    -------
    float
        The limit irradiance per unit light colour.
    """
    c, lin, q = (float(x) for x in coeffs)
    R, D = float(radius), float(distance)
    if lin != 0.0:
        raise ValueError("closed form needs C_lin = 0; use shell_irradiance")
    if distance * cos_beta < radius * (1.0 - 1e-12):
        raise ValueError("the sphere is cut by the horizon; use shell_irradiance")
    if q == 0.0:
        return cos_beta * (1.0 - R * R / (3.0 * D * D)) / c  # E = cos β (1 − R²/3D²)/c

    def prim(u):
        return u / q + (D * D - R * R - c / q) * math.atan(u * math.sqrt(q / c)) / math.sqrt(c * q)

    return cos_beta / (4.0 * D * D * R) * (prim(D + R) - prim(D - R))


def shell_irradiance(centre, radius, point, normal, coeffs=NO_ATTENUATION, occluder=None,
                     *, epsabs=1e-13, epsrel=1e-11):
    """Semi-analytic limit of the chapter's sphere light: a uniform shell of point sources.

    ``E = (1/4π) ∫_{−1}^{1} A(ρ(z))/ρ(z) ∫_{S(z)} (n·(q − p)) dφ dz`` in the frame whose
    axis points from p to the centre (q = c + R s, s = (√(1−z²) cos φ, √(1−z²) sin φ, z),
    ``ρ² = D² + R² + 2DRz``). The inner integral over the arcs ``S(z)`` where
    ``n·(q − p) ≥ 0`` (horizon) and the occluder's ``m·(q − p) ≥ 0`` (visibility) is done
    in closed form; the outer with ``scipy.integrate.quad`` (break points at the z where
    a condition starts cutting the circle). Semi-analytic, accurate to ~1e-12.

    Parameters
    ----------
    centre : array_like, shape (3,)
        Sphere centre.
    radius : float
        Sphere radius.
    point, normal : array_like, shape (3,)
        Receiver and its unit normal.
    coeffs : tuple of float
        Attenuation ``(C_const, C_lin, C_quad)``.
    occluder : HalfPlaneOccluder, optional
        The light must lie above it and the point below.

    Returns
    -------
    float
        The limit irradiance per unit light colour (no kd, no colour).
    """
    c0 = np.asarray(centre, dtype=np.float64)
    p = np.asarray(point, dtype=np.float64)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    R = float(radius)
    v = c0 - p
    D = float(np.linalg.norm(v))
    if not D > R:
        raise ValueError("the point must be outside the sphere")
    axis = v / D
    e1, e2 = _frame(axis)
    ks = [n]
    if occluder is not None:
        if not (c0[2] - R > occluder.height > p[2]):
            raise ValueError("the occluder must lie between the point and the light")
        ks.append(occluder.plane_normal(p))

    # k·(q − p) = k·v + R z (k·axis) + R√(1−z²)(cos φ k·e1 + sin φ k·e2)
    comps = [(float(k @ v), float(k @ axis), float(k @ e1), float(k @ e2)) for k in ks]
    kink_forms = [((kv, R * ka), math.hypot(k1, k2)) for kv, ka, k1, k2 in comps]
    points = _kinks(kink_forms, R)

    def inner(z):
        s = math.sqrt(max(0.0, 1.0 - z * z))
        forms = [(kv + R * z * ka, R * s * k1, R * s * k2) for kv, ka, k1, k2 in comps]
        rho = math.sqrt(D * D + R * R + 2.0 * D * R * z)
        return float(attenuation(coeffs, rho)) / rho * _arc_integral(forms[0], forms)

    from scipy import integrate
    val, _ = integrate.quad(inner, -1.0, 1.0, points=points or None, limit=400,
                            epsabs=epsabs, epsrel=epsrel)
    return val / (4.0 * math.pi)


# The chapter's window light: area average of point-light irradiance ------------------------
def _corner(x, y, h):
    """``G = x ln(y + r) + y ln(x + r) − h atan(xy/(hr))``, so ``∂²G/∂x∂y = 1/r``."""
    r = math.sqrt(x * x + y * y + h * h)
    return x * math.log(y + r) + y * math.log(x + r) - h * math.atan2(x * y, h * r)


def window_irradiance_closed(x_range, y_range, height, area, c_const=1.0):
    """Closed-form window-light limit for a parallel rectangle and no attenuation.

    The receiver is at the origin with normal +z, the light points cover the rectangle
    ``x_range × y_range`` at height ``h`` (relative to the receiver), and the limit is
    ``E = (1/area) ∫∫ h/√(x² + y² + h²) dx dy / C_const`` (no emitter cosine: the
    chapter's point lights, docs/chapter-formulas.md §10) with the antiderivative
    ``G = x ln(y + r) + y ln(x + r) − h atan(xy/(hr))`` (Gradshteyn & Ryzhik 2.264 applied
    twice; checked against dblquad in the tests).

    Parameters
    ----------
    x_range, y_range : tuple of float
        The (possibly partly occluded) rectangle, ``(lo, hi)`` each; an empty range gives 0.
    height : float
        ``h > 0``.
    area : float
        The full light's area (the average is over the whole light, occluded part included).
    c_const : float
        ``C_const``.

    Returns
    -------
    float
        The limit irradiance per unit light colour.
    """
    (x1, x2), (y1, y2) = x_range, y_range
    if x2 <= x1 or y2 <= y1:
        return 0.0
    h = float(height)
    g = _corner(x2, y2, h) - _corner(x1, y2, h) - _corner(x2, y1, h) + _corner(x1, y1, h)
    return h * g / area / c_const


def window_irradiance(centre, axis1, axis2, point, normal, coeffs=NO_ATTENUATION,
                      occluder=None, *, epsabs=1e-13, epsrel=1e-11):
    """Limit of the chapter's window light (docs/chapter-formulas.md §10) by 2-D quadrature.

    ``E = ∫₀¹∫₀¹ A(d) max(0, n·(q − p))/d · V dudv`` with
    ``q = c + (u − ½) A₁ + (v − ½) A₂`` and ``d = |q − p|``: the area average of point-light
    irradiance, **no emitter cosine** (so not Lambert's polygon formula, which is for a
    Lambertian emitter). Both the horizon and the occluder condition are linear in
    ``(u, v)``, so for each u the v-range is an interval and ``scipy.integrate.dblquad``
    integrates a smooth function. Use :func:`window_irradiance_closed` for the
    no-attenuation parallel case (the tests check they agree).

    Parameters
    ----------
    centre, axis1, axis2 : array_like, shape (3,)
        The rectangle's centre and full edge vectors.
    point, normal : array_like, shape (3,)
        Receiver and unit normal.
    coeffs : tuple of float
        Attenuation.
    occluder : HalfPlaneOccluder, optional
        Visibility.

    Returns
    -------
    float
        The limit irradiance per unit light colour.
    """
    c0 = np.asarray(centre, dtype=np.float64)
    a1 = np.asarray(axis1, dtype=np.float64)
    a2 = np.asarray(axis2, dtype=np.float64)
    p = np.asarray(point, dtype=np.float64)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    base = c0 - 0.5 * a1 - 0.5 * a2 - p
    ks = [n] + ([occluder.plane_normal(p)] if occluder is not None else [])
    forms = [(float(k @ base), float(k @ a1), float(k @ a2)) for k in ks]

    def vrange(u):
        lo, hi = 0.0, 1.0
        for f0, fu, fv in forms:
            rest = f0 + fu * u  # rest + fv v >= 0
            if fv > 0:
                lo = max(lo, -rest / fv)
            elif fv < 0:
                hi = min(hi, -rest / fv)
            elif rest < 0:
                return 0.0, 0.0
        return lo, max(lo, hi)

    def f(v, u):
        w = base + u * a1 + v * a2
        d = math.sqrt(float(w @ w))
        return float(attenuation(coeffs, d)) * max(0.0, float(n @ w)) / d

    # break u where an interval bound starts to bind
    cuts = {0.0, 1.0}
    for f0, fu, fv in forms:
        for v in (0.0, 1.0):
            if fu != 0.0:
                u = -(f0 + fv * v) / fu
                if 0.0 < u < 1.0:
                    cuts.add(u)
    cuts = sorted(cuts)
    total = 0.0
    from scipy import integrate  # here, not at the top: scipy costs every process ~1 s to import
    for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
        val, _ = integrate.dblquad(f, lo, hi, lambda u: vrange(u)[0], lambda u: vrange(u)[1],
                                   epsabs=epsabs, epsrel=epsrel)
        total += val
    return total


def grid_limit(centre, axis1, axis2, point, normal, coeffs=NO_ATTENUATION, occluder=None):
    """Limit of POV-Ray's area-light rule (``grid`` strategy) as the grid is refined.

    POV-Ray shades from the light's centre and multiplies by the (asymptotically
    uniform) visible fraction of the rectangle (docs/povray-semantics.md §4):
    ``E_grid = A(d_c) max(0, n·ŵ_c) · |visible area|/|area|``. It differs from
    :func:`window_irradiance` (the chapter's average) by a bias that does not vanish.

    Parameters
    ----------
    centre, axis1, axis2, point, normal : array_like, shape (3,)
        As :func:`window_irradiance`.
    coeffs : tuple of float
        Attenuation.
    occluder : HalfPlaneOccluder, optional
        Visibility.

    Returns
    -------
    float
        The limit per unit light colour.
    """
    c0 = np.asarray(centre, dtype=np.float64)
    p = np.asarray(point, dtype=np.float64)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    w = c0 - p
    d = float(np.linalg.norm(w))
    shade = float(attenuation(coeffs, d)) * max(0.0, float(n @ w) / d)
    if occluder is None:
        return shade
    a1 = np.asarray(axis1, dtype=np.float64)
    a2 = np.asarray(axis2, dtype=np.float64)
    m = occluder.plane_normal(p)
    base = c0 - 0.5 * a1 - 0.5 * a2 - p
    f0, fu, fv = float(m @ base), float(m @ a1), float(m @ a2)

    def frac(u):
        if fv == 0.0:
            return 1.0 if f0 + fu * u >= 0 else 0.0
        t = -(f0 + fu * u) / fv
        return float(np.clip(1.0 - t, 0.0, 1.0) if fv > 0 else np.clip(t, 0.0, 1.0))

    from scipy import integrate
    vis, _ = integrate.quad(frac, 0.0, 1.0, limit=200)
    return shade * vis
