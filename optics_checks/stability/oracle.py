"""mpmath oracles for the stability catalogue, computed from the exact inputs.

Every function takes the numbers an implementation received (floats already rounded to
its working precision) and answers in high precision: the roots of a polynomial, a unit
vector, a refraction. Ray–shape crossings are in :mod:`optics_checks.shapes` (one module
per shape); both use :mod:`optics_checks.exact`. Nothing here imports an implementation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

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

__all__ = ["DIGITS", "OracleError"]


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


class OracleError(RuntimeError):
    """The oracle could not certify its answer (raised, never a silently wrong cluster)."""


#: Bits polyroots carries beyond the answer's precision on an ordinary row (its original
#: rule: 50 digits + 600 bits, kept so that the stored clusters stay bit-identical).
EXTRA_BITS = 600
#: Digits each returned root is certified to (relative): the answer's digits (mp.dps at
#: the call; DIGITS in every check) less the rounding of the returned roots themselves.
CERT_MARGIN = 5
CERT_DIGITS = DIGITS - CERT_MARGIN
#: Root magnitudes (log2, as bounded from the coefficients) the ordinary rule serves:
#: polyroots stops on an absolute change of 10^-DIGITS, so a root much below that is
#: never resolved, and one above ~2^560 never converges within 50 digits + 600 bits.
_ORDINARY_LOG2 = (-66.0, 560.0)
#: Doublings of the wide rule's precision tried before the oracle gives up.
_RETRIES = 4


def _log2_bounds(c: Sequence[float]) -> tuple[float, float]:
    """log2 of bounds ``lo ≤ |x| ≤ hi`` on every root of ``c`` (highest first, nonzero
    leading and constant terms): Fujiwara's bound on ``p`` and on its reciprocal."""
    lg = [math.log2(abs(a)) if a else None for a in c]
    n = len(c) - 1
    hi = max((lg[k] - lg[0]) / k for k in range(1, n + 1) if lg[k] is not None)
    lo = min((lg[n] - lg[n - k]) / k for k in range(1, n + 1) if lg[n - k] is not None)
    return lo - 1.0, hi + 1.0


def _fraction(x) -> Fraction:
    sign, man, exp, _ = mpf(x)._mpf_  # (man_exp drops the sign)
    return (-1) ** sign * Fraction(man) * Fraction(2) ** exp if man else Fraction(0)


def _exact_multiple(c: list, x, k: int) -> bool:
    """True when ``x`` is exactly a root of multiplicity ≥ ``k`` (rational arithmetic)."""
    re, im = _fraction(mpmath.re(x)), _fraction(mpmath.im(x))
    q = [(_fraction(a), Fraction(0)) for a in c]
    for _ in range(k):  # synthetic division by (z − x): the remainder is p^(j)(x)/j!
        out, acc = [], (Fraction(0), Fraction(0))
        for a in q:
            acc = (acc[0] * re - acc[1] * im + a[0], acc[0] * im + acc[1] * re + a[1])
            out.append(acc)
        if out[-1] != (0, 0):
            return False
        q = out[:-1]
    return True


def _certified(c: list, roots: list, prec: int) -> bool:
    """True when every root is within a relative ``10^-(mp.dps − CERT_MARGIN)`` (at DIGITS:
    ``10^-CERT_DIGITS``) of a distinct exact root.

    Inclusion disks from the Weierstrass corrections ``W_i = p(x_i)/(a_0 ∏_{j≠i}(x_i − x_j))``
    (evaluated with ``prec`` bits): the ``n`` disks ``|z − x_i| ≤ n|W_i|`` hold every root,
    and a connected component of ``k`` disks holds exactly ``k`` of them (Braess & Hadeler
    1973; Carstensen 1991). Each component must be small against its centre's magnitude.
    ``k`` equal approximations (an exact multiple root the iteration met exactly) count as a
    disk of radius 0 when ``x`` is, in rational arithmetic, a root of multiplicity ``k``:
    the others are then certified as roots of ``p/(z − x)^k``, whose corrections they are.
    """
    n = len(roots)
    if n == 0:
        return True
    tol = mpf(10) ** (CERT_MARGIN - mp.dps)
    with mp.workprec(prec):
        rad = []
        for i, x in enumerate(roots):
            same = sum(y == x for y in roots)
            if same > 1:
                if not _exact_multiple(c, x, same):
                    return False
                rad.append(mpf(0))
                continue
            den = c[0]
            for j, y in enumerate(roots):
                if j != i:
                    den *= x - y
            rad.append(n * abs(mpmath.polyval(c[::-1], x, asc=True) / den))
        comp = list(range(n))  # union-find over overlapping disks

        def find(i: int) -> int:
            while comp[i] != i:
                i = comp[i]
            return i

        for i in range(n):
            for j in range(i + 1, n):
                if abs(roots[i] - roots[j]) <= rad[i] + rad[j]:
                    comp[find(i)] = find(j)
        for g in {find(i) for i in range(n)}:
            members = [i for i in range(n) if find(i) == g]
            centre = sum(roots[i] for i in members) / len(members)
            extent = max(abs(roots[i] - centre) + rad[i] for i in members)
            if not extent <= tol * abs(centre):
                return False
    return True


