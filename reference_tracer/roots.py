"""Numerically stable polynomial root finders, vectorised over batches.

The quadratic follows the cancellation-free form (Press et al., *Numerical Recipes*
§5.6; pbrt-v4 ``Quadratic`` in ``util/math.h``): ``q = -(b + sign(b) sqrt(Δ))/2``,
``t0 = q/a``, ``t1 = c/q``, with ``sign(0) = +1`` so that ``b = 0`` still gives two
roots (ArborX PR #461 is the bug a ``sign()`` returning 0 causes).
"""

from __future__ import annotations

import numpy as np

from . import precision
from .precision import float_array


def quadratic_half_b(b_half: np.ndarray, c: np.ndarray, disc: np.ndarray) -> np.ndarray:
    """Roots of ``t² + 2 b_half t + c = 0`` given its reduced discriminant.

    Parameters
    ----------
    b_half, c : ndarray, shape (N,)
        Coefficients of the monic quadratic ``t² + 2·b_half·t + c``.
    disc : ndarray, shape (N,)
        ``b_half² − c``, computed by the caller in whatever cancellation-free way the
        geometry allows (e.g. ``r² − |o⊥|²`` for a sphere).

    Returns
    -------
    ndarray, shape (2, N)
        The two roots sorted ascending; ``+inf`` for both where ``disc < 0``.
    """
    hit = disc >= 0.0
    sq = np.sqrt(np.where(hit, disc, 0.0))
    q = -(b_half + np.where(b_half >= 0.0, sq, -sq))
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = q
        t1 = np.where(q != 0.0, c / q, 0.0)
    lo = np.where(hit, np.minimum(t0, t1), np.inf)
    hi = np.where(hit, np.maximum(t0, t1), np.inf)
    return np.stack((lo, hi))


