"""shadow_segments: the protocol's ``occluded`` against the exact segment, its controls,
its peers and its oracle."""

import numpy as np
import pytest
from mpmath import mp

from optics_checks import controls, peers, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import shadow_segments as S
from optics_checks.exact import vec, vunit
from optics_checks.protocol import ProtocolError, Subject
from optics_checks.shapes import crossings


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter],
                         ids=lambda c: c.__name__)
@pytest.mark.slow  # the mpmath crossings of every segment
def test_reference_passes_in_both_precisions(impl):
    (res,) = run_checks(impl(), ["shadow_segments"])
    assert res.status == "passed", res.message
    assert res.cases > 500  # most segments are judged (few are near an end or a tangency)


#: Controls slow here: three that a quick test of their own also runs against
#: shadow_segments (the plane cull, the half-cylinder stretch, the torus slab, each at
#: several sizes), and the second torus-pieces control (TorusPiecesHighest stays quick).
_SLOW_HERE = (controls.PlaneCullAbsolute, controls.HalfCylinderCapsBeyond,
              controls.TorusSlabBelowTheTop, controls.TorusPiecesNearEndHeight)


@pytest.mark.parametrize("control", [
    pytest.param(c, marks=pytest.mark.slow) if c in _SLOW_HERE else c
    for c in controls.SHADOW_NEGATIVE_CONTROLS] + [
    pytest.param(c, marks=pytest.mark.slow)  # the margin controls: ~0.7-1 s each
    for c in controls.TORUS_MARGIN_NEGATIVE_CONTROLS], ids=lambda c: c.__name__)
def test_shadow_control_fails_exactly_its_checks(control):
    with np.errstate(all="ignore"):
        results = run_checks(control(), ["shadows", "intersections", "batch_intersect"])
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)


@pytest.mark.parametrize("threshold", [1e-5, 1e-2, 1.0, 100.0])
def test_plane_cull_caught_at_every_fixed_distance(threshold):
    # the smallest detected perturbation: points 1e-6 scene units behind the plane
    impl = type("Cull", (controls.PlaneCullAbsolute,), {"threshold": threshold})()
    (res,) = run_checks(impl, ["shadow_segments"])
    assert res.status == "failed"
    assert res.counterexample["shape"]["shape"] == "plane"
    assert res.counterexample["exact"] and not res.counterexample["occluded"]


@pytest.mark.parametrize("peer", [peers.Textbook, peers.PbrtStyle], ids=lambda c: c.__name__)
def test_peers_without_the_query_skip_with_the_reason(peer):
    (res,) = run_checks(peer(), ["shadow_segments"])
    assert res.status == "skipped" and "occluded" in res.message


def test_a_non_boolean_answer_is_a_protocol_error():
    class IntAnswer(ReferenceAdapter):
        def occluded(self, shapes, points, ends, light):
            return super().occluded(shapes, points, ends, light).astype(int)

    b = S._table("float64")[0]
    with pytest.raises(ProtocolError, match="occluded: expected bool"):
        Subject(IntAnswer()).occluded([b["shape"]], b["p"], b["q"], b["light"])


def test_plane_verdicts_follow_the_sign_rule():
    # an independent closed form: the open segment crosses the plane iff its ends lie
    # strictly on opposite sides
    for b in S._table("float64"):
        if b["shape"]["shape"] != "plane":
            continue
        n = np.asarray(b["shape"]["normal"]) / np.linalg.norm(b["shape"]["normal"])
        off = n @ np.asarray(b["shape"]["point"])
        sp, sq = b["p"] @ n - off, b["q"] @ n - off
        for v, a, c in zip(b["verdict"], sp, sq, strict=True):
            if v is not None:
                assert v == (a * c < 0)


def test_torus_fast_oracle_agrees_with_the_polyroots_crossings():
    rng = np.random.default_rng(5)
    shape = {"shape": "torus", "center": [0.1, 0.2, 0.3], "axis": [0.0, 0.6, 0.8],
             "major_radius": 1.0, "minor_radius": 0.3}
    with mp.workdps(S.DPS):
        for _ in range(12):
            o = vec(rng.uniform(-1.5, 1.5, 3).tolist())
            d = vunit(vec(rng.normal(size=3).tolist()))
            fast, tangent = S._torus_crossings(shape, o, d, 1e-12, 2.0)
            slow = sorted(float(t) for t, _ in crossings(shape, o, d))
            assert not tangent
            assert np.allclose(sorted(float(t) for t in fast), slow, rtol=0, atol=1e-12)


