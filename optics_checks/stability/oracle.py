"""mpmath oracles for the stability catalogue, computed from the exact inputs.

Every function takes the numbers an implementation received (floats already rounded to
its working precision) and answers in high precision: the nearest ray–shape crossing,
the roots of a polynomial, a unit vector. Nothing here imports an implementation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mpmath
import numpy as np
from mpmath import mp, mpf

from .. import oracle as _optics
from ..oracle import DIGITS  # one working precision for every oracle of the package

__all__ = ["DIGITS"]

Vec = list  # a 3-list of mpf


def vec(a: Sequence[float]) -> Vec:
    """Exact mpf copy of a float 3-vector."""
    return [mpf(float(x)) for x in a]


def vdot(a: Vec, b: Vec):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def vsub(a: Vec, b: Vec) -> Vec:
    return [x - y for x, y in zip(a, b, strict=True)]


def vadd(a: Vec, b: Vec) -> Vec:
    return [x + y for x, y in zip(a, b, strict=True)]


def vmul(s, a: Vec) -> Vec:
    return [s * x for x in a]


def vcross(a: Vec, b: Vec) -> Vec:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def vnorm(a: Vec):
    return mp.sqrt(vdot(a, a))


def vunit(a: Vec) -> Vec:
    return vmul(1 / vnorm(a), a)


def basis(n: Vec) -> tuple[Vec, Vec]:
    """Two unit vectors completing unit ``n`` to an orthonormal frame."""
    a = [mpf(1), mpf(0), mpf(0)] if abs(n[0]) < mpf("0.9") else [mpf(0), mpf(1), mpf(0)]
    e1 = vunit(vsub(a, vmul(vdot(a, n), n)))
    return e1, vcross(n, e1)


def to_float(a: Vec) -> list[float]:
    return [float(x) for x in a]


# --- polynomials -------------------------------------------------------------------------

def poly_from_roots(roots: Sequence) -> list:
    """Coefficients (highest first) of the monic polynomial with these roots (mp)."""
    p = [mpf(1)]
    for r in roots:
        r = mpmath.mpmathify(r)
        q = [mpf(0)] * (len(p) + 1)
        for i, a in enumerate(p):
            q[i] += a
            q[i + 1] -= a * r
        p = q
    return p


def poly_roots(coeffs: Sequence[float]) -> list:
    """All complex roots of the polynomial with these exact float coefficients."""
    c = [mpf(float(x)) for x in coeffs]
    while c and c[0] == 0:
        c = c[1:]
    return list(mpmath.polyroots(c[::-1], maxsteps=3000, extraprec=600, asc=True))


def root_condition(coeffs: Sequence[float], x) -> tuple:
    """``Σ|a_k||x|^k`` and ``|p'(x)|`` at a root ``x`` (relative condition = ratio/|x|)."""
    c = [mpf(float(a)) for a in coeffs]
    n = len(c) - 1
    s = sum(abs(a) * abs(x) ** (n - i) for i, a in enumerate(c))
    dp = sum((n - i) * a * x ** (n - i - 1) for i, a in enumerate(c[:-1]))
    return s, abs(dp)


def root_clusters(coeffs: Sequence[float], u: float, c_mult: float) -> list[dict]:
    """Group the exact roots into clusters a backward error ``c_mult·u`` cannot separate.

    A simple root moves by ``ρ₁ = c·u·Σ|a_k||x|^k / |p'(x)|`` (first-order perturbation
    theory, Wilkinson); ``m`` roots closer than that move together by
    ``ρ_m = (c·u·Σ|a_k||x̄|^k / |p^(m)(x̄)/m!|)^(1/m)`` about their centre ``x̄``.

    Returns
    -------
    list of dict
        ``centre`` (complex mpc/mpf), ``m`` (count), ``radius`` (mpf), ``real`` (bool:
        the centre is within ``radius`` of the real axis), ``exact_real`` (bool: a member
        is a real root of the given coefficients, to the oracle's precision).
    """
    c = [mpf(float(a)) for a in coeffs]
    n = len(c) - 1
    roots = poly_roots(coeffs)
    eps = mpf(c_mult) * mpf(u)
    real_tol = mpf(10) ** (10 - DIGITS)

    def radius(centre, members):
        s = sum(abs(a) * abs(centre) ** (n - i) for i, a in enumerate(c))
        m = len(members)
        rest = [r for r in roots if all(r is not q for q in members)]
        lead = abs(c[0])
        for r in rest:
            lead *= abs(centre - r)
        if lead == 0:
            return mpf("inf")
        return (eps * s / lead) ** (mpf(1) / m)

    # agglomerate, closest pair first, while the pair lies within the merged radius
    clusters = [[r] for r in roots]
    merged = True
    while merged and len(clusters) > 1:
        merged = False
        pairs = sorted(((abs(sum(a) / len(a) - sum(b) / len(b)), i, j)
                        for i, a in enumerate(clusters) for j, b in enumerate(clusters) if i < j),
                       key=lambda x: x[0])
        for dist, i, j in pairs:
            members = clusters[i] + clusters[j]
            centre = sum(members) / len(members)
            reach = max(abs(centre - q) for q in members)
            if any(abs(centre - q) <= reach for q in roots if all(q is not w for w in members)):
                continue  # a root outside the pair lies between them: not a cluster
            if dist <= radius(centre, members):
                clusters[i] = members
                del clusters[j]
                merged = True
                break
    out = []
    for members in clusters:
        centre = sum(members) / len(members)
        rad = radius(centre, members)
        out.append({"centre": centre, "m": len(members), "radius": rad,
                    "real": abs(mpmath.im(centre)) <= rad,
                    "exact_real": any(abs(mpmath.im(q)) <= real_tol * (1 + abs(q))
                                      for q in members)})
    return out


