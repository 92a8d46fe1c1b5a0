"""intersect_random_rays' exact rectangle edges (vecs24, twelfth stop): rays along ±x̂
through the edges and corners of a binary-exact rectangle are hits (the format's closed
parallelogram), rays 2⁻¹² edge lengths outside are misses."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import intersections
from reference_tracer.shapes import rectangle

FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "roots", "intersections", "batch",
                  "stability_quadratic", "stability_quartic"]


@pytest.mark.slow  # a control through every function-level group
def test_open_edges_control_fails_exactly_intersect_random_rays():
    with np.errstate(all="ignore"):
        res = run_checks(controls.RectangleOpenEdges(), FUNCTION_LEVEL)
    failed = {r.name for r in res if not r.ok}
    assert failed == controls.RectangleOpenEdges.caught_by
    (r,) = [r for r in res if r.name == "intersect_random_rays"]
    assert r.status == "failed" and r.counterexample["shape"] == "rectangle"


@pytest.mark.parametrize("dtype", [np.float64, pytest.param(np.float32, marks=pytest.mark.slow)])
def test_the_edge_rays_are_binary_exact_and_the_reference_passes(dtype):
    for s in intersections.SCALES:
        ((shape, o, d),) = intersections._rectangle_edges(s)
        for a in (o, d, *(np.asarray(shape[f]) for f in ("corner", "edge1", "edge2"))):
            assert np.array_equal(np.asarray(a, dtype), a)
    (r,) = run_checks(ReferenceAdapter(dtype), ["intersect_random_rays"])
    assert r.status == "passed", r.message


@pytest.mark.parametrize("mid", (1577, 1579, 1583))
def test_the_open_edge_mutants_fail(mid, monkeypatch):
    m = {m.id: m for m in M.enumerate_mutants()}[mid]
    mod = S._module(m, f"rectangle_r18_{mid}", "reference_tracer.shapes")
    monkeypatch.setattr(rectangle.Rectangle, "roots", mod.Rectangle.roots)
    with np.errstate(all="ignore"):
        (r,) = run_checks(ReferenceAdapter(), ["intersect_random_rays"])
    assert r.status == "failed" and r.counterexample["shape"] == "rectangle"
    ex = r.counterexample
    assert np.isinf(float(ex["t"])) and np.isfinite(float(ex["t_exact"]))  # an edge missed
