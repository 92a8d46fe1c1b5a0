"""mpmath oracles (50 digits) for the stability catalogue, computed from the exact inputs.

Every function takes the numbers an implementation received (floats already rounded to
its working precision) and answers in high precision: the roots of a polynomial, a unit
vector, a refraction. Ray–shape crossings are in :mod:`optics_checks.shapes` (one module
per shape); both use :mod:`optics_checks.exact`. Nothing here imports an implementation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mpmath
from mpmath import mp, mpf

# Working precision (DIGITS) and exact 3-vectors, shared with the shape oracles
from ..exact import (  # noqa: F401  (re-exported: O.vec, O.DIGITS, ...)
    DIGITS,
    Vec,
    basis,
    to_float,
    vadd,
    vcross,
    vdot,
    vec,
    vmul,
    vnorm,
    vsub,
    vunit,
)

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
        the centre is within ``radius`` of the real axis).
    """
    c = [mpf(float(a)) for a in coeffs]
    n = len(c) - 1
    roots = poly_roots(coeffs)
    eps = mpf(c_mult) * mpf(u)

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
                    "real": abs(mpmath.im(centre)) <= rad})
    return out


def unit(v: Sequence[float]) -> list[float]:
    """``v/|v|`` of an exact float vector, rounded to float64."""
    with mp.workdps(DIGITS):
        return to_float(vunit(vec(v)))


def refract(d: Sequence[float], n: Sequence[float], eta: float) -> dict[str, float | list]:
    """Exact refraction (normals face-forwarded to the incident side first).

    Returns ``t`` (unit transmitted direction, the mirror one under TIR), ``cos_t``,
    ``k = 1 − η² sin²θi`` and ``cos_i``.
    """
    with mp.workdps(DIGITS):
        dv, nv, e = vunit(vec(d)), vunit(vec(n)), mpf(float(eta))
        c = -vdot(dv, nv)
        if c < 0:
            nv, c = vmul(-1, nv), -c
        k = 1 - e * e * (1 - c * c)
        if k < 0:
            t, ct = vadd(dv, vmul(2 * c, nv)), mpf(0)
        else:
            ct = mp.sqrt(k)
            t = vadd(vmul(e, dv), vmul(e * c - ct, nv))
        return {"t": to_float(t), "cos_t": float(ct), "k": float(k), "cos_i": float(c)}


def fresnel(cos_i: float, eta: float) -> float:
    """Exact unpolarised reflectance (Hecht §4.6.2); 1 under TIR and at ``cos_i = 0``."""
    with mp.workdps(DIGITS):
        c, e = mpf(float(cos_i)), mpf(float(eta))
        if e == 1:
            return 0.0
        k = 1 - e * e * (1 - c * c)
        if k < 0 or c == 0:
            return 1.0
        ct = mp.sqrt(k)
        rs = (e * c - ct) / (e * c + ct)
        rp = (c - e * ct) / (c + e * ct)
        return float((rs * rs + rp * rp) / 2)


def is_finite(x: float) -> bool:
    return math.isfinite(x)