# --- ray–shape crossings ------------------------------------------------------------------

def _quad_roots(a, b_half, c) -> list:
    """Real roots of ``a t² + 2 b_half t + c`` (exact arithmetic; ``a`` may be 0)."""
    if a == 0:
        return [] if b_half == 0 else [-c / (2 * b_half)]
    disc = b_half * b_half - a * c
    if disc < 0:
        return []
    s = mp.sqrt(disc)
    return [(-b_half - s) / a, (-b_half + s) / a]


def _plane_t(o: Vec, d: Vec, point: Vec, n: Vec):
    den = vdot(n, d)
    return None if den == 0 else vdot(n, vsub(point, o)) / den


def crossings(shape: dict, o: Vec, d: Vec) -> list[tuple]:
    """Every parameter ``t`` where ``o + t d`` meets the surface, with the unit normal.

    ``d`` must be unit (mp). Returns ``(t, n)`` pairs (any order, duplicates possible).
    """
    kind = shape["shape"]
    out: list[tuple] = []
    if kind == "sphere":
        c, r = vec(shape["center"]), mpf(float(shape["radius"]))
        oc = vsub(o, c)
        for t in _quad_roots(mpf(1), vdot(oc, d), vdot(oc, oc) - r * r):
            out.append((t, vmul(1 / r, vsub(vadd(o, vmul(t, d)), c))))
    elif kind == "plane":
        n = vunit(vec(shape["normal"]))
        t = _plane_t(o, d, vec(shape.get("point", (0.0, 0.0, 0.0))), n)
        if t is not None:
            out.append((t, n))
    elif kind == "disk":
        c, n, r = vec(shape["center"]), vunit(vec(shape["normal"])), mpf(float(shape["radius"]))
        t = _plane_t(o, d, c, n)
        if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), c)) <= r:
            out.append((t, n))
    elif kind == "rectangle":
        k, e1, e2 = vec(shape["corner"]), vec(shape["edge1"]), vec(shape["edge2"])
        n = vunit(vcross(e1, e2))
        t = _plane_t(o, d, k, n)
        if t is not None:
            rel = vsub(vadd(o, vmul(t, d)), k)
            g11, g12, g22 = vdot(e1, e1), vdot(e1, e2), vdot(e2, e2)
            r1, r2 = vdot(rel, e1), vdot(rel, e2)
            det = g11 * g22 - g12 * g12
            a, b = (r1 * g22 - r2 * g12) / det, (r2 * g11 - r1 * g12) / det
            if 0 <= a <= 1 and 0 <= b <= 1:
                out.append((t, n))
    elif kind == "box":
        c = vec(shape["center"])
        size = shape["size"]
        size = [size] * 3 if isinstance(size, int | float) else size
        h = [mpf(float(x)) / 2 for x in size]
        for i in range(3):
            for sgn in (-1, 1):
                n = [mpf(0)] * 3
                n[i] = mpf(sgn)
                pt = list(c)
                pt[i] = c[i] + sgn * h[i]
                t = _plane_t(o, d, pt, n)
                if t is None:
                    continue
                p = vadd(o, vmul(t, d))
                if all(abs(p[j] - c[j]) <= h[j] for j in range(3) if j != i):
                    out.append((t, n))
    elif kind == "cylinder":
        base, top, r = vec(shape["base"]), vec(shape["top"]), mpf(float(shape["radius"]))
        ax = vsub(top, base)
        hgt = vnorm(ax)
        ax = vmul(1 / hgt, ax)
        ob = vsub(o, base)
        op = vsub(ob, vmul(vdot(ob, ax), ax))
        dp = vsub(d, vmul(vdot(d, ax), ax))
        for t in _quad_roots(vdot(dp, dp), vdot(op, dp), vdot(op, op) - r * r):
            z = vdot(vadd(ob, vmul(t, d)), ax)
            if 0 <= z <= hgt:
                q = vadd(op, vmul(t, dp))
                out.append((t, vmul(1 / r, q)))
        if shape.get("capped", True):
            for pt, n in ((base, vmul(-1, ax)), (top, ax)):
                t = _plane_t(o, d, pt, n)
                if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), pt)) <= r:
                    out.append((t, n))
    elif kind == "cone":
        base, apex, r = vec(shape["base"]), vec(shape["apex"]), mpf(float(shape["radius"]))
        ax = vsub(base, apex)
        hgt = vnorm(ax)
        ax = vmul(1 / hgt, ax)
        k = r / hgt
        oa = vsub(o, apex)
        zo, dz = vdot(oa, ax), vdot(d, ax)
        op, dp = vsub(oa, vmul(zo, ax)), vsub(d, vmul(dz, ax))
        a = vdot(dp, dp) - k * k * dz * dz
        b = vdot(op, dp) - k * k * zo * dz
        cc = vdot(op, op) - k * k * zo * zo
        for t in _quad_roots(a, b, cc):
            z = zo + t * dz
            if 0 <= z <= hgt:
                q = vadd(op, vmul(t, dp))
                rho = vnorm(q)
                radial = vmul(1 / rho, q) if rho > 0 else [mpf(0)] * 3
                n = vunit(vsub(radial, vmul(k, ax))) if rho > 0 else vmul(-1, ax)
                out.append((t, n))
        if shape.get("capped", True):
            t = _plane_t(o, d, base, ax)
            if t is not None and vnorm(vsub(vadd(o, vmul(t, d)), base)) <= r:
                out.append((t, ax))
    elif kind == "torus":
        c, ax = vec(shape["center"]), vunit(vec(shape["axis"]))
        big, small = mpf(float(shape["major_radius"])), mpf(float(shape["minor_radius"]))
        e1, e2 = basis(ax)
        oc = vsub(o, c)
        x = [vdot(oc, e1), vdot(oc, e2), vdot(oc, ax)]
        v = [vdot(d, e1), vdot(d, e2), vdot(d, ax)]
        e = vdot(x, v)
        kk = vdot(x, x) + big * big - small * small
        coeffs = [mpf(1), 4 * e, 4 * e * e + 2 * kk - 4 * big * big * (v[0] ** 2 + v[1] ** 2),
                  4 * e * kk - 8 * big * big * (x[0] * v[0] + x[1] * v[1]),
                  kk * kk - 4 * big * big * (x[0] ** 2 + x[1] ** 2)]
        scale = 1 + vnorm(x)
        for z in mpmath.polyroots(coeffs[::-1], maxsteps=3000, extraprec=600, asc=True):
            if abs(mpmath.im(z)) <= mpf(10) ** (-30) * scale:
                t = mpmath.re(z)
                p = vadd(oc, vmul(t, d))
                planar = vsub(p, vmul(vdot(p, ax), ax))
                core = vmul(big / vnorm(planar), planar)
                out.append((t, vunit(vsub(p, core))))
    else:
        raise ValueError(f"no oracle for shape {kind!r}")
    return out


