"""The closed-form irradiance references against brute-force integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from optics_checks import analytic as A

UP = np.array([0.0, 0.0, 1.0])


def _frame(axis):
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    h = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = np.cross(a, h)
    e1 /= np.linalg.norm(e1)
    return a, e1, np.cross(a, e1)


def brute_sphere(L, R, D, beta):
    """∫ L max(0, n·ω) dω over the cone of half-angle asin(R/D), by nested quad.

    With the cone axis z and n = (sin β, 0, cos β), n·ω = cos t cos β + sin t sin β cos φ;
    the inner quad is told where that changes sign (the horizon kink).
    """
    alpha = math.asin(R / D)
    sb, cb = math.sin(beta), math.cos(beta)

    def inner(t):
        a, b = math.cos(t) * cb, math.sin(t) * sb

        def f(phi):
            return max(0.0, a + b * math.cos(phi))

        pts = None
        if b != 0 and abs(a / b) < 1:
            k = math.acos(-a / b)
            pts = [k, 2 * math.pi - k]
        return integrate.quad(f, 0.0, 2 * math.pi, points=pts, epsabs=1e-13, limit=200)[0]

    return L * integrate.quad(lambda t: inner(t) * math.sin(t), 0.0, alpha, epsabs=1e-13,
                              epsrel=1e-11, limit=200)[0]


def brute_polygon(L, corner, e1, e2, p, n):
    """∫ L cosθ_r cosθ_e / d² dA over a parallelogram, by dblquad (horizon clipped)."""
    corner, e1, e2, p, n = (np.asarray(x, dtype=float) for x in (corner, e1, e2, p, n))
    ne = np.cross(e1, e2)
    area = np.linalg.norm(ne)
    ne /= area

    def f(v, u):
        w = corner + u * e1 + v * e2 - p
        d2 = float(w @ w)
        d = math.sqrt(d2)
        return L * max(0.0, float(n @ w) / d) * abs(float(ne @ w)) / d / d2 * area

    return integrate.dblquad(f, 0.0, 1.0, 0.0, 1.0, epsabs=1e-12, epsrel=1e-10)[0]


@pytest.mark.parametrize("beta", [0.0, 0.5, 1.2, 1.45, math.pi / 2, 1.75, 1.85])
@pytest.mark.parametrize("R,D", [(0.3 * 3, 3.0), (2.0, 2.5), (1.0, 10.0)])
def test_sphere_lambertian_matches_brute_force(beta, R, D):
    exact = A.sphere_lambertian(2.0, R, D, math.cos(beta))
    assert exact == pytest.approx(brute_sphere(2.0, R, D, beta), rel=1e-7, abs=1e-10)


def test_sphere_lambertian_regimes():
    # on axis: π L R²/D²; below the horizon: 0; continuous at the horizon boundary
    assert A.sphere_lambertian(1.0, 1.0, 4.0, 1.0) == pytest.approx(math.pi / 16)
    assert A.sphere_lambertian(1.0, 1.0, 4.0, -0.5) == 0.0
    b = math.acos(0.25)  # cos²β = sin²α
    lo = A.sphere_lambertian(1.0, 1.0, 4.0, math.cos(b - 1e-9))
    hi = A.sphere_lambertian(1.0, 1.0, 4.0, math.cos(b + 1e-9))
    assert lo == pytest.approx(hi, rel=1e-6)
    with pytest.raises(ValueError):
        A.sphere_lambertian(1.0, 2.0, 1.0, 1.0)


@pytest.mark.parametrize("R,h", [(1.0, 1.0), (0.5, 3.0), (4.0, 0.7)])
def test_disk_coaxial(R, h):
    def f(r, phi):
        return 1.5 * h * h / (r * r + h * h) ** 2 * r

    brute = integrate.dblquad(f, 0, 2 * math.pi, 0, R, epsabs=1e-12)[0]
    assert A.disk_coaxial(1.5, R, h) == pytest.approx(brute, rel=1e-9)
    # and Lambert's formula on a fine inscribed polygon converges to it
    k = 4096
    t = 2 * math.pi * np.arange(k) / k
    poly = np.stack((R * np.cos(t), R * np.sin(t), np.full(k, h)), axis=1)
    assert A.polygon_lambert(1.5, poly, [0, 0, 0], UP) == pytest.approx(
        A.disk_coaxial(1.5, R, h), rel=1e-5)


@pytest.mark.parametrize("a,b,h", [(2.0, 3.0, 1.5), (1.0, 1.0, 1.0), (5.0, 0.2, 0.5)])
def test_rectangle_corner(a, b, h):
    brute = brute_polygon(1.0, [0, 0, h], [a, 0, 0], [0, b, 0], [0, 0, 0], UP)
    assert A.rectangle_corner(1.0, a, b, h) == pytest.approx(brute, rel=1e-8)
    poly = [[0, 0, h], [a, 0, h], [a, b, h], [0, b, h]]
    assert A.polygon_lambert(1.0, poly, [0, 0, 0], UP) == pytest.approx(
        A.rectangle_corner(1.0, a, b, h), rel=1e-12)


@pytest.mark.parametrize("case", [
    # tilted parallelogram wholly above the horizon
    ([-1, 0.5, 2.0], [2.0, 0.3, 0.5], [0.2, 1.5, -0.4], [0.1, -0.2, 0], [0, 0, 1]),
    # a tilted receiver normal
    ([-1, -1, 1.0], [2.0, 0, 0], [0, 2.0, 0], [0, 0, 0], [0.6, 0, 0.8]),
    # cut by the horizon (vertical panel crossing z = 0)
    ([1.0, -1.0, -0.5], [0, 2.0, 0], [0, 0, 2.0], [0, 0, 0], [0, 0, 1]),
])
def test_polygon_lambert_general(case):
    corner, e1, e2, p, n = (np.asarray(x, dtype=float) for x in case)
    n = n / np.linalg.norm(n)
    poly = [corner, corner + e1, corner + e1 + e2, corner + e2]
    assert A.polygon_lambert(2.0, poly, p, n) == pytest.approx(
        brute_polygon(2.0, corner, e1, e2, p, n), rel=1e-6)


# The chapter's multi-point lights ----------------------------------------------------------
C = np.array([0.0, 0.0, 10.0])
QUAD = (1.0, 0.0, 0.005)
OCC = A.HalfPlaneOccluder(5.0, 0.0)


def mc_shell(p, n, coeffs, occ=None, m=2_000_000, seed=3):
    """Big Monte Carlo over the sphere surface: mean and standard error."""
    rng = np.random.default_rng(seed)
    u = rng.random((m, 2))
    z = 1 - 2 * u[:, 0]
    r = np.sqrt(1 - z * z)
    ph = 2 * np.pi * u[:, 1]
    q = C[:, None] + 2.0 * np.stack((r * np.cos(ph), r * np.sin(ph), z))
    w = q - np.asarray(p, dtype=float)[:, None]
    d = np.linalg.norm(w, axis=0)
    f = A.attenuation(coeffs, d) * np.maximum(0, np.asarray(n, dtype=float) @ w / d)
    if occ is not None:
        f = f * occ.visible(np.repeat(np.asarray(p, dtype=float)[:, None], m, 1), q)
    return f.mean(), f.std() / math.sqrt(m)


@pytest.mark.parametrize("p", [[0, 0, 0], [3, 1, 0], [6, -2, 0]])
@pytest.mark.parametrize("coeffs", [(1.0, 0.0, 0.0), QUAD, (2.0, 0.0, 0.0)])
def test_shell_closed_form_equals_semi_analytic(p, coeffs):
    p = np.asarray(p, dtype=float)
    v = C - p
    D = np.linalg.norm(v)
    closed = A.shell_irradiance_closed(2.0, D, v[2] / D, coeffs)
    assert closed == pytest.approx(A.shell_irradiance(C, 2.0, p, UP, coeffs), rel=1e-11)


def test_shell_closed_form_refuses_outside_its_domain():
    with pytest.raises(ValueError):
        A.shell_irradiance_closed(2.0, 4.0, 0.1)
    with pytest.raises(ValueError):
        A.shell_irradiance_closed(2.0, 10.0, 1.0, (1.0, 0.1, 0.0))


@pytest.mark.parametrize("p,occ", [  # one point without the occluder and one with it quick
    ([0, 5, 10.8], None), pytest.param([4, 0, 9.5], None, marks=pytest.mark.slow),
    ([-0.5, 0, 0], OCC), pytest.param([1.0, 0.3, 0], OCC, marks=pytest.mark.slow)])
def test_shell_semi_analytic_against_monte_carlo(p, occ):
    mean, se = mc_shell(p, UP, QUAD, occ)
    assert A.shell_irradiance(C, 2.0, p, UP, QUAD, occ) == pytest.approx(mean, abs=5 * se)


def test_shell_semi_analytic_against_dblquad_horizon_cut():
    p = np.array([4.0, 0, 9.5])

    def f(ph, z):
        r = math.sqrt(1 - z * z)
        w = C + 2.0 * np.array([r * math.cos(ph), r * math.sin(ph), z]) - p
        d = np.linalg.norm(w)
        return float(A.attenuation(QUAD, d)) * max(0.0, w[2] / d) / (4 * math.pi)

    # q_z >= 9.5 <=> z >= -0.25: the visible band, integrated directly
    brute = integrate.dblquad(f, -0.25, 1, 0, 2 * math.pi, epsabs=1e-12)[0]
    assert A.shell_irradiance(C, 2.0, p, UP, QUAD) == pytest.approx(brute, rel=1e-9)


def test_shell_is_not_the_lambertian_sphere():
    # the chapter's points have no 1/d² and shine from the far side: a different quantity
    shell = A.shell_irradiance(C, 2.0, [0, 0, 0], UP)
    lamb = A.sphere_lambertian(1.0, 2.0, 10.0, 1.0)
    assert shell == pytest.approx(1 - 4 / 300)
    assert abs(shell - lamb) > 0.5


A1, A2 = np.array([4.0, 0, 0]), np.array([0, 4.0, 0])


@pytest.mark.parametrize("p", [[0, 0, 0], [1, 2, 0], [-3, 0.5, 0]])
def test_window_closed_form_equals_dblquad(p):
    p = np.asarray(p, dtype=float)
    closed = A.window_irradiance_closed((-2 - p[0], 2 - p[0]), (-2 - p[1], 2 - p[1]), 10.0, 16.0)
    assert closed == pytest.approx(A.window_irradiance(C, A1, A2, p, UP), rel=1e-11)
    # occluded: the visible part is x >= x_v on the light plane (the edge is along y)
    m = OCC.plane_normal(p)
    x_v = p[0] + (-m[2] * (10 - p[2])) / m[0]  # m·(q − p) = 0 at z = 10
    occ_closed = A.window_irradiance_closed((max(-2, x_v) - p[0], 2 - p[0]),
                                            (-2 - p[1], 2 - p[1]), 10.0, 16.0)
    assert occ_closed == pytest.approx(A.window_irradiance(C, A1, A2, p, UP, occluder=OCC),
                                       rel=1e-10)


@pytest.mark.parametrize("occ", [None, OCC])
def test_window_against_monte_carlo(occ):
    rng = np.random.default_rng(5)
    m = 2_000_000
    t = np.deg2rad(30)
    a1 = 4 * np.array([math.cos(t), math.sin(t), 0])
    a2 = 4 * np.array([-math.sin(t), math.cos(t), 0])
    p = np.array([0.4, -0.3, 0.0])
    uv = rng.random((m, 2)) - 0.5
    q = C[:, None] + a1[:, None] * uv[:, 0] + a2[:, None] * uv[:, 1]
    w = q - p[:, None]
    d = np.linalg.norm(w, axis=0)
    f = A.attenuation(QUAD, d) * np.maximum(0, w[2] / d)
    if occ is not None:
        f = f * occ.visible(np.repeat(p[:, None], m, 1), q)
    se = f.std() / math.sqrt(m)
    assert A.window_irradiance(C, a1, a2, p, UP, QUAD, occ) == pytest.approx(f.mean(), abs=5 * se)


def test_grid_limit_is_centre_shading_times_visible_fraction():
    p = np.array([0.3, 0.0, 0.0])
    d = np.linalg.norm(C - p)
    shade = float(A.attenuation(QUAD, d)) * 10.0 / d
    assert A.grid_limit(C, A1, A2, p, UP, QUAD) == pytest.approx(shade)
    m = OCC.plane_normal(p)
    x_v = p[0] + (-m[2] * 10) / m[0]
    frac = (2 - x_v) / 4
    assert A.grid_limit(C, A1, A2, p, UP, QUAD, OCC) == pytest.approx(shade * frac, rel=1e-9)


def test_occluder_plane_agrees_with_ray_test():
    rng = np.random.default_rng(0)
    p = np.stack((rng.uniform(-3, 3, 500), rng.uniform(-3, 3, 500), np.zeros(500)))
    q = np.stack((rng.uniform(-3, 3, 500), rng.uniform(-3, 3, 500), rng.uniform(6, 12, 500)))
    vis = OCC.visible(p, q)
    lin = np.array([OCC.plane_normal(p[:, j]) @ (q[:, j] - p[:, j]) >= 0 for j in range(500)])
    assert np.array_equal(vis == 1.0, lin)
    assert 0.2 < vis.mean() < 0.8
