"""intersect_random_rays's exact-boundary rays, rays over a cone's apex and refused shapes
(optics_checks/checks/intersections.py ``_edges``, ``_over_apex``, ``_refused_shapes``;
docs/function-checks.md §2 and §4, twelfth stop), and the controls only they catch."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import intersections as mod


def _failed(impl) -> set[str]:
    with np.errstate(all="ignore"):
        return {r.name for r in run_checks(impl, ["intersect_random_rays"]) if not r.ok}


def test_edge_rays_are_exact_axis_rays_in_every_dtype():
    """Every coordinate is a short dyadic number (the same in float32 and float64), every
    direction a signed coordinate axis, and the rows are drawn at the three scales."""
    for s in mod.EDGE_SCALES:
        for shape, o, d in mod._edges(s):
            for v in [o, d] + [np.asarray(x, float) for x in shape.values()
                               if isinstance(x, list)]:
                assert np.array_equal(np.asarray(v, np.float32).astype(float), v)
                assert np.array_equal(v * 2.0 ** 12 / s, np.round(v * 2.0 ** 12 / s)) or v is d
            assert np.all(np.sort(np.abs(d), axis=1) == [0.0, 0.0, 1.0])


def test_box_rays_lie_in_face_planes_and_the_exact_answers_are_the_closed_box():
    """Each box ray has a zero direction component along which its origin is on a face's
    plane; the oracle's nearest crossing is the face reached (t = distance, a hit), and the
    two beside the face miss."""
    for s in mod.EDGE_SCALES:
        shape, o, d = next(r for r in mod._edges(s) if r[0]["shape"] == "box")
        c, h = np.asarray(shape["center"]), np.asarray(shape["size"]) / 2
        on = (d == 0.0) & ((o == c - h) | (o == c + h))
        assert on.any(axis=1).all()
        b = next(b for b in mod._table("float64")
                 if b.get("set") == "edges" and b["shape"] == shape and b["scale"] == s)
        assert np.isfinite(b["t"]).sum() == 6 and not np.isfinite(b["t"][-2:]).any()
        assert np.array_equal(b["t"][:6], np.array([1.0, 0.5, 0.75, 2.0, 1.0, 2.0]) * s)


def test_touch_rows_are_one_point_hits():
    """The tangent and apex rays touch their solid at one point: the reference's two roots
    are equal there, and the oracle reports that point (cos 0 at a tangency)."""
    ref = ReferenceAdapter()
    n = 0
    for s in mod.EDGE_SCALES:
        for shape, o, d in mod._edges(s):
            if shape["shape"] == "box" or not shape.get("capped", True):
                continue
            r = ref._shape(shape).roots(o.T, d.T)
            touch = np.isfinite(r[0]) & (r[0] == r[1])
            n += int(touch.sum())
    assert n == 4 * len(mod.EDGE_SCALES)  # the wall and half-cylinder tangents, two apex rays


def test_over_apex_rays_cross_the_mirror_nappe_and_miss():
    """|d·û| is of rounding size (both signs drawn), the point of each line nearest the apex
    lies beyond it, and every ray is a miss in both dtypes."""
    for s in mod.SCALES:
        rows = mod._over_apex(s, np.random.default_rng((20261225, 27, mod.SCALES.index(s))))
        assert len(rows) == 2
        signs = set()
        for shape, o, d in rows:
            a, b = np.asarray(shape["apex"]), np.asarray(shape["base"])
            u = (b - a) / np.linalg.norm(b - a)
            assert np.all(np.abs(d @ u) < 1e-15)
            signs |= set(np.sign(d @ u))
            oa = o - a
            foot = oa - np.sum(oa * d, axis=1, keepdims=True) * d
            assert np.all(foot @ u < 0)
        assert {-1.0, 1.0} <= signs
    for dt in ("float64", "float32"):
        over = [b for b in mod._table(dt) if b.get("set") == "over_apex"]
        assert len(over) == 2 * len(mod.SCALES)
        assert not any(np.isfinite(b["t"]).any() for b in over)


def test_refused_shapes_are_refused_and_the_accepted_answered():
    ref = ReferenceAdapter()
    o, d = np.array([[0.3, -0.2, -2.0]]), np.array([[0.0, 0.0, 1.0]])
    rows = mod._refused_shapes()
    assert sum(r for _, r in rows) == 9 and len(rows) == 11
    for shape, refuse in rows:
        if refuse:
            with pytest.raises(ValueError):
                ref.intersect(shape, o, d)
        else:
            assert np.isfinite(ref.intersect(shape, o, d)).all()


@pytest.mark.slow  # four controls, each run with and without its rows
@pytest.mark.parametrize("control, rays", [
    (controls.BoxFacePlaneOutside, "_edges"), (controls.SolidTouchMissed, "_edges"),
    (controls.ConeMirrorChordHit, "_over_apex"), (controls.ZeroHeightAnswered, "_refused_shapes")])
def test_controls_are_caught_only_through_these_rows(control, rays, monkeypatch):
    """Each control fails intersect_random_rays, and passes it once its rows are gone."""
    assert _failed(control()) == {"intersect_random_rays"}
    monkeypatch.setattr(mod, rays, lambda *a: [])
    mod._table.cache_clear()
    try:
        assert _failed(control()) == set()
    finally:
        monkeypatch.undo()
        mod._table.cache_clear()


def test_mitsuba_adapter_refuses_a_zero_height_cylinder():
    """The Mitsuba adapter translates the format: a zero-height cylinder is refused as the
    format says (Mitsuba itself would answer a miss)."""
    pytest.importorskip("mitsuba")
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    o, d = np.array([[0.3, -0.2, -2.0]]), np.array([[0.0, 0.0, 1.0]])
    for shape, _ in mod._refused_shapes():
        if shape["shape"] == "cylinder":
            with pytest.raises(ValueError, match="top must differ from base"):
                MitsubaAdapter().intersect(shape, o, d)
