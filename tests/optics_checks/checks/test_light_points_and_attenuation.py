"""light_points_fibonacci, light_points_stratified and render_attenuation_mixed: the
reference passes in both precisions, each control fails exactly its check, peers skip."""

import numpy as np
import pytest

from optics_checks import controls, peers, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import light_points as L

# render_oracle: its random scenes draw C_lin beside C_quad, so the attenuation control
# fails it too (its caught_by says so)
CHECKS = ["lights", "render_attenuation_mixed", "render_attenuation_fit",
          "render_inverse_square_cosine", "render_oracle"]


@pytest.mark.parametrize("impl", [ReferenceAdapter, pytest.param(  # float64 stays quick
    Reference32Adapter, marks=pytest.mark.slow)], ids=lambda c: c.__name__)
def test_reference_passes_in_both_precisions(impl):
    results = run_checks(impl(), CHECKS)
    assert {r.name: r.message for r in results if r.status != "passed"} == {}


@pytest.mark.slow  # four render checks on each control (1-1.6 s each)
@pytest.mark.parametrize("control", controls.LIGHT_POINT_NEGATIVE_CONTROLS
                         + controls.ATTENUATION_NEGATIVE_CONTROLS, ids=lambda c: c.__name__)
def test_control_fails_exactly_its_checks(control):
    results = run_checks(control(), CHECKS)
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    assert all(r.status == "failed" for r in results if r.name in failed)


@pytest.mark.parametrize("ratio", [1.6, 1.618, 1.61803398, 2.0])
def test_fibonacci_ratio_caught_down_to_1e_8(ratio):
    # the smallest detected perturbation: φ off by 1e-8 moves the y steps of n = 1000 by
    # ~4e-6, far above the 6e-12 tolerance
    impl = type("Ratio", (controls.FibonacciWrongRatio,), {"ratio": ratio})()
    (res,) = run_checks(impl, ["light_points_fibonacci"])
    assert res.status == "failed"


def test_any_toroidal_shift_and_order_passes():
    class Shuffled(ReferenceAdapter):
        def light_points(self, n, strategy, seed):
            pts = super().light_points(n, strategy, seed)
            return pts[np.random.default_rng(seed + 7).permutation(n)]

    (res,) = run_checks(Shuffled(), ["light_points_fibonacci"])
    assert res.status == "passed", res.message


def test_one_point_per_cell_is_asserted():
    class TwoInACell(ReferenceAdapter):
        def light_points(self, n, strategy, seed):
            pts = super().light_points(n, strategy, seed)
            if n > 1:
                pts[1] = pts[0] * 0.999
            return pts

    (res,) = run_checks(TwoInACell(), ["light_points_stratified"])
    assert res.status == "failed" and "empty" in res.message


def test_grid_shape_is_the_largest_divisor_below_the_root():
    assert [L.grid_shape(n) for n in (1, 7, 12, 64, 4096)] == [
        (1, 1), (1, 7), (3, 4), (8, 8), (64, 64)]


@pytest.mark.parametrize("peer", [peers.Textbook, peers.PbrtStyle], ids=lambda c: c.__name__)
def test_peers_without_light_points_skip(peer):
    results = run_checks(peer(), ["lights"])
    assert all(r.status == "skipped" and "light_points" in r.message for r in results)


@pytest.mark.parametrize(("w", "caught"), [(0.0, True), (0.7, True), (0.75, False), (1.0, False)])
def test_fibonacci_shift_along_the_diagonal_caught_down_to_w_0_7(w, caught):
    # the smallest detected perturbation of the shift (c, c + w·u): w = 0 is mutant 737 (one
    # draw for both axes); w = 1 is a uniform shift, w = 0.75 passes at 256 seeds
    impl = type("Diagonal", (controls.FibonacciDiagonalShift,), {"w": w})()
    (res,) = run_checks(impl, ["light_points_fibonacci"])
    assert (res.status == "failed") == caught, res.message
    assert caught == ("shift's components are dependent" in res.message)