@pytest.mark.parametrize("stretch", [3e-4, 1e-2, 2.0])
def test_half_cylinder_inside_test_past_a_cap_is_caught(stretch):
    # the smallest detected stretch of the half-height is 3e-4 (2e-4 passes: the
    # nearest points lie 1e-4·s and more beyond a cap, 0.45·s from the midpoint);
    # 2.0 is the size of the triage's live mutant 1510 (0.5 → 1.5)
    impl = type("Long", (controls.HalfCylinderCapsBeyond,), {"stretch": stretch})()
    (res,) = run_checks(impl, ["shadow_segments"])
    assert res.status == "failed"
    assert res.counterexample["shape"]["shape"] == "half_cylinder"
    assert res.counterexample["occluded"] and not res.counterexample["exact"]


@pytest.mark.parametrize("dtype", ["float64", pytest.param("float32", marks=pytest.mark.slow)])
def test_half_cylinder_face_verdicts_follow_the_half_space_rule(dtype):
    # an independent closed form: both ends strictly beyond a cap's plane or the flat
    # face's plane put the open segment in a half-space the solid does not reach (clear)
    judged = 0
    for b in S._table(dtype):
        shp = b["shape"]
        if shp["shape"] != "half_cylinder":
            continue
        base, top, f = (np.asarray(shp[k]) for k in ("base", "top", "flat_normal"))
        h = np.linalg.norm(top - base)
        z = [(e - base) @ ((top - base) / h) for e in (b["p"], b["q"])]
        y = [(e - base) @ f for e in (b["p"], b["q"])]
        beyond = ((z[0] > h) & (z[1] > h)) | ((z[0] < 0) & (z[1] < 0)) | ((y[0] > 0) & (y[1] > 0))
        for v, out in zip(b["verdict"], beyond, strict=True):
            if out and v is not None:
                assert v is False
                judged += 1
    assert judged >= (100 if dtype == "float64" else 40)


@pytest.mark.parametrize("delta", [1e-7, 1e-6, 1e-2])
def test_torus_slab_narrower_than_the_tube_is_caught(delta):
    # the smallest detected narrowing is 1e-7 of r (5e-8 passes: the top chords pass
    # 1e-7·r and 3e-7·r under the tube's top); 1e-6 is the census's mutant 1769's size
    impl = type("Low", (controls.TorusSlabBelowTheTop,), {"delta": delta})()
    (res,) = run_checks(impl, ["shadow_segments"])
    assert res.status == "failed"
    assert res.counterexample["shape"]["shape"] == "torus"
    assert not res.counterexample["occluded"] and res.counterexample["exact"]


def test_torus_top_chords_cross_under_the_top_and_miss_over_it():
    from optics_checks.checks import shadow_segments as mod

    shape, p, q, _, _ = mod._torus_top_chords(1.0)
    got = [mod._exact(shape, p[i], q[i], 1e-13, 4.0) for i in range(len(p))]
    # per gap and angle: the chord at r(1 − g) (blocked), then its twin at r(1 + g) (clear)
    assert got == [True, False] * (len(p) // 2)


@pytest.mark.slow  # eight control runs of the shadow group
@pytest.mark.parametrize(("control", "caught", "passes"), [
    # the smallest detected sizes (the aimed margin cases, twelfth stop): the end's
    # threshold r − 0.1·margin (0.05 passes), 0.2·sure past the wall (0.1 passes), the
    # slab's allowance 0.6·2 fuzz off (half of it off leaves rz = r + sure: sound), the
    # tangent's rise tripled (doubled passes)
    (controls.TorusEndOutsideBelowTheSurface, 0.1, 0.05),
    (controls.TorusWallMarginAdded, 0.2, 0.1),
    (controls.TorusSlabWithoutRounding, 0.6, 0.5),
    (controls.TorusHoleRiseScaled, 2.0, 1.0)], ids=lambda c: getattr(c, "__name__", str(c)))
def test_torus_margin_controls_smallest_detected(control, caught, passes):
    for k, status in ((caught, "failed"), (passes, "passed")):
        with np.errstate(all="ignore"):
            (res,) = run_checks(type("K", (control,), {"k": k})(), ["shadow_segments"])
        assert res.status == status, (k, res.message)
    assert res.counterexample is None or res.counterexample["shape"]["shape"] == "torus"


def test_torus_margin_cases_verdicts():
    # the oracle on the aimed cases, at scale 1: tube ends clear; wall ends blocked (beyond
    # the wall) then clear (before it); hole exits and far chords blocked
    from optics_checks.checks import shadow_segments as mod

    u = np.finfo(np.float64).eps / 2
    want = {"_torus_tube_ends": [False] * 8, "_torus_wall_ends": [True, False] * 8,
            "_torus_hole_exits": [True] * 6, "_torus_far_chords": [True] * 6}
    for name, expected in want.items():
        shape, p, q, _, _ = getattr(mod, name)(1.0)
        size = max(float(np.abs(p).max()), float(np.abs(q).max()), 1.35)
        got = [mod._exact(shape, p[i], q[i], mod.FREE_ULPS * u * size, size)
               for i in range(len(p))]
        assert got == expected, name