def quadratic(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Real roots of ``a t² + b t + c = 0`` (a ≠ 0), sorted, ``+inf`` where none.

    The discriminant is formed with a fused-style difference of products
    (Kahan's algorithm via ``math.fma`` is not vectorised in numpy, so the products
    are split with Dekker's method) to keep ``b² − 4ac`` accurate near a double root.
    """
    a, b, c = float_array(a), float_array(b), float_array(c)
    b_half = 0.5 * b / a
    c_n = c / a
    disc = difference_of_products(b_half, b_half, c_n, np.ones_like(c_n))
    return quadratic_half_b(b_half, c_n, disc)


def _two_product(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact product ``a·b = p + e`` (Dekker 1971), assuming no overflow; the splitter
    is the precision's (2**27 + 1 for float64)."""
    p = a * b
    split = precision.of(p).split
    ca = split * a
    a_hi = ca - (ca - a)
    a_lo = a - a_hi
    cb = split * b
    b_hi = cb - (cb - b)
    b_lo = b - b_hi
    e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, e


def difference_of_products(a, b, c, d) -> np.ndarray:
    """``a·b − c·d`` with error ≤ 1.5 ulp (Kahan's algorithm on Dekker products)."""
    p1, e1 = _two_product(a, b)
    p2, e2 = _two_product(c, d)
    return (p1 - p2) + (e1 - e2)


def quadratic_general_half_b(
    a: np.ndarray, b_half: np.ndarray, c: np.ndarray, disc: np.ndarray
) -> np.ndarray:
    """Roots of ``a t² + 2 b_half t + c = 0`` where ``a`` may be 0 (the linear case).

    Parameters
    ----------
    a, b_half, c : ndarray, shape (N,)
        Coefficients; ``a = 0`` leaves the single linear root ``−c / (2 b_half)``.
    disc : ndarray, shape (N,)
        ``b_half² − a c``, formed cancellation-free by the caller.

    Returns
    -------
    ndarray, shape (2, N)
        Real roots sorted ascending, ``+inf`` padded (a root at infinity of the
        ``a = 0`` case, or none when ``disc < 0`` or ``a = b_half = 0``).

    Notes
    -----
    Same stable form as :func:`quadratic_half_b` (``q = −(b + sign(b)√Δ)``,
    ``t0 = q/a``, ``t1 = c/q``; pbrt-v4 ``Quadratic``), which gives the linear root
    ``c/q`` unchanged when ``a = 0``.
    """
    a, b_half, c, disc = np.broadcast_arrays(
        *(float_array(x) for x in (a, b_half, c, disc))
    )
    hit = disc >= 0.0
    sq = np.sqrt(np.where(hit, disc, 0.0))
    q = -(b_half + np.where(b_half >= 0.0, sq, -sq))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t0 = np.where(a != 0.0, q / a, np.inf)
        # q = 0 with a ≠ 0 means b_half = 0 = a·c: the double root 0
        t1 = np.where(q != 0.0, c / q, np.where(a != 0.0, 0.0, np.inf).astype(q.dtype, copy=False))
    t0 = np.where(hit & np.isfinite(t0), t0, np.inf)
    t1 = np.where(hit & np.isfinite(t1), t1, np.inf)
    return np.stack((np.minimum(t0, t1), np.maximum(t0, t1)))


#: Tangent tolerance of the quartic's quadratic factors, in units of
#: ``eps · (b_half² + |c|)``: a factor whose reduced discriminant is above
#: ``−_TANGENT_ULPS·eps·scale`` reports a double root (a near-tangent ray hits).
_TANGENT_ULPS = 16.0


def _horner4(y, a, b, c, d):
    """Monic quartic ``y⁴ + a y³ + b y² + c y + d`` and its derivative (Horner)."""
    p = y + a
    dp = 1.0
    dp = dp * y + p
    p = p * y + b
    dp = dp * y + p
    p = p * y + c
    dp = dp * y + p
    p = p * y + d
    return p, dp


def _factor_error(a, b, c, d, al1, be1, al2, be2):
    """Componentwise backward error of ``(y²+al1 y+be1)(y²+al2 y+be2)`` vs the quartic.

    Each residual is relative to the magnitude of its terms (Orellana & De Michele
    2020, Eqs. 48–51, in the scale-free form).
    """
    tiny = precision.of(a).tiny
    e = np.abs(al1 + al2 - a) / (np.abs(al1) + np.abs(al2) + np.abs(a) + tiny)
    t = al1 * al2
    e += np.abs(be1 + be2 + t - b) / (np.abs(be1) + np.abs(be2) + np.abs(t) + np.abs(b) + tiny)
    u, v = al1 * be2, al2 * be1
    e += np.abs(u + v - c) / (np.abs(u) + np.abs(v) + np.abs(c) + tiny)
    w = be1 * be2
    e += np.abs(w - d) / (np.abs(w) + np.abs(d) + tiny)
    return e


def _newton_factor(a, b, c, d, al1, be1, al2, be2):
    """One Newton step on the factorisation equations (Strobach 2010; Algorithm 1010).

    Solves ``J δ = −F`` for ``F = (al1+al2−a, be1+be2+al1 al2−b, al1 be2+al2 be1−c,
    be1 be2−d)`` by eliminating ``δal2`` and Cramer's rule on the remaining 3×3
    system, whose determinant ``(al2−al1)(al2 be1−al1 be2) + (be2−be1)²`` is the
    resultant of the two factors.
    """
    r1 = a - (al1 + al2)
    r2 = b - (be1 + be2 + al1 * al2)
    r3 = c - (al1 * be2 + al2 * be1)
    r4 = d - be1 * be2
    s2 = r2 - al1 * r1
    s3 = r3 - be1 * r1
    ad = al2 - al1
    bd = be2 - be1
    e = al2 * be1 - al1 * be2
    det = ad * e + bd * bd
    ok = det != 0.0
    inv = 1.0 / np.where(ok, det, 1.0)
    u1 = (s2 * e + s3 * bd - r4 * ad) * inv
    v1 = (ad * (s3 * be1 - al1 * r4) - s2 * bd * be1 + bd * r4) * inv
    v2 = (ad * (al2 * r4 - s3 * be2) - bd * r4 + s2 * bd * be2) * inv
    u2 = r1 - u1
    z = ok.astype(al1.dtype)  # 1 or 0 in the factors' dtype: a float64 z promoted float32 input
    return al1 + z * u1, be1 + z * v1, al2 + z * u2, be2 + z * v2


def _largest_resolvent_root(r2, r1, r0):
    """Largest real root of ``φ³ + r2 φ² + r1 φ + r0`` (closed form, then 2 Newton steps).

    Cardano in the cancellation-free form ``A = −sign(Q)∛(|Q|/2 + √Δ)``, ``u = A − P/(3A)``
    when ``Δ > 0``, otherwise the trigonometric (Viète) largest root (Press et al.,
    *Numerical Recipes* §5.6).
    """
    shift = r2 / 3.0
    p = r1 - r2 * shift
    q = r0 - shift * (r1 - 2.0 * shift * shift)  # 2 r2³/27 − r2 r1/3 + r0
    half_q = 0.5 * q
    third_p = p / 3.0
    disc = half_q * half_q + third_p * third_p * third_p
    one = disc > 0.0
    sq = np.sqrt(np.where(one, disc, 0.0))
    big = -np.copysign(np.cbrt(np.abs(half_q) + sq), q)
    with np.errstate(divide="ignore", invalid="ignore"):
        u_one = np.where(big != 0.0, big - third_p / np.where(big != 0.0, big, 1.0), 0.0)
        m = np.sqrt(np.maximum(-third_p, 0.0))
        cos3 = np.where(m > 0.0, -half_q / np.where(m > 0.0, m * m * m, 1.0), 1.0)
    theta = np.arccos(np.clip(cos3, -1.0, 1.0))
    u_three = 2.0 * m * np.cos(theta / 3.0)
    phi = np.where(one, u_one, u_three) - shift
    return _resolvent_newton(phi, r2, r1, r0)


def _resolvent_newton(phi, r2, r1, r0):
    """Two Newton steps on ``φ³ + r2 φ² + r1 φ + r0``, each kept only if it lowers |R|."""
    for _ in range(2):
        f = ((phi + r2) * phi + r1) * phi + r0
        df = (3.0 * phi + 2.0 * r2) * phi + r1
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(df != 0.0, f / np.where(df != 0.0, df, 1.0), 0.0)
        new = phi - step
        f_new = ((new + r2) * new + r1) * new + r0
        phi = np.where(np.abs(f_new) < np.abs(f), new, phi)
    return phi


def _other_resolvent_roots(r2, r1, r0, phi) -> np.ndarray:
    """The two smaller roots ``(2, N)`` of ``φ³ + r2 φ² + r1 φ + r0`` beside its largest,
    ``phi``: Viète's where all three are real (Press et al., *Numerical Recipes* §5.6), else
    the cubic's deflated by ``phi`` (docs/function-checks.md §2); polished as the largest."""
    shift = r2 / 3.0
    p = r1 - r2 * shift
    q = r0 - shift * (r1 - 2.0 * shift * shift)
    half_q = 0.5 * q
    m = np.sqrt(np.maximum(-p / 3.0, 0.0))
    three = (half_q * half_q + (p / 3.0) ** 3 <= 0.0) & (m > 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        cos3 = -half_q / np.where(three, m * m * m, 1.0)
    theta = np.arccos(np.clip(cos3, -1.0, 1.0))
    rest = quadratic(np.ones_like(phi), r2 + phi, r1 + phi * (r2 + phi))  # deflated by phi
    out = [np.where(three, 2.0 * m * np.cos((theta + k * np.pi) / 3.0) - shift, x)
           for k, x in zip((2.0, -2.0), rest, strict=True)]
    return np.stack([_resolvent_newton(x, r2, r1, r0) for x in out])


#: Backward error, in units of the precision's eps, above which a Ferrari factorisation is
#: not converged: its roots are then roots of coefficients more than ``16u`` away, outside
#: the ``32u`` backward radius a root may move by. The other pairings are tried, then the
#: companion eigenvalues (a loose 1e-12, ~4500u, let clustered roots through spuriously).
_FACTOR_ULPS = 8.0


def _factor_tol(x: np.ndarray) -> float:
    return _FACTOR_ULPS * precision.of(x).eps


def _companion_roots(a, b, c, d, pair) -> tuple[np.ndarray, np.ndarray]:
    """Real roots ``(4, M)`` of monic ``y⁴+ay³+by²+cy+d`` from companion eigenvalues, and
    the real parts of the complex ones (NaN where real).

    An eigenvalue is real when LAPACK's real Schur form gives it a 1×1 block (imaginary
    part exactly 0) or its imaginary part is within the caller's ``pair`` tolerance
    (scaled); whether another complex pair is a real double root is decided by the
    backward error of a cluster at its real part (:func:`_pairs_as_double`), not by the
    size of its imaginary part (``16√ε`` counted a float32 pair 0.0064 off the axis as
    real). Real ones come first, so each pair sits in slots (0, 1) or (2, 3)."""
    m = np.zeros((a.size, 4, 4), dtype=a.dtype)
    m[:, 0, 0], m[:, 0, 1], m[:, 0, 2], m[:, 0, 3] = -a, -b, -c, -d
    m[:, 1, 0] = m[:, 2, 1] = m[:, 3, 2] = 1.0
    lam = np.linalg.eigvals(m)
    # real ones first: LAPACK's conjugate pairs stay adjacent, in slots (0, 1) and (2, 3)
    lam = np.take_along_axis(lam, np.argsort(lam.imag != 0.0, axis=1, kind="stable"), 1).T
    real = (lam.imag == 0.0) | (np.abs(lam.imag) <= pair)
    return np.where(real, lam.real, np.inf), np.where(real, np.nan, lam.real)


#: Componentwise backward error, in units of eps, below which a point is a root:
#: ``|p(x)| ≤ _ROOT_ULPS·eps·Σ|a_k||x|^k``. Horner's rounding adds at most ``4·eps·Σ``
#: (``γ₈``), so a point passing is a root of coefficients within ``12·eps = 24u`` of the
#: given ones.
_ROOT_ULPS = 8.0

#: The judges' cluster radius, in units of eps: roots within
#: ``(_CLUSTER_ULPS·eps·Σ|a_k||x|^k/|c_m|)^(1/m)`` of an m-fold root ``x`` are one cluster
#: (``C·u = 32u``, docs/function-checks.md §1), so a root reported that near a pair's real
#: part is one of its cluster's reports (docs/function-checks.md §2, pairs as doubles).
_CLUSTER_ULPS = 16.0


def _near_root(x, a, b, c, d) -> np.ndarray:
    """Where ``x`` (NaN: no candidate) is a root of the monic quartic within
    ``_ROOT_ULPS`` of componentwise backward error."""
    x0 = np.where(np.isfinite(x), x, 0.0)
    p, _ = _horner4(x0, a, b, c, d)
    ax = np.abs(x0)
    size = (((ax + np.abs(a)) * ax + np.abs(b)) * ax + np.abs(c)) * ax + np.abs(d)
    return np.isfinite(x) & (np.abs(p) <= _ROOT_ULPS * precision.of(x0).eps * size)


def _taylor4(x, a, b, c, d) -> list:
    """Taylor coefficients ``c_j = p⁽ʲ⁾(x)/j!``, j = 0..4, of the monic quartic
    ``y⁴ + a y³ + b y² + c y + d`` at ``x`` (repeated synthetic division)."""
    q = [np.ones_like(x), a, b, c, d]
    for j in range(4):  # divide by (y − x) four times; the remainders are c_0..c_3
        for k in range(1, 5 - j):
            q[k] = q[k - 1] * x + q[k]
    return q[::-1]


def _pairs_as_double(x_pair, y, a, b, c, d) -> np.ndarray:
    """Where a complex pair (real part ``x_pair``, NaN: none; slots (0, 1) and (2, 3)) is
    the double real root ``x`` beside the real roots ``y`` (``(4, N)``, ``inf`` padded).

    ``x`` must be a cluster of ``m`` roots within backward error ``η = _ROOT_ULPS·eps``,
    ``m`` at least the roots already reported in that cluster plus two, those within the
    judges' radius ``(_CLUSTER_ULPS·eps·S_0/|c_m|)^(1/m)`` of ``x`` (a root reported
    farther is another cluster's, which the judges count apart: ``2ρ`` took a simple root
    1.6–1.8ρ beside a double for one of its copies and dropped the double): every Taylor
    coefficient ``c_j`` (j < m) is within ``η·S_j``, ``S_j = Σ_k C(k, j)|a_k||x|^(k−j)``
    (``x`` an m-fold root of coefficients within ``η``), or ``|c_j| ρ^j ≤ η S_0`` with
    the cluster's radius ``ρ = (η S_0/|c_m|)^(1/m)`` (``x`` within that radius of one).
    ``j = 0`` (both bounds ``η S_0``) is :func:`_near_root`'s test, so this accepts a
    subset of it.
    """
    eta = _ROOT_ULPS * precision.of(a).eps
    x0 = np.where(np.isfinite(x_pair), x_pair, 0.0)
    out = np.zeros(x_pair.shape, dtype=bool)
    for s0, s1 in ((0, 1), (2, 3)):
        x = x0[s0]
        cs = _taylor4(x, a, b, c, d)
        ss = _taylor4(np.abs(x), np.abs(a), np.abs(b), np.abs(c), np.abs(d))
        kept = np.where(out[:s0], x0[:s0], np.inf)  # the pairs already taken as doubles
        there = np.concatenate((np.delete(y, (s0, s1), axis=0), kept))
        room = np.zeros(x.shape, dtype=bool)
        for m in (2, 3, 4):
            cm, es = np.abs(cs[m]), eta * ss[0]
            with np.errstate(over="ignore", invalid="ignore"):
                near = (np.abs(there - x) ** m * cm
                        <= _CLUSTER_ULPS * precision.of(a).eps * ss[0])
                ok = np.sum(near, axis=0) + 2 <= m
                for j in range(1, m):
                    ok &= np.abs(cs[j]) <= np.maximum(eta * ss[j],
                                                      es ** ((m - j) / m) * cm ** (j / m))
            room |= ok
        room &= _near_root(x_pair[s0], a, b, c, d)  # j = 0, and a pair there at all
        out[s0], out[s1] = room, room & np.isfinite(x_pair[s1])
    return out


def _ferrari(a, b, cc, d, phi):
    """The factorisation ``(y²+al1 y+be1)(y²+al2 y+be2)`` from the resolvent root ``φ``
    (the better of the two ways to get ``(g, h)``, two Newton steps) and its backward
    error."""
    d2 = np.maximum(0.25 * a * a - b + phi, 0.0)
    d1 = 0.5 * a * phi - cc
    d0 = np.maximum(0.25 * phi * phi - d, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        g_a = np.sqrt(d2)
        h_a = np.where(g_a > 0.0, d1 / (2.0 * np.where(g_a > 0.0, g_a, 1.0)), np.sqrt(d0))
        h_b = np.copysign(np.sqrt(d0), d1)
        g_b = np.where(h_b != 0.0, d1 / (2.0 * np.where(h_b != 0.0, h_b, 1.0)), np.sqrt(d2))
    fac = []
    for g, h in ((g_a, h_a), (g_b, h_b)):
        al1, al2 = 0.5 * a - g, 0.5 * a + g
        be1, be2 = 0.5 * phi - h, 0.5 * phi + h
        # the smaller β from the product be1·be2 = d (no cancellation)
        small1 = np.abs(be1) < np.abs(be2)
        with np.errstate(divide="ignore", invalid="ignore"):
            be1 = np.where(small1 & (be2 != 0.0), d / np.where(be2 != 0.0, be2, 1.0), be1)
            be2 = np.where(~small1 & (be1 != 0.0), d / np.where(be1 != 0.0, be1, 1.0), be2)
        f = (al1, be1, al2, be2)
        fac.append((f, _factor_error(a, b, cc, d, *f)))
    (fa, ea), (fb, eb) = fac
    use_b = eb < ea
    f = tuple(np.where(use_b, x, y) for x, y in zip(fb, fa, strict=True))
    err = np.where(use_b, eb, ea)
    for _ in range(2):
        with np.errstate(over="ignore", invalid="ignore"):
            f_new = _newton_factor(a, b, cc, d, *f)
            err_new = _factor_error(a, b, cc, d, *f_new)
        better = err_new < err
        f = tuple(np.where(better, x, y) for x, y in zip(f_new, f, strict=True))
        err = np.where(better, err_new, err)
    return f, err


def quartic(coeffs, pair_tol: float = 0.0) -> np.ndarray:
    """Real roots of a batch of quartics, sorted ascending and ``+inf`` padded.

    Parameters
    ----------
    coeffs : sequence of 5 or 4 array_like, each broadcastable to shape (N,)
        Highest degree first: ``(a4, a3, a2, a1, a0)`` for
        ``a4 t⁴ + a3 t³ + a2 t² + a1 t + a0``, or ``(a3, a2, a1, a0)`` for the monic
        quartic ``t⁴ + a3 t³ + …``. Where ``a4 = 0`` no roots are reported.
    pair_tol : float, optional
        Absolute tangent tolerance in units of ``t``: a complex pair ``x ± iy`` with
        ``|y| ≤ pair_tol`` is reported as the double real root ``x``. The default 0
        keeps only the relative rule (a pair within rounding of its own factor); a
        caller that knows the absolute uncertainty of its coefficients (a ray's) passes
        it here so an exactly tangent ray is not lost.

    Returns
    -------
    ndarray, shape (4, N)
        The real roots, ascending, ``+inf`` where there are fewer than four.

    Notes
    -----
    Ferrari's factorisation into two real quadratics, arranged as in Orellana &
    De Michele, *Algorithm 1010* (ACM TOMS 46(2), 2020):

    1. scale ``t = s y`` by a power of two so all coefficients are ≤ 1 (exact);
    2. the largest root ``φ`` of the resolvent cubic
       ``φ³ − bφ² + (ac − 4d)φ − (a²d − 4bd + c²)`` gives
       ``y⁴+ay³+by²+cy+d = (y² + a/2 y + φ/2)² − (g y + h)²`` with
       ``g² = a²/4 − b + φ``, ``2gh = aφ/2 − c``, ``h² = φ²/4 − d``;
    3. of the two ways to get ``(g, h)`` the one with the smaller backward error is
       kept, then refined by two Newton steps on the factorisation equations
       (Strobach 2010, *J. Comput. Appl. Math.* 234), accepted only where they lower
       the backward error;
    4. where that backward error is above ``_FACTOR_ULPS·eps`` the other real roots
       of the resolvent (the other pairings of the four roots) are tried the same way
       and the best factorisation kept: a double root of the quartic beside a root of
       another magnitude makes the largest resolvent root a double one, whose pairing
       puts the two copies in different factors;
    5. each quadratic factor is solved in the stable form; a factor whose discriminant
       is negative by less than its rounding error (``_TANGENT_ULPS``) or than
       ``pair_tol²`` is a double root, so tangent rays are not lost;
    6. where the backward error still exceeds ``_FACTOR_ULPS·eps`` (a near-triple
       cluster, which every pairing splits) the companion-matrix eigenvalues are used
       instead, on that subset only;
    7. a complex pair ``x ± iy`` (of a factor or of the eigenvalues) is reported as the
       double real root ``x`` where ``x`` is, within ``_ROOT_ULPS·eps`` of componentwise
       backward error, a cluster of at least two roots more than are already reported
       there (:func:`_pairs_as_double`): a real double root next to a third root comes
       back as such a pair, since the factors (or eigenvalues) move by ``ε^(1/3)``; that
       ``x`` is a root is not enough (``±i`` over the root 0 of ``t(t+1)(t²+1)``);
    8. one Newton step on the scaled quartic polishes each other root (kept where it
       lowers ``|p|``; a double root of step 7 is left where it is, Newton from it
       may jump to the neighbouring simple root).

    A close pair of roots is resolved when its separation exceeds about
    ``√(ε)·|root scale|``; closer pairs may come back as one root reported twice.
    """
    c = [float_array(x) for x in coeffs]
    if len(c) == 5:
        lead = c[0]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            a, b, cc, d = (x / lead for x in c[1:])
        valid = (lead != 0.0) & np.isfinite(a) & np.isfinite(b) & np.isfinite(cc) & np.isfinite(d)
    elif len(c) == 4:
        a, b, cc, d = c
        valid = np.ones(np.broadcast_shapes(*(x.shape for x in c)), dtype=bool)
    else:
        raise ValueError(f"quartic takes 4 or 5 coefficient arrays, got {len(c)}")
    a, b, cc, d, valid = np.broadcast_arrays(a, b, cc, d, valid)
    a, b, cc, d = (np.where(valid, x, 0.0) for x in (a, b, cc, d))

    # scale by a power of two (exact) so that |a|, |b|, |c|, |d| ≤ 1
    bound = np.maximum.reduce(
        (np.abs(a), np.sqrt(np.abs(b)), np.cbrt(np.abs(cc)), np.sqrt(np.sqrt(np.abs(d))))
    )
    expo = np.frexp(bound)[1]
    a = np.ldexp(a, -expo)
    b = np.ldexp(b, -2 * expo)
    cc = np.ldexp(cc, -3 * expo)
    d = np.ldexp(d, -4 * expo)

    # resolvent cubic, its largest root, and the two candidate (g, h)
    phi = _largest_resolvent_root(-b, a * cc - 4.0 * d, -(a * a * d - 4.0 * b * d + cc * cc))
    f, err = _ferrari(a, b, cc, d, phi)
    # a factorisation that did not converge: the other pairings of the roots (the other
    # real roots of the resolvent; the largest pairs a double root's two copies apart
    # when it is itself a double root of the resolvent), the best one kept
    redo = np.flatnonzero(~(err <= _factor_tol(err)) & valid)
    if redo.size:
        sub = tuple(x[redo] for x in (a, b, cc, d))
        (ar, br, cr, dr), phr = sub, phi[redo]
        for phi_k in _other_resolvent_roots(-br, ar * cr - 4.0 * dr,
                                            -(ar * ar * dr - 4.0 * br * dr + cr * cr), phr):
            with np.errstate(invalid="ignore"):
                f_k, err_k = _ferrari(*sub, phi_k)
            better = err_k < err[redo]
            for x, xk in zip(f, f_k, strict=True):  # fresh arrays of _ferrari's np.where
                x[redo] = np.where(better, xk, x[redo])
            err[redo] = np.where(better, err_k, err[redo])
    al1, be1, al2, be2 = f

    # the two quadratic factors, tangent-tolerant; the real part of a complex pair is
    # kept aside (a root of a quartic within the backward error may be there)
    pair_scaled = np.ldexp(np.asarray(pair_tol, dtype=a.dtype), -expo)
    ys, xs = [], []
    for al, be in ((al1, be1), (al2, be2)):
        bh = 0.5 * al
        disc = difference_of_products(bh, bh, be, np.ones_like(be))
        tol = _TANGENT_ULPS * precision.of(bh).eps * (bh * bh + np.abs(be))
        tol = np.maximum(tol, pair_scaled * pair_scaled)
        disc = np.where((disc < 0.0) & (disc >= -tol), 0.0, disc)
        ys.append(quadratic_half_b(bh, be, disc))
        xs += [np.where(disc < 0.0, -bh, np.nan)] * 2
    y = np.concatenate(ys, axis=0)
    x_pair = np.stack(xs)

    # rare clustered-root cases where the factorisation did not converge: companion
    # eigenvalues (backward stable; Edelman & Murakami 1995) on that subset only
    hard = np.flatnonzero((~(err <= _factor_tol(err))) & valid)
    if hard.size:
        y[:, hard], x_pair[:, hard] = _companion_roots(
            a[hard], b[hard], cc[hard], d[hard], np.broadcast_to(pair_scaled, a.shape)[hard])

    # a complex pair x ± iy is a real double root where x is a cluster of at least the
    # roots already reported there plus two, docs/function-checks.md §2 (pairs as doubles)
    paired = _pairs_as_double(x_pair, y, a, b, cc, d)
    y = np.where(paired, x_pair, y)

    # one Newton step on the scaled quartic, kept where it lowers |p|
    real = np.isfinite(y)
    y0 = np.where(real, y, 0.0)
    p0, dp0 = _horner4(y0, a, b, cc, d)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        y1 = y0 - np.where(dp0 != 0.0, p0 / np.where(dp0 != 0.0, dp0, 1.0), 0.0)
        p1, _ = _horner4(y1, a, b, cc, d)
        y0 = np.where(np.isfinite(p1) & (np.abs(p1) < np.abs(p0)) & ~paired, y1, y0)
    t = np.where(real & valid, np.ldexp(y0, expo), np.inf)
    return np.sort(t, axis=0)
