"""The sampled area-light point sets of held-out mutants 589, 590 (a window's point set
mirrored across one axis) and 574 (a tube's points taken from the other coordinate of the
unit-square set), read against docs/scene-format.md ("Multi-point sources"): the docs fix
each strategy's family of point sets, not which set a seed gives.

The mutated ``lights/area.py`` is loaded in process (its relative imports resolve against
the real package) and its lights' points are mapped back to the unit square. Findings
(docs/render-checks.md, "Rule coverage", seventh round):

- 574 places, for every strategy, a point set of the documented family (random:
  uniform; stratified: the projection of one jittered point per cell; fibonacci: the
  lattice's other coordinate, a golden-ratio sequence under a random rotation): tested
  equivalent under the protocol as written (the docs do not say which coordinate a tube
  takes).
- 589 and 590 do so for ``random`` and ``stratified``; under ``fibonacci`` they give the
  lattice's mirror image, ((k + ½)/n, frac(−k/φ + c)), which no Cranley–Patterson rotation
  of ((k + ½)/n, frac(k/φ)) gives: not the documented set, so they stay live (no render
  check can see it without knowing the seed's rotation, which is the implementation's).
"""

from __future__ import annotations

import importlib.util
import sys
import types
from unittest import mock

import numpy as np
import pytest
from scipy import stats

from benchmarks import mutation, mutation_render
from reference_tracer.fields import Table
from reference_tracer.lights import base
from reference_tracer.sampling import grid_shape

GOLDEN = (1.0 + 5.0 ** 0.5) / 2.0
MUTANTS = {589: "lights/area.py:220:14", 590: "lights/area.py:220:14",
           574: "lights/area.py:196:47"}
SEEDS = range(40)


def _mutant(mid: int) -> mutation.Mutant:
    (m,) = [m for m in mutation_render.enumerate_mutants() if m.id == mid]
    assert f"{m.file}:{m.line}:{m.col}" == MUTANTS[mid], m  # the --list line of the run
    return m


def _area_module(mid: int | None) -> types.ModuleType:
    """``reference_tracer.lights.area`` with mutant ``mid`` applied (None: the original)."""
    if mid is None:
        from reference_tracer.lights import area
        return area
    src = mutation.mutated_source(_mutant(mid), mutation_render.PACKAGE)
    name = f"reference_tracer.lights._area_mutant_{mid}"
    spec = importlib.util.spec_from_loader(name, loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "reference_tracer.lights"
    sys.modules[name] = mod
    # its classes are a second declaration of the light kinds: keep them out of the registry
    with mock.patch.object(base, "register", lambda *a: None):
        exec(compile(src, f"<mutant {mid}>", "exec"), mod.__dict__)
    return mod


def _window_uv(area, strategy: str, seed: int, n: int = 16) -> np.ndarray:
    """The window's points as unit-square coordinates (n, 2): p = c + (u − ½)A₁ + (w − ½)A₂."""
    a1, a2 = np.array([0.6, 0.0, 0.0]), np.array([0.0, 0.4, 0.0])
    light = area.WindowLight.from_table(Table(
        {"type": "window", "center": [0.0, 0.0, 5.0], "axis1": a1.tolist(),
         "axis2": a2.tolist(), "samples": n, "strategy": strategy, "seed": seed}, "lights[0]"))
    rel = light.points.T - np.array([0.0, 0.0, 5.0])
    return np.stack((rel @ a1 / (a1 @ a1), rel @ a2 / (a2 @ a2)), axis=1) + 0.5


def _tube_u(area, strategy: str, seed: int, n: int = 16) -> np.ndarray:
    a, b = np.array([0.0, 0.0, 5.0]), np.array([1.0, 0.0, 5.0])
    light = area.TubeLight.from_table(Table(
        {"type": "tube", "start": a.tolist(), "end": b.tolist(), "samples": n,
         "strategy": strategy, "seed": seed}, "lights[0]"))
    return (light.points.T - a) @ (b - a)


def _one_per_cell(uv: np.ndarray, a: int, b: int) -> bool:
    cells = np.floor(uv[:, 0] * a).astype(int) * b + np.floor(uv[:, 1] * b).astype(int)
    return sorted(cells) == list(range(a * b))


def _is_rotated_lattice(uv: np.ndarray, generator: float) -> bool:
    """((i + ½)/n + r₁, frac(i·g + r₂)) mod 1, i = 0 … n − 1, for some rotation (r₁, r₂):
    the u-rank k fixes i up to the cyclic offset the rotation r₁ hides; try each."""
    n = len(uv)
    k = np.round((uv[:, 0] - uv[:, 0].min()) * n).astype(int)
    if sorted(k) != list(range(n)):
        return False
    for i0 in range(n):
        r2 = np.mod(uv[:, 1] - np.mod(k + i0, n) * generator, 1.0)
        if np.abs(np.angle(np.exp(2j * np.pi * (r2 - r2[0])))).max() < 1e-9:
            return True
    return False


@pytest.mark.parametrize("mid", [589, 590, 574])
def test_the_mutant_changes_the_points(mid):
    """Not an equivalent by identity: the points move (the image changes within sampling)."""
    orig, mut = _area_module(None), _area_module(mid)
    get = _tube_u if mid == 574 else _window_uv
    assert not np.allclose(get(orig, "stratified", 0), get(mut, "stratified", 0))


@pytest.mark.parametrize("mid", [589, 590])
def test_mirrored_window_sets_are_of_the_documented_random_and_stratified_families(mid):
    mut = _area_module(mid)
    a, b = grid_shape(16)
    pooled = []
    for seed in SEEDS:
        uv = _window_uv(mut, "stratified", seed)
        assert _one_per_cell(uv, a, b)  # one jittered point per cell of the a × b grid
        pooled.append(_window_uv(mut, "random", seed))
    pooled = np.concatenate(pooled)
    for axis in (0, 1):  # area-uniform: each coordinate uniform on [0, 1)
        assert stats.kstest(pooled[:, axis], "uniform").pvalue > 1e-3


@pytest.mark.parametrize("mid", [589, 590])
def test_mirrored_fibonacci_window_is_the_mirror_lattice_not_a_rotation(mid):
    orig, mut = _area_module(None), _area_module(mid)
    for seed in SEEDS:
        assert _is_rotated_lattice(_window_uv(orig, "fibonacci", seed), 1.0 / GOLDEN)
        uv = _window_uv(mut, "fibonacci", seed)
        assert not _is_rotated_lattice(uv, 1.0 / GOLDEN)
        assert _is_rotated_lattice(uv, -1.0 / GOLDEN)


def test_the_tube_on_the_other_coordinate_is_of_every_documented_family():
    orig, mut = _area_module(None), _area_module(574)
    a, b = grid_shape(16)
    pooled = []
    for seed in SEEDS:
        u = _tube_u(mut, "stratified", seed)
        # the projection of one point per cell: a points in each of the b strata
        assert np.array_equal(np.bincount(np.floor(u * b).astype(int), minlength=b),
                              np.full(b, a))
        pooled.append(_tube_u(mut, "random", seed))
        # fibonacci: the lattice's second coordinate, frac(k/φ + r) for one rotation r
        f = _tube_u(mut, "fibonacci", seed)
        r = np.mod(f - np.arange(16) / GOLDEN, 1.0)
        assert np.abs(np.angle(np.exp(2j * np.pi * (r - r[0])))).max() < 1e-9
        assert not np.allclose(np.sort(f), np.sort(_tube_u(orig, "fibonacci", seed)))
    assert stats.kstest(np.concatenate(pooled), "uniform").pvalue > 1e-3
