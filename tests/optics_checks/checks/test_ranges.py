"""Near-special points, scale covariance, batch invariance and asserted promises: the
controls of each class are caught at every size of the defect tried, and the correct
implementations (reference float64 and float32, textbook, pbrt-style, float32 peer) pass."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import cases, controls, peers, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.protocol import ProtocolError, Subject

NEW = ["snell_near_special", "fresnel_near_special", "sampling_jacobian", "intersect_scale",
       "batch", "stability_quadratic"]


def test_approach_is_both_sides_at_every_scale():
    a = cases.approach(1.0)
    assert len(a) == 30 and a[0] == 0.9 and a[1] == 1.1
    assert np.all(a[::2] < 1) and np.all(a[1::2] > 1)
    assert abs(a[-2] - (1 - 1e-15)) < 2e-16 and a[-1] > 1
    assert list(cases.approach(0.0, sides=(1,), exponents=(3, 9))) == [1e-3, 1e-9]
    c, eta = cases.near_special_incidences()
    theta = np.arccos(c[eta == 1.5])
    assert np.any(np.isclose(theta, np.arcsin(1 / 1.5) + 1e-15, rtol=0, atol=1e-16))


def test_near_one_cases_reach_grazing_and_tir_at_eta_just_above_one():
    c, eta = cases.near_special_incidences()
    assert 0.0 in c and 1e-15 in c and np.cos(np.radians(89.99)) in c
    # η = 1 + 1e-7 at 89.99°: η² sin²θ > 1, total internal reflection
    sel = (eta == 1 + 1e-7) & (c == np.cos(np.radians(89.99)))
    assert sel.any() and np.all(eta[sel] ** 2 * (1 - c[sel] ** 2) > 1)


@pytest.fixture(scope="module", params=[ReferenceAdapter, Reference32Adapter, peers.Textbook,
                                        peers.PbrtStyle, controls.Float32Implementation],
                ids=lambda c: c.__name__)
def correct(request):
    with np.errstate(all="ignore"):
        return run_checks(request.param(), NEW)


@pytest.mark.slow
def test_correct_implementations_pass_the_new_checks(correct):
    assert {r.name: r.message for r in correct if not r.ok} == {}
    assert any(r.name == "sampling_jacobian" and r.status == "passed" for r in correct)


def _failed(impl, names):
    with np.errstate(all="ignore"):
        return {r.name for r in run_checks(impl, names) if not r.ok}


@pytest.mark.parametrize("tolerance", [1e-3, 1e-7, 1e-10, 1e-13])
@pytest.mark.slow  # a control per tolerance
def test_index_matched_shortcut_is_caught_at_every_tolerance(tolerance):
    impl = type("Matched", (controls.EtaNearOneMatched,), {"tolerance": tolerance})()
    assert _failed(impl, ["snell_near_special", "fresnel_near_special"]) == {
        "snell_near_special", "fresnel_near_special"}


@pytest.mark.parametrize("sin_snap", [1e-1, 1e-2, 1e-4, 1e-6])
def test_pole_snapping_is_caught_at_every_radius(sin_snap):
    class Snap(ReferenceAdapter):
        def sample_sphere(self, u):
            v = super().sample_sphere(u)
            snap = np.hypot(v[:, 0], v[:, 1]) < sin_snap
            pole = np.stack([0 * v[:, 0], 0 * v[:, 0], np.sign(v[:, 2])], axis=1)
            return np.where(snap[:, None], pole, v)

    (res,) = run_checks(Snap(), ["sampling_jacobian"])
    assert res.status == "failed"


def test_a_hole_at_the_pole_is_caught():
    class Hole(ReferenceAdapter):  # z never above 1 - 1e-9: u₁ < 5e-10 all on one circle
        def sample_sphere(self, u):
            u = np.maximum(np.asarray(u, dtype=np.float64), [5e-10, 0.0])
            return super().sample_sphere(u)

    (res,) = run_checks(Hole(), ["sampling_jacobian"])
    assert res.status == "failed"


@pytest.mark.parametrize("k", [2, 3])
def test_a_k_to_1_warp_is_named(k):
    class Wrap(ReferenceAdapter):
        def sample_sphere(self, u):
            u = np.asarray(u, dtype=np.float64)
            return controls._sphere(1 - 2 * u[:, 0], 2 * np.pi * k * u[:, 1])

    (res,) = run_checks(Wrap(), ["sampling_jacobian"])
    assert res.status == "failed" and f"{k}-to-1 warp" in res.message
    assert "bias" not in res.message


@pytest.mark.parametrize("epsilon", [1e-15, 1e-9, 1e-4, 1e3])
def test_a_fixed_epsilon_of_any_size_fails_at_some_scale(epsilon):
    impl = type("Eps", (controls.FixedEpsilon,), {"epsilon": epsilon})()
    assert "intersect_scale" in _failed(impl, ["intersect_scale"])


def test_scale_table_spans_the_promised_range():
    from optics_checks.checks import intersections as mod

    assert 2.0 ** min(mod.SCALE_EXPONENTS) < 1e-12 and 2.0 ** max(mod.SCALE_EXPONENTS) > 1e12
    rel = np.concatenate([b["t_rel"] for b in mod._scale_table("float64")])
    assert rel.min() == 1e-12 and rel.max() == 1e8
    rel32 = np.concatenate([b["t_rel"] for b in mod._scale_table("float32")])
    assert rel32.max() == 1e2  # float32 cannot place a hit from farther (RESOLVED)


def test_a_batch_wide_branch_in_refract_is_caught():
    class BatchTir(ReferenceAdapter):  # "any row in TIR" decides the clamp for all rows
        def refract(self, d, n, eta):
            t, tir = super().refract(d, n, eta)
            return t, np.full(len(tir), bool(tir.any()))

    assert "batch_refract" in _failed(BatchTir(), ["batch_refract"])


@pytest.mark.slow  # every batch check on a control
def test_batch_invariance_control_fails_only_its_check():
    assert _failed(controls.BatchScaledNormalize(), ["batch", "stability_vectors"]) == {
        "batch_normalize"}


def test_descending_roots_fail_the_promise_and_say_so():
    (res,) = run_checks(controls.UnsortedQuadratic(), ["stability_quadratic"])
    assert res.status == "failed" and "not ascending" in str(res.details)


@pytest.mark.parametrize("bad", [np.zeros((2, 3), complex), np.zeros((2, 3), int),
                                 np.zeros((2, 3), object)], ids=["complex", "int", "object"])
def test_non_float_answers_are_protocol_errors_not_converted(bad):
    class Bad:
        def reflect(self, d, n):
            return bad

    with pytest.raises(ProtocolError, match="real floating-point"):
        Subject(Bad()).reflect(np.zeros((2, 3)), np.zeros((2, 3)))


def test_the_promised_neighbour_distance_is_tested():
    from optics_checks.stability import spawned

    g64, g32 = spawned.promise_gaps(np.dtype("float64")), spawned.promise_gaps(
        np.dtype("float32"))
    assert min(g64) == pytest.approx(2 * 2048 * 2.0**-53) and 1e-8 in g64
    assert g32 == [pytest.approx(2 * 2048 * 2.0**-24)]


@pytest.mark.parametrize("offset", [1e-15, 1e-2])
def test_an_omitted_plane_point_off_the_origin_is_caught(offset):
    # the smallest offset detected is 1e-16 (1.03 x the bound at scale 0.01); 1e-18 passes
    class Off(ReferenceAdapter):
        def intersect(self, shape, origins, directions):
            if shape["shape"] == "plane" and "point" not in shape:
                n = np.asarray(shape["normal"], dtype=np.float64)
                shape = {**shape, "point": (offset * n / np.linalg.norm(n)).tolist()}
            return super().intersect(shape, origins, directions)

    assert _failed(Off(), ["intersect_random_rays"]) == {"intersect_random_rays"}


def test_rays_exactly_along_a_flat_normal_are_drawn_and_hit():
    from optics_checks.checks import intersections as mod

    along = [b for b in mod._table("float64")
             if b["shape"]["shape"] in ("plane", "disk", "rectangle")
             and np.all(np.abs(b["d"] @ np.array([0.0, 0.0, 1.0])) == 1.0)]
    assert {b["shape"]["shape"] for b in along} == {"plane", "disk", "rectangle"}
    assert all(np.isfinite(b["t"]).all() for b in along)  # every one a hit, both signs
    assert any("point" not in b["shape"] for b in mod._table("float64"))


def test_rays_with_an_exact_zero_along_an_axis_or_a_face_are_drawn():
    """The aligned set: d·â = 0 for the cylinder, d·f̂ = 0 for the half-cylinder, and
    A = |d⊥|² − k²(d·û)² = 0 for the cone, each exactly, at every scale and in both
    dtypes, with hits and misses (the rays on either side of what the zero decides)."""
    from optics_checks.checks import intersections as mod

    for dt in ("float64", "float32"):
        rows = [b for b in mod._table(dt) if len(b["t"]) == mod.ALIGNED_RAYS]
        assert {b["shape"]["shape"] for b in rows} == {"cylinder", "half_cylinder", "cone"}
        assert len(rows) == 3 * len(mod.SCALES)
        for b in rows:
            d = b["d"].astype(np.float64)
            if b["shape"]["shape"] == "cylinder":
                assert np.all(d[:, 2] == 0.0)
            elif b["shape"]["shape"] == "half_cylinder":
                assert np.all(d @ np.asarray(b["shape"]["flat_normal"]) == 0.0)
            else:
                assert np.all(np.abs(d[:, 2]) == np.hypot(d[:, 0], d[:, 1]))  # k = 1
            hit = np.isfinite(b["t"])
            assert hit.any() and not hit.all()


@pytest.mark.parametrize("control", [controls.CylinderPerpendicularInSlab,
                                     controls.HalfCylinderCutIgnoredWhenParallel])
def test_exact_zero_defects_pass_without_the_aligned_rays(control, monkeypatch):
    """Those two controls are caught only by the aligned rays: with them removed from the
    table, intersect_random_rays passes them (the rays are needed, not decoration)."""
    _caught_only_through(control, "_aligned", monkeypatch)


def _caught_only_through(control, rays: str, monkeypatch) -> None:
    """``control`` fails intersect_random_rays, and passes it once the table's ray set
    ``rays`` (a function of the intersections module) draws nothing."""
    from optics_checks.checks import intersections as mod

    assert _failed(control(), ["intersect_random_rays"]) == {"intersect_random_rays"}
    monkeypatch.setattr(mod, rays, lambda s, rng: [])
    mod._table.cache_clear()
    try:
        assert _failed(control(), ["intersect_random_rays"]) == set()
    finally:
        monkeypatch.undo()
        mod._table.cache_clear()


def test_rays_exactly_along_an_open_tube_axis_are_drawn_and_needed(monkeypatch):
    """The axial set: an open tube of axis ẑ, rays along ±ẑ exactly, inside and outside it,
    every one a miss, at every scale and in both dtypes; OpenTubeAxialRoot (mutant 128's
    false root at the midpoint) fails only through them."""
    from optics_checks.checks import intersections as mod

    for dt in ("float64", "float32"):
        rows = [b for b in mod._table(dt) if len(b["t"]) == mod.AXIAL_RAYS]
        assert len(rows) == len(mod.SCALES)
        for b in rows:
            assert b["shape"]["shape"] == "cylinder" and b["shape"]["capped"] is False
            d = b["d"].astype(np.float64)
            assert np.all(d[:, :2] == 0.0) and np.all(np.abs(d[:, 2]) == 1.0)
            assert not np.isfinite(b["t"]).any()
    _caught_only_through(controls.OpenTubeAxialRoot, "_axial", monkeypatch)