def _wide_roots(c: list, lo: float, hi: float, boost: int) -> list:
    """Roots (nonzero constant term) by the wide rule: the variable scaled by a power of
    two to centre the roots' magnitudes on 1, the precision grown by their span."""
    k = round((lo + hi) / 2)
    half = (hi - lo) / 2 + 1
    n = len(c) - 1
    scaled = [mpmath.ldexp(a, k * (n - i)) for i, a in enumerate(c)]  # p(2^k s), exact
    answer = mp.prec
    bits = (answer + math.ceil(half) + 16) * boost
    extra = (EXTRA_BITS + math.ceil(half)) * boost
    for _ in range(_RETRIES):
        with mp.workprec(bits):
            got = mpmath.polyroots(scaled[::-1], maxsteps=3000 * boost, extraprec=extra,
                                   asc=True)
            roots = [mpmath.ldexp(r, k) if not isinstance(r, mpmath.mpc) else
                     mpmath.mpc(mpmath.ldexp(r.real, k), mpmath.ldexp(r.imag, k))
                     for r in got]
        with mp.workprec(answer):
            roots = [+r for r in roots]
            ok = _certified(c, roots, bits + extra)
        if ok:
            return roots
        bits, extra = 2 * bits, 2 * extra
    raise OracleError(f"polynomial roots not certified at {bits // 2} + {extra // 2} bits")


def _poly_roots(coeffs: Sequence[float], boost: int = 1) -> tuple[list, bool]:
    """The roots and whether they needed the wide rule (see :func:`poly_roots`)."""
    c = [mpf(float(x)) for x in coeffs]
    while c and c[0] == 0:
        c = c[1:]
    zeros = 0
    while len(c) > 1 and c[-1] == 0:
        c, zeros = c[:-1], zeros + 1
    if len(c) == 1:
        return [mpf(0)] * zeros, False
    lo, hi = _log2_bounds([float(a) for a in c])
    if boost == 1 and _ORDINARY_LOG2[0] <= lo and hi <= _ORDINARY_LOG2[1]:
        # the original call, on the undeflated polynomial (bit-identical answers)
        full = c + [mpf(0)] * zeros
        try:
            roots = list(mpmath.polyroots(full[::-1], maxsteps=3000, extraprec=EXTRA_BITS,
                                          asc=True))
        except mpmath.libmp.NoConvergence:
            roots = None
        if roots is not None:
            rest = [r for r in roots if r != 0]
            if len(roots) - len(rest) == zeros and _certified(c, rest,
                                                                 mp.prec + EXTRA_BITS):
                return roots, False
    return [mpf(0)] * zeros + _wide_roots(c, lo, hi, boost), True


def poly_roots(coeffs: Sequence[float]) -> list:
    """All complex roots of the polynomial with these exact float coefficients, each to
    a relative ``10^-CERT_DIGITS`` at DIGITS (``10^-(mp.dps − CERT_MARGIN)`` in general;
    certified by inclusion disks, or :class:`OracleError`).

    An ordinary row (root magnitudes within ``2^_ORDINARY_LOG2`` by the coefficients'
    bounds) is solved as it always was (mpmath's Durand–Kerner at the working precision
    plus :data:`EXTRA_BITS`); a wider one, or one whose answer fails the certificate, by
    the wide rule: exact zero roots split off, the variable scaled by a power of two,
    the precision raised by the roots' span (see docs/stability.md, "The polynomial
    oracle's precision").
    """
    return _poly_roots(coeffs)[0]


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
    ``ρ_m = (c·u·Σ|a_k||x̄|^k / |p^(m)(x̄)/m!|)^(1/m)`` about their centre ``x̄``. Roots that
    needed the wide rule of :func:`poly_roots` are clustered twice, the second time from
    roots at twice the precision, and the two answers must agree; an infinite radius is
    never returned (:class:`OracleError` instead).

    Returns
    -------
    list of dict
        ``centre`` (complex mpc/mpf), ``m`` (count), ``radius`` (mpf), ``real`` (bool:
        the centre is within ``radius`` of the real axis), ``exact_real`` (bool: a member
        is a real root of the given coefficients, to the oracle's precision).
    """
    c = [mpf(float(a)) for a in coeffs]
    eps = mpf(c_mult) * mpf(u)
    roots, wide = _poly_roots(coeffs)
    out = _group(c, roots, eps)
    if wide and not _same_clusters(out, _group(c, _poly_roots(coeffs, boost=2)[0], eps)):
        raise OracleError(f"clusters of {list(coeffs)} change under a doubled precision")
    if not all(mpmath.isfinite(cl["radius"]) for cl in out):
        raise OracleError(f"an infinite cluster radius for {list(coeffs)}")
    return out


def _same_clusters(a: list[dict], b: list[dict]) -> bool:
    """The same clusters (counts, flags, centres and radii to a relative 10^-30)."""
    tol = mpf(10) ** -30

    def close(x, y) -> bool:
        return abs(x - y) <= tol * max(abs(x), abs(y))

    rest = list(b)
    for cl in a:
        match = next((o for o in rest if (o["m"], o["real"], o["exact_real"]) ==
                      (cl["m"], cl["real"], cl["exact_real"]) and close(o["centre"], cl["centre"])
                      and close(o["radius"], cl["radius"])), None)
        if match is None:
            return False
        rest.remove(match)
    return not rest


def _group(c: list, roots: list, eps) -> list[dict]:
    """:func:`root_clusters`' agglomeration of ``roots`` (exact coefficients ``c``)."""
    while c and c[0] == 0:
        c = c[1:]
    n = len(c) - 1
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

    # equal roots (exact multiple zeros) start as one cluster; then agglomerate, closest
    # pair first, while the pair lies within the merged radius
    clusters: list[list] = []
    for r in roots:
        same = next((g for g in clusters if g[0] == r), None)
        if same is None:
            clusters.append([r])
        else:
            same.append(r)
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
                    "exact_real": any(abs(mpmath.im(q)) <= real_tol * abs(q)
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
