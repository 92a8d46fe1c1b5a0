"""Hypothesis properties drawn from the hard regions, against mpmath or exact invariants.

Near-critical bands (1e-12..1e-2 rad either side of θc), grazing incidence, sphere limbs
and far origins (1e3..1e8 away). The reference adapter must stay within the same
condition-aware bounds the catalogue uses; examples are few (mpmath is slow).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from optics_checks import strategies as st_o
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.shapes import nearest
from optics_checks.stability import oracle as O

REF = ReferenceAdapter()
U = 2.0**-53
FEW = settings(max_examples=25, deadline=None)


@FEW
@given(st.sampled_from([1.0001, 1.333, 1.5, 2.42, 4.0]).flatmap(
    lambda eta: st.tuples(st.just(eta), st_o.incident_directions("near_critical", eta))))
def test_near_critical_refraction_is_condition_aware(case):
    eta, (d, n) = case
    ex = O.refract(d, n, eta)
    t, tir = REF.refract(d[None], n[None], eta)
    band = 8 * U * (1 + eta * eta)
    if abs(ex["k"]) <= band:
        return
    assert bool(tir[0]) == (ex["k"] < 0)
    if ex["k"] > 0:
        ct = abs(float(np.dot(t[0], n)))
        # relative error of cos θt ≤ C·u·(1 + η²)/cos²θt
        assert abs(ct - ex["cos_t"]) / ex["cos_t"] <= 16 * U * (1 + eta * eta) / ex["cos_t"] ** 2


@FEW
@given(st_o.incident_directions("grazing", 1 / 1.5), st.sampled_from([1 / 1.5, 1 / 2.42, 0.25]))
def test_grazing_refraction_from_the_less_dense_side_never_tirs(dn, eta):
    d, n = dn
    ex = O.refract(d, n, eta)
    t, tir = REF.refract(d[None], n[None], eta)
    assert not tir[0]
    assert np.max(np.abs(t[0] - ex["t"])) <= 16 * U * (1 + eta + (1 + eta**2) / ex["cos_t"])


@FEW
@given(st.floats(3.0, 8.0), st.floats(-1.0, 1.0), st_o.unit_vectors(), st.floats(0.0, 6.28))
def test_far_sphere_hits_match_the_oracle(log_dist, impact, axis, phi):
    """A sphere 1e3..1e8 away, impact parameter |h| < r: hit, with t to C·u·(t + D)·κ."""
    r, c = 0.5, np.array([1.0, -2.0, 0.5])
    e1 = np.cross(axis, [1.0, 0, 0] if abs(axis[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    h = 0.9 * r * impact
    o = c - 10**log_dist * axis + h * (math.cos(phi) * e1 + math.sin(phi) * e2)
    shape = {"shape": "sphere", "center": c.tolist(), "radius": r}
    t_ex, cos = nearest([shape], o, axis)
    t = REF.intersect(shape, o[None], axis[None])[0]
    assert math.isfinite(t_ex) and math.isfinite(t)
    assert abs(t - t_ex) <= 16 * U * (t_ex + np.linalg.norm(o - c)) * (1 + 1 / cos)


@FEW
@given(st.floats(-12.0, -2.0), st.sampled_from([-1.0, 1.0]), st.floats(0.0, 2.0))
def test_sphere_limb_hit_or_miss_is_decided_correctly(log_gap, side, log_dist):
    """Rays passing 1e-12..1e-2 (relative) inside or outside the limb: hit iff inside."""
    r, dist = 1.0, 10**log_dist
    h = r * (1 + side * 10**log_gap)
    o, d = np.array([-dist - 2.0, h, 0.0]), np.array([1.0, 0.0, 0.0])
    shape = {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": r}
    t_ex, cos = nearest([shape], o, d)
    t = REF.intersect(shape, o[None], d[None])[0]
    if abs(h - r) <= 16 * U * np.linalg.norm(o):
        return
    assert math.isfinite(t) == math.isfinite(t_ex)
    if math.isfinite(t_ex):
        assert abs(t - t_ex) <= 16 * U * (t_ex + np.linalg.norm(o)) * (1 + 1 / cos)


@FEW
@given(st.floats(-8.0, 8.0), st.floats(-1.0, 3.0), st_o.unit_vectors(), st_o.unit_vectors(),
       st.floats(-6.0, -1.0))
def test_spawned_rays_leaving_a_sphere_never_rehit(log_s, log_c, where, n_dir, log_el):
    """Exact invariant (convexity): a ray leaving a sphere outward, even at 1e-6 rad
    elevation, meets it no more — from scale 1e-8 to 1e8 under translations."""
    s = 10.0**log_s
    c = s * 10**log_c * n_dir
    p_exact = c + s * where  # float rounding of an exact surface point is within ulps
    tg = np.cross(where, [1.0, 0, 0] if abs(where[0]) < 0.9 else [0, 1.0, 0])
    tg /= np.linalg.norm(tg)
    el = 10**log_el
    d = math.sin(el) * where + math.cos(el) * tg
    shape = {"shape": "sphere", "center": c.tolist(), "radius": s}
    assert REF.intersect_spawned([shape], 0, p_exact[None], d[None])[0] == math.inf
