"""Torus: closed-form hits, far origins, hole and near-tangent rays, mpmath references."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

import reference_tracer.shapes.torus as torus_module
from reference_tracer.shapes import ShapeParameterError, Torus

EPS = float(np.finfo(np.float64).eps)
R, r = 1.0, 0.25  # the torus of docs/verification-methods.md §3.4
TORUS = Torus((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), R, r)


def cast(shape, o, d):
    o = np.asarray(o, dtype=float).reshape(-1, 3).T
    d = np.asarray(d, dtype=float).reshape(-1, 3).T
    return shape.roots(o, d / np.linalg.norm(d, axis=0))


def mp_roots(o, d, centre=(0.0, 0.0, 0.0), big=R, small=r) -> list[float]:
    """Real roots of ``(|q|² + R² − r²)² − 4R²(q_x² + q_y²)``, ``q = o + t d − c``, from
    the exact float inputs at 50 digits (axis z; ``d`` need not be exactly unit)."""
    with mp.workdps(50):
        q0 = [mp.mpf(float(a)) - mp.mpf(float(c)) for a, c in zip(o, centre, strict=True)]
        dd = [mp.mpf(float(a)) for a in d]
        a2 = sum(x * x for x in dd)
        a1 = sum(x * y for x, y in zip(q0, dd, strict=True))
        a0 = sum(x * x for x in q0)
        k = a0 + mp.mpf(big) ** 2 - mp.mpf(small) ** 2
        r4 = 4 * mp.mpf(big) ** 2
        c = [
            a2 * a2,
            4 * a2 * a1,
            4 * a1 * a1 + 2 * a2 * k - r4 * (dd[0] ** 2 + dd[1] ** 2),
            4 * a1 * k - 2 * r4 * (q0[0] * dd[0] + q0[1] * dd[1]),
            k * k - r4 * (q0[0] ** 2 + q0[1] ** 2),
        ]
        z = mp.polyroots(c[::-1], maxsteps=400, extraprec=400, asc=True)
        return sorted(float(mp.re(x)) for x in z if abs(mp.im(x)) < mp.mpf(10) ** -30)


@pytest.mark.parametrize("dist", [10.0, 1e3, 1e5])
def test_through_tube_from_far(dist):
    # along x in the equatorial plane: |x| = R ± r, so t = D ∓ 1.25, D ∓ 0.75 (exact)
    t = cast(TORUS, (-dist, 0, 0), (1, 0, 0))[:, 0]
    # 4 ulp of D: one rounding of the origin shift and one of t = t_c + t'
    np.testing.assert_allclose(
        t, dist + np.array([-1.25, -0.75, 0.75, 1.25]), rtol=0, atol=4 * EPS * dist
    )


@pytest.mark.parametrize("dist", [2.0, 1e3, 1e5])
def test_through_hole_along_axis_misses(dist):
    assert np.all(np.isinf(cast(TORUS, [(0, 0, -dist), (0, 0, dist)], [(0, 0, 1), (0, 0, -1)])))


@pytest.mark.parametrize("dist", [10.0, 1e3, 1e5])
@pytest.mark.parametrize("delta", [1e-2, 1e-4, 1e-6, 1e-8])
def test_near_tangent_to_inner_equator(dist, delta):
    # along y at x = R − r − δ, z = 0: inner wall at y = ±√((R−r)² − x²) ≈ ±√(2(R−r)δ),
    # outer wall at ±√((R+r)² − x²); references in closed form from the float x
    x = (R - r) - delta
    with mp.workdps(50):
        xm = mp.mpf(x)
        yi = mp.sqrt(mp.mpf(R - r) ** 2 - xm**2)
        yo = mp.sqrt(mp.mpf(R + r) ** 2 - xm**2)
        ref = [float(dist + s) for s in (-yo, -yi, yi, yo)]
    t = cast(TORUS, (x, -dist, 0), (0, 1, 0))[:, 0]
    # all four resolved, to 1e-9 relative (the bound). The pair's own error is
    # the lateral rounding of the shifted origin (ε·D) amplified by dy/dδ = (R−r)/y:
    # ≤ 1e-13·6e3 at δ = 1e-8, D = 1e3, well inside
    assert np.all(np.isfinite(t))
    np.testing.assert_allclose(t, ref, rtol=1e-9, atol=0)
    if dist <= 1e3:  # and much better than the bound where ε·D is small
        np.testing.assert_allclose(t, ref, rtol=0, atol=1e-9)


@pytest.mark.parametrize("dist", [10.0, 1e3, 1e5])
def test_exactly_tangent_inner_equator_is_not_lost(dist):
    # x = R − r: a double root at y = 0, reported (once twice, or as a close pair)
    t = cast(TORUS, (R - r, -dist, 0), (0, 1, 0))[:, 0]
    # √(ε)·scale: a double root's conditioning, with the origin's rounding ε·D
    tol = 1e-7 * (1 + 1e-5 * dist)
    assert np.sum(np.abs(t - dist) <= tol) >= 1
    # just inside the tube instead (x = R − r + 1e-9): only the outer wall is crossed
    t = cast(TORUS, (R - r + 1e-9, -dist, 0), (0, 1, 0))[:, 0]
    assert np.isfinite(t).sum() == 2


@pytest.mark.parametrize("dz", [1e-3, 1e-6])
def test_grazing_the_top(dz):
    # along x at height z = r − dz: |x| = R ± √(r² − z²), a close pair at each side
    z = r - dz
    with mp.workdps(50):
        w = mp.sqrt(mp.mpf(r) ** 2 - mp.mpf(z) ** 2)
        ref = [float(1e3 + s) for s in (-R - w, -R + w, R - w, R + w)]
    t = cast(TORUS, (-1e3, 0, z), (1, 0, 0))[:, 0]
    np.testing.assert_allclose(t, ref, rtol=1e-12, atol=0)  # 1e-12·1e3 = 1e-9 absolute


@pytest.mark.parametrize("dist", [pytest.param(1e3, marks=pytest.mark.slow), 1e5])  # 1e5 quick
def test_random_rays_against_mpmath(dist):
    # origins at distance D, aimed at random points in the bounding sphere; |Δt| within
    # 1e-9 relative (the bound), and no root missed or invented
    rng = np.random.default_rng(int(dist))
    n = 24
    u = rng.normal(size=(3, n))
    o = dist * u / np.linalg.norm(u, axis=0)
    target = rng.uniform(-1.25, 1.25, size=(3, n)) * np.array([[1], [1], [0.3]])
    d = (target - o) / np.linalg.norm(target - o, axis=0)
    t = TORUS.roots(o, d)
    for i in range(n):
        ref = mp_roots(o[:, i], d[:, i])
        got = t[:, i][np.isfinite(t[:, i])]
        assert len(got) == len(ref)
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=0)


def test_only_bounding_sphere_rays_reach_the_quartic(monkeypatch):
    seen = []

    def spy(coeffs, **kw):
        seen.append(np.broadcast(*coeffs).size)
        return real_quartic(coeffs, **kw)

    real_quartic = torus_module.quartic
    monkeypatch.setattr(torus_module, "quartic", spy)
    # 2 rays through the bounding sphere (radius 1.25), 3 outside it
    o = np.array([[-5, 0, 0], [-5, 1.2, 0], [-5, 1.3, 0], [-5, 0, 1.3], [0, 5, 5]], dtype=float).T
    d = np.array([[1, 0, 0]] * 4 + [[0, 1, 0]], dtype=float).T
    t = TORUS.roots(o, d)
    assert seen == [2]
    assert np.isfinite(t[:, :2]).any(axis=0).all() and np.isinf(t[:, 2:]).all()
    seen.clear()
    assert np.isinf(TORUS.roots(o[:, 2:], d[:, 2:])).all() and seen == []


def test_translated_tilted_torus():
    # POV-Ray's torus { 1, 0.3 } with axis y at (4, 3, 2): along x through y = 3, z = 2
    tor = Torus((4.0, 3.0, 2.0), (0.0, 1.0, 0.0), 1.0, 0.3)
    t = cast(tor, (-10, 3, 2), (1, 0, 0))[:, 0]
    np.testing.assert_allclose(t, 14 + np.array([-1.3, -0.7, 0.7, 1.3]), rtol=4 * EPS)
    # along the axis through the hole: a miss
    assert np.all(np.isinf(cast(tor, (4, -10, 2), (0, 1, 0))))


def test_normal_refine_contains():
    p = np.array(
        [[1.25, 0, 0], [1, 0, 0.25], [0, 0.75, 0], [-1 - 0.25 / np.sqrt(2), 0, 0.25 / np.sqrt(2)]]
    ).T
    s = 1 / np.sqrt(2)
    np.testing.assert_allclose(
        TORUS.normal(p).T, [[1, 0, 0], [0, 0, 1], [0, -1, 0], [-s, 0, s]], atol=2 * EPS
    )
    q = TORUS.refine(np.array([[1.3, 0, 0], [0, 0.7, 0.0]]).T)
    np.testing.assert_allclose(q.T, [[1.25, 0, 0], [0, 0.75, 0]], rtol=2 * EPS, atol=0)
    assert list(TORUS.contains(np.array([[1, 0, 0], [0, 0, 0], [1.2, 0, 0.1]]).T)) == [
        True,
        False,
        True,
    ]
    assert TORUS.bounding_sphere().radius == 1.25


def test_minor_radius_must_be_smaller():
    with pytest.raises(ShapeParameterError, match=r"minor_radius must be < major_radius \(got 2.0"):
        Torus((0, 0, 0), (0, 0, 1), 1.5, 2.0)


def _blocked_by_roots(shape, o, d, t_max):
    r = shape.roots(o, d)
    return np.any((r > 0.0) & (r < t_max), axis=0)


def _segments(seed, n):
    """A tilted, moved torus and n random segments around it (some toward infinity)."""
    rng = np.random.default_rng(seed)
    tor = Torus((4.0, 3.0, 2.0), (0.3, -0.2, 1.0), 1.5, 0.5)
    o = tor.centre + rng.uniform(-3, 3, (3, n))
    d = rng.normal(size=(3, n))
    d /= np.linalg.norm(d, axis=0)
    t_max = rng.choice([0.3, 1.0, 3.0, 10.0, np.inf], n) * rng.random(n) ** 0.5
    return rng, tor, o, d, t_max


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_occludes_is_certain_where_it_says_so(seed):
    # Shape.occludes: every segment it certifies crosses the surface in (0, t_max) by the
    # roots too (so a shadow ray's verdict, and the image, cannot change), including
    # origins on the surface, ends on or inside it, and tilted, moved tori
    n = 20000
    rng, tor, o, d, t_max = _segments(seed, n)
    surf = rng.random(n) < 0.3  # a third start on the surface, as shadow rays do
    o[:, surf] = tor.refine(o[:, surf])
    sure = tor.occludes(o, d, t_max)
    blocked = _blocked_by_roots(tor, o, d, t_max)
    assert not np.any(sure & ~blocked)
    assert sure.any()


def test_occludes_decides_shadow_rays_through_the_tube():
    # rays up through the tube's middle half (|rho - R| < r/2), from below to above:
    # each crosses the mid-plane inside the tube, so each is certified
    rng = np.random.default_rng(5)
    n = 1000
    phi = rng.uniform(0, 2 * np.pi, n)
    rho = R + rng.uniform(-0.5, 0.5, n) * r
    top = np.stack((rho * np.cos(phi), rho * np.sin(phi), np.zeros(n)))
    d = np.stack((rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), np.ones(n)))
    d /= np.linalg.norm(d, axis=0)
    o = top - 2.0 * d
    assert TORUS.occludes(o, d, np.full(n, 4.0)).all()


def test_occludes_straight_through_the_tube_but_not_from_inside_to_inside():
    o = np.array([[1.0], [0.0], [-2.0]])
    d = np.array([[0.0], [0.0], [1.0]])
    assert TORUS.occludes(o, d, np.array([4.0]))[0]  # up through the tube
    assert TORUS.occludes(o, d, np.array([np.inf]))[0]  # toward a directional light
    assert not TORUS.occludes(o, d, np.array([1.9]))[0]  # ends short of the mid-plane
    # a segment from a point in the tube to another in the tube may not leave it
    inside = np.array([[1.0], [0.0], [-0.1]])
    up = np.array([[0.0], [0.0], [1.0]])
    assert not TORUS.occludes(inside, up, np.array([0.2]))[0]
    assert not _blocked_by_roots(TORUS, inside, up, 0.2)[0]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_clears_is_certain_where_it_says_so(seed):
    # Shape.clears, the mirror of occludes: every segment it certifies misses by the
    # roots too, for random segments, origins on the surface and spawned origins leaving
    # it outward (the torus's own shadow rays), on a tilted, moved torus
    from reference_tracer.rays import spawn

    n = 30000
    rng, tor, o, d, t_max = _segments(seed, n)
    kind = rng.integers(0, 3, n)  # 0 free, 1 on the surface, 2 spawned off it
    on = kind > 0
    o[:, on] = tor.refine(o[:, on])
    nrm = tor.normal(o[:, on])
    d[:, on] *= np.where(np.sum(d[:, on] * nrm, axis=0) > 0, 1.0, -1.0)  # leaving outward
    sp = np.flatnonzero(kind == 2)
    o[:, sp] = spawn(o[:, sp], tor.normal(o[:, sp]), d[:, sp], tor.magnitude())
    clear = tor.clears(o, d, t_max)
    blocked = _blocked_by_roots(tor, o, d, t_max)
    assert not np.any(clear & blocked)
    # and it has power: nearly all free misses are cleared (98 % with these seeds), and
    # spawned own rays too; origins exactly on the surface are left to the roots
    free_miss = (kind == 0) & ~blocked
    assert clear[free_miss].mean() > 0.9
    assert clear[sp].any()
    assert not clear[kind == 1].any()


def test_clears_decides_the_inner_half_s_own_shadow_rays():
    # the rays the outer-half rule (supports) leaves to the quartic: spawned from the
    # inner half toward a light above and aside; nearly all are cleared, none wrongly
    from reference_tracer.rays import spawn

    rng = np.random.default_rng(7)
    n = 5000
    u, v = rng.uniform(0, 2 * np.pi, n), rng.uniform(0.5 * np.pi, 1.5 * np.pi, n)
    p = np.stack(((R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u),
                  r * np.sin(v)))  # cos v < 0: the inner half
    p = TORUS.refine(p)
    light = np.array([[-4.0], [-3.0], [8.0]]) + rng.normal(size=(3, n)) * 0.5
    d = light - p
    t_max = np.linalg.norm(d, axis=0)
    d /= t_max
    nrm = TORUS.normal(p)
    lit = np.sum(d * nrm, axis=0) > 0
    o = spawn(p, nrm, d, TORUS.magnitude())[:, lit]
    d, t_max = d[:, lit], t_max[lit]
    clear = TORUS.clears(o, d, t_max)
    blocked = _blocked_by_roots(TORUS, o, d, t_max)
    assert not np.any(clear & blocked)
    assert clear.sum() > 0.9 * (~blocked).sum()


def test_clears_leaves_near_misses_and_short_segments_to_the_roots():
    # negative controls: a ray over the tube's top closer than the margin, and one that
    # ends just before the tube, are not decided by clears (the roots decide them)
    d = np.array([[1.0], [0.0], [0.0]])
    for gap in (0.0, 1e-9, 1e-8):
        o = np.array([[-2.0], [0.0], [r + gap]])
        assert not TORUS.clears(o, d, np.array([4.0]))[0]
    o = np.array([[-2.0], [0.0], [r + 1e-3]])
    assert TORUS.clears(o, d, np.array([4.0]))[0]  # well above the tube: cleared
    o = np.array([[-2.0], [0.0], [0.0]])
    assert TORUS.clears(o, d, np.array([0.7]))[0]  # ends before the tube (at x = -0.75)
    assert not TORUS.clears(o, d, np.array([0.76]))[0]  # ends inside it


def test_supports_only_where_an_outward_ray_never_comes_back():
    # Shape.supports: from the outer half, every ray leaving outward misses the torus;
    # from the inner half some come back (so the outer half is where it must stop)
    from reference_tracer.rays import spawn

    rng = np.random.default_rng(7)
    tor = Torus((1.0, -2.0, 0.5), (0.2, 0.1, 1.0), 1.5, 0.5)
    n = 20000
    p = tor.refine(tor.centre + rng.normal(size=(3, n)) * 1.5)
    nrm = tor.normal(p)
    d = rng.normal(size=(3, n))
    d /= np.linalg.norm(d, axis=0)
    d = np.where(np.sum(d * nrm, axis=0) > 0, d, -d)  # outward
    r = tor.roots(spawn(p, nrm, d, tor.magnitude()), d)
    comes_back = np.any((r > 0.0) & np.isfinite(r), axis=0)
    sup = tor.supports(p)
    assert sup.sum() > 0.3 * n and (~sup).sum() > 0.3 * n
    assert not np.any(sup & comes_back)
    assert np.any(~sup & comes_back)