def nearest(shapes: Sequence[dict], o: Sequence[float] | Vec, d: Sequence[float] | Vec,
            t_min=0) -> tuple[float, float]:
    """Nearest crossing ``t > t_min`` over ``shapes`` and ``|cos|`` there (``inf``, 1 if none).

    ``o`` may be an exact mp point (a surface point); ``d`` is normalised in high precision.
    """
    with mp.workdps(DIGITS):
        o = [x if isinstance(x, mpf) else mpf(float(x)) for x in o]
        dv = vunit(vec(d))
        best, cos = mpf("inf"), mpf(1)
        for s in shapes:
            for t, n in crossings(s, o, dv):
                if t_min < t < best:
                    best, cos = t, abs(vdot(n, dv))
        return float(best), float(cos)


def unit(v: Sequence[float]) -> list[float]:
    """``v/|v|`` of an exact float vector, rounded to float64."""
    with mp.workdps(DIGITS):
        return to_float(vunit(vec(v)))


def refract(d: Sequence[float], n: Sequence[float], eta: float) -> dict[str, float | list]:
    """Exact refraction (normals face-forwarded to the incident side first).

    Returns ``t`` (unit transmitted direction, the mirror one under TIR), ``cos_t``,
    ``k = 1 − η² sin²θi`` and ``cos_i``; :func:`optics_checks.oracle.refract_exact`.
    """
    d, n = np.asarray(d, dtype=np.float64)[None], np.asarray(n, dtype=np.float64)[None]
    e = np.array([float(eta)])
    t, ct, k, c = _optics.refract_exact(d, n, e)
    if c[0] < 0:  # the exact sign of d·n decides the face-forwarding
        t, ct, k, c = _optics.refract_exact(d, -n, e)
    return {"t": t[0].tolist(), "cos_t": float(ct[0]), "k": float(k[0]), "cos_i": float(c[0])}


def fresnel(cos_i: float, eta: float) -> float:
    """Exact unpolarised reflectance (:func:`optics_checks.oracle.fresnel_exact`)."""
    return float(_optics.fresnel_exact(np.array([float(cos_i)]), np.array([float(eta)]))[0][0])


def is_finite(x: float) -> bool:
    return math.isfinite(x)
