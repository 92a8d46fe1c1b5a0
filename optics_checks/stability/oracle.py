"""mpmath oracles for the stability catalogue, computed from the exact inputs.

Every function takes the numbers an implementation received (floats already rounded to
its working precision) and answers in high precision: the roots of a polynomial, a unit
vector, a refraction. Ray–shape crossings are in :mod:`optics_checks.shapes` (one module
per shape); both use :mod:`optics_checks.exact`. Nothing here imports an implementation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mpmath
import numpy as np
from mpmath import mp, mpf

from .. import oracle as _optics

# One working precision for every oracle of the package (optics_checks.oracle.DIGITS) and
# exact 3-vectors, shared with the shape oracles (optics_checks.shapes)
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

__all__ = ["DIGITS"]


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
