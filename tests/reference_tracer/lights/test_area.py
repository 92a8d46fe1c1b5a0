"""Multi-point lights (docs/chapter-formulas.md §10) and POV-Ray's area-light grid
(docs/povray-semantics.md §4)."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.fields import SceneError, Table
from reference_tracer.lights.area import SphereLight, TubeLight, WindowLight
from reference_tracer.lights.point import PointLight
from reference_tracer.sampling import grid_shape, povray_grid_weights, square_points


def _sphere(**kw):
    t = {"center": [0, 0, 10], "radius": 2.0, "samples": 100, "attenuation": [1, 0, 0.005],
         **kw}
    return SphereLight.from_table(Table(t, "lights[0]"))


def _irradiance(light, p, n):
    """Σ factor·max(0, N·L̂) over the light's points, no occluders."""
    m = p.shape[1]
    total = np.zeros(m)
    for ill in light.illuminate(p):
        assert ill.wi.shape[1:] == ill.factor.shape and ill.factor.shape[1] == m  # (k, M)
        cos = np.maximum(0.0, (n[:, None, :] * ill.wi).sum(axis=0))
        total += (ill.factor * cos).sum(axis=0)
    return total


@pytest.mark.parametrize("strategy", ["random", "stratified", "fibonacci"])
def test_multipoint_average_converges_to_point_light_far_away(strategy):
    # docs/chapter-formulas.md §10: a fully visible N-point source equals one point light at the
    # points' centroid for distant receivers; 1000 away the relative difference is
    # O((R/d)^2) = 4e-6 (a random set's centroid is off the centre by ~R/sqrt(N)).
    light = _sphere(strategy=strategy, attenuation=[1, 0, 0])
    centroid = light.points.mean(axis=1).tolist()
    point = PointLight.from_table(Table({"position": centroid}, "lights[1]"))
    p = np.array([[0.0, 300.0], [0.0, -200.0], [-990.0, -990.0]])
    n = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]])
    np.testing.assert_allclose(_irradiance(light, p, n), _irradiance(point, p, n), rtol=2e-5)


def test_multipoint_weights_sum_to_one_light():
    light = _sphere(samples=37, strategy="random", attenuation=[1, 0, 0])
    p = np.zeros((3, 1))
    ills = list(light.illuminate(p))
    assert sum(ill.wi.shape[1] for ill in ills) == 37
    assert sum(ill.factor.sum() for ill in ills) == pytest.approx(1.0, rel=1e-14)


def test_same_seed_same_points_other_seed_other_points():
    a, b, c = _sphere(seed=3), _sphere(seed=3), _sphere(seed=4)
    assert np.array_equal(a.points, b.points)
    assert not np.array_equal(a.points, c.points)


def test_points_lie_on_the_sphere():
    for s in ["random", "stratified", "fibonacci", "seed-naive"]:
        light = _sphere(strategy=s, samples=50)
        r = np.linalg.norm(light.points - np.array([[0], [0], [10]]), axis=0)
        np.testing.assert_allclose(r, 2.0, rtol=1e-14)


def test_seed_naive_bunches_points_at_the_poles():
    # docs/chapter-formulas.md §10.1: 28.7 % of θ-uniform points within |z| > 0.9 R, 10 % if
    # uniform.
    naive = _sphere(strategy="seed-naive", samples=20000)
    uniform = _sphere(strategy="random", samples=20000)
    cap = lambda lt: np.mean(np.abs(lt.points[2] - 10.0) > 1.8)  # noqa: E731
    assert cap(naive) == pytest.approx(0.287, abs=0.01)
    assert cap(uniform) == pytest.approx(0.10, abs=0.01)


def test_stratified_has_one_point_per_cell():
    pts = square_points(24, "stratified", np.random.default_rng(0))
    a, b = grid_shape(24)
    cells = set(zip((pts[:, 0] * a).astype(int), (pts[:, 1] * b).astype(int), strict=True))
    assert len(cells) == 24 and (a, b) == (4, 6)


@pytest.mark.parametrize("n, expected", [
    (2, [1, 1]), (3, [0.75, 1.5, 0.75]), (4, [1, 1, 1, 1]), (5, [0.625, 1.25, 1.25, 1.25, 0.625]),
    (8, [1] * 8), (10, [0.625, 1.25, 1.25, 1.25, 0.625, 0.625, 1.25, 1.25, 1.25, 0.625]),
])
def test_povray_grid_weights_match_semantics_table(n, expected):
    np.testing.assert_allclose(povray_grid_weights(n) * n, expected, rtol=1e-15)


def test_grid_window_spans_full_axes_and_shades_from_centre():
    t = Table({"center": [0, 0, 6], "axis1": [2, 0, 0], "axis2": [0, 2, 0], "strategy": "grid",
               "grid": [3, 3]}, "lights[0]")
    light = WindowLight.from_table(t)
    assert light.points.shape == (3, 9)
    assert light.points[0].min() == -1.0 and light.points[0].max() == 1.0
    ills = list(light.illuminate(np.zeros((3, 1))))
    assert len(ills) == 1 and sum(t.wi.shape[1] for t in ills[0].shadows) == 9
    assert all(t.wi.shape[2:] == (1, 1) for t in ills[0].shadows)  # (3, R, k=1, M=1)
    np.testing.assert_allclose(ills[0].wi[:, 0, 0], [0, 0, 1])
    assert sum(t.weight.sum() for t in ills[0].shadows) == pytest.approx(1.0)


def test_tube_points_lie_on_the_segment():
    t = Table({"start": [0, 0, 0], "end": [4, 0, 0], "samples": 10, "strategy": "random"},
              "lights[0]")
    pts = TubeLight.from_table(t).points
    assert np.all((pts[0] >= 0) & (pts[0] <= 4)) and np.all(pts[1:] == 0)


@pytest.mark.parametrize("cls, table, message", [
    (SphereLight, {"center": [0, 0, 0], "radius": 1, "strategy": "grid"}, "'grid' is POV-Ray's"),
    (TubeLight, {"start": [0, 0, 0], "end": [1, 0, 0], "strategy": "seed-naive"},
     "sphere recipe"),
    (WindowLight, {"center": [0, 0, 0], "axis1": [1, 0, 0], "axis2": [2, 0, 0]},
     "axis2 must not be parallel"),
    (WindowLight, {"center": [0, 0, 0], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
                   "strategy": "grid", "grid": [0, 2]}, "grid must be two integers"),
    (SphereLight, {"center": [0, 0, 0], "radius": 1, "samples": 0}, "samples must be >= 1"),
])
def test_area_light_errors_name_the_field(cls, table, message):
    with pytest.raises(SceneError, match=message):
        cls.from_table(Table(table, "lights[2]"))
