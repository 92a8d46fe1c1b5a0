"""PixelSums: a pixel's sum is exact, so its bits do not depend on the order or grouping of
the terms, and it is the exact sum rounded once (to nearest-even) in the render's dtype."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer.pixel_sums import PixelSums

N_PIX = 3

finite64 = st.floats(allow_nan=False, allow_infinity=False, width=64)
magnitudes = st.builds(lambda m, e, s: s * m * 10.0 ** e, st.floats(1.0, 10.0),
                       st.integers(-300, 300), st.sampled_from([-1.0, 1.0]))
tiny = st.floats(-1e-300, 1e-300, allow_nan=False, allow_infinity=False)  # subnormals too
special = st.sampled_from([0.0, -0.0, math.inf, -math.inf, math.nan, 5e-324, -5e-324])
terms64 = st.one_of(finite64, magnitudes, tiny, special)


@st.composite
def cases(draw, terms=terms64, width=64):
    """Terms (3, M), their pixels (M,), a permutation and cut points of it."""
    m = draw(st.integers(1, 24))
    elements = terms if width == 64 else st.floats(width=32, allow_nan=False)
    values = np.array(draw(st.lists(elements, min_size=3 * m, max_size=3 * m)),
                      dtype=np.float64).reshape(3, m)
    pixels = np.array(draw(st.lists(st.integers(0, N_PIX - 1), min_size=m, max_size=m)))
    perm = np.array(draw(st.permutations(range(m))))
    cuts = sorted(draw(st.lists(st.integers(0, m), max_size=4)))
    return values, pixels, perm, cuts


def summed(values, pixels, dtype=np.float64, order=None, cuts=(), carry_at=None):
    ps = PixelSums(N_PIX, dtype)
    if carry_at is not None:
        ps.carry_at = carry_at
    order = np.arange(pixels.size) if order is None else order
    for part in np.split(order, list(cuts)):
        ps.add(pixels[part], values[:, part].astype(dtype))
    return ps.total()


def ieee_set_sum(terms: list[float]) -> float | None:
    """The IEEE sum of terms with a non-finite member (order-free), else None."""
    if any(math.isnan(t) for t in terms) or (math.inf in terms and -math.inf in terms):
        return math.nan
    if math.inf in terms or -math.inf in terms:
        return math.inf if math.inf in terms else -math.inf
    return None


def nearest(exact: Fraction, got: float, dtype) -> bool:
    """Is ``got`` the float of ``dtype`` nearest ``exact``, ties to even?"""
    g = dtype(got)
    if math.isinf(g):
        big = np.finfo(dtype).max
        ulp_top = Fraction(float(big) - float(np.nextafter(big, dtype(0))))
        return abs(exact) >= Fraction(float(big)) + ulp_top / 2 and (g > 0) == (exact > 0)
    err = abs(exact - Fraction(float(g)))
    with np.errstate(over="ignore"):
        neighbours = (np.nextafter(g, dtype(np.inf)), np.nextafter(g, dtype(-np.inf)))
    for n in neighbours:
        if math.isinf(n):
            continue
        other = abs(exact - Fraction(float(n)))
        if other < err:
            return False
        if other == err:  # a tie: the even significand wins
            bits = np.array([g]).view(np.int64 if dtype == np.float64 else np.int32)[0]
            return bits % 2 == 0
    return True


@given(cases())
@settings(max_examples=100, deadline=None)
def test_any_order_and_grouping_gives_the_same_bits(case):
    values, pixels, perm, cuts = case
    whole = summed(values, pixels)
    assert np.array_equal(whole, summed(values, pixels, order=perm, cuts=cuts), equal_nan=True)
    # carries forced after every few terms change the limbs, never the value
    assert np.array_equal(whole, summed(values, pixels, order=perm, cuts=cuts, carry_at=2.0 ** 31),
                          equal_nan=True)


@given(cases())
@settings(max_examples=100, deadline=None)
def test_the_sum_is_the_exact_sum_rounded_once(case):
    values, pixels, _, _ = case
    total = summed(values, pixels)
    for c in range(3):
        for p in range(N_PIX):
            terms = values[c, pixels == p].tolist()
            got = total[c, p]
            special_sum = ieee_set_sum(terms)
            finite = [t for t in terms if math.isfinite(t)]
            exact = sum(map(Fraction, finite), Fraction(0))
            if special_sum is not None:
                assert got == special_sum or (math.isnan(special_sum) and math.isnan(got))
                continue
            assert nearest(exact, got, np.float64), (terms, got)
            try:
                assert got == math.fsum(finite)  # fsum is correctly rounded too
            except OverflowError:  # fsum's intermediate overflow
                pass


@given(cases(width=32))
@settings(max_examples=60, deadline=None)
def test_float32_terms_are_summed_exactly_and_rounded_once_to_float32(case):
    values, pixels, perm, cuts = case
    values = values.astype(np.float32).astype(np.float64)
    total = summed(values, pixels, np.float32)
    assert total.dtype == np.float32
    assert np.array_equal(total, summed(values, pixels, np.float32, perm, cuts), equal_nan=True)
    for c in range(3):
        for p in range(N_PIX):
            terms = values[c, pixels == p].tolist()
            special_sum = ieee_set_sum(terms)
            if special_sum is not None:
                assert total[c, p] == special_sum or math.isnan(total[c, p])
                continue
            exact = sum(map(Fraction, terms), Fraction(0))
            assert nearest(exact, total[c, p], np.float32), (terms, total[c, p])


def test_a_sum_whose_sequential_float_value_depends_on_the_order():
    # 1 + 1e16 - 1e16: sequentially 0 one way and 1 the other; exactly 1 either way
    terms = [1.0, 1e16, -1e16]
    assert (terms[0] + terms[1]) + terms[2] == 0.0 and (terms[1] + terms[2]) + terms[0] == 1.0
    values = np.array([terms] * 3)
    pixels = np.zeros(3, dtype=np.int64)
    for order in ([0, 1, 2], [1, 2, 0], [2, 0, 1]):
        for cuts in ((), (1,), (2,), (1, 2)):
            got = summed(values, pixels, order=np.array(order), cuts=cuts)
            assert got[:, 0].tolist() == [1.0] * 3
    # and a rounding case: 0.1 + 0.2 + 0.3 is 0.6000000000000001 left to right, 0.6 right
    # to left; the exact sum of the three doubles rounds to 0.6
    terms = [0.1, 0.2, 0.3]
    assert (0.1 + 0.2) + 0.3 != 0.1 + (0.2 + 0.3)
    values = np.array([terms] * 3)
    assert summed(values, pixels)[0, 0] == summed(values, pixels, order=np.array([2, 1, 0]))[0, 0]
    assert summed(values, pixels)[0, 0] == math.fsum(terms)


def test_scales_held_are_those_the_terms_touch():
    # terms near 1 need a few scales; the whole float64 range at most 76 (memory bound)
    ps = PixelSums(2)
    ps.add(np.array([0, 1]), np.full((3, 2), 0.5))
    assert ps.limbs.shape == (3, 6)
    ps.add(np.array([0, 1]), np.array([[5e-324, 1.7e308]] * 3))
    assert ps.limbs.shape[0] <= 76
    assert ps.total()[:, 1].tolist() == [1.7e308] * 3


def test_an_unknown_dtype_is_refused():
    with pytest.raises(ValueError, match="dtype"):
        PixelSums(4, np.float16)


def test_an_infinity_beats_a_finite_part_whose_rounding_overflows():
    # float sums of 2^1023, 2^1023, -inf give nan or -inf by order; the exact finite part
    # is a real number (2^1024), so the sum is -inf in every order
    values = np.array([[2.0 ** 1023, 2.0 ** 1023, -math.inf]] * 3)
    pixels = np.zeros(3, dtype=np.int64)
    for order in ([0, 1, 2], [2, 0, 1], [0, 2, 1]):
        assert summed(values, pixels, order=np.array(order))[:, 0].tolist() == [-math.inf] * 3
    # without the infinity the rounding overflows to inf
    assert summed(values[:, :2], pixels[:2])[:, 0].tolist() == [math.inf] * 3


# ---- inputs aimed at paths random terms rarely take (the mutation census's survivors,
# docs/render-checks.md "pixel_sums.py in the census"); every expectation is exact
# arithmetic (Fraction or math.fsum), never the accumulator's


def one_pixel(adds: list[list[float]], dtype=np.float64, terms=None, carry_at=None):
    """The total of pixel 0 (channel 0) after one ``add`` per inner list, every channel
    given the same terms (cast to ``terms``, by default the sum's dtype)."""
    ps = PixelSums(1, dtype)
    if carry_at is not None:
        ps.carry_at = carry_at
    for a in adds:
        v = np.array([a] * 3, dtype=terms or dtype)
        ps.add(np.zeros(len(a), dtype=np.int64), v)
    out = ps.total()
    assert out.dtype == dtype and (out == out[0]).all()
    return out[0, 0]


def exact_nearest(terms: list[float], dtype) -> float:
    """The exact sum of ``terms`` rounded once to ``dtype`` (nearest, ties to even)."""
    exact = sum(map(Fraction, terms), Fraction(0))
    if dtype == np.float64:
        return math.fsum(terms)
    lo = np.float32(float(exact))  # within 1 ulp of float32; pick the nearest neighbour
    cands = [lo, np.nextafter(lo, np.float32(np.inf)), np.nextafter(lo, np.float32(-np.inf))]
    found = [c for c in cands if nearest(exact, c, np.float32)]
    assert len(found) == 1
    return float(found[0])


def test_a_carry_runs_before_any_limb_entry_passes_carry_at():
    # The trigger and the running bound (|every entry| <= bound <= carry_at after each add)
    # are what keeps every float64 limb sum below 2^53, hence exact; past 2^23 limbs of
    # one entry a starved carry would round. carry_at is lowered (its documented use), so
    # a few hundred terms reach the carry; 1 - 2^-53 has all three limbs near 2^30.
    ps = PixelSums(1)
    ps.carry_at = 2.0 ** 40
    term = 1 - 2.0 ** -53
    for k in range(100):
        ps.add(np.zeros(16, dtype=np.int64), np.full((3, 16), term))
        top = float(np.abs(ps.limbs).max())
        assert top <= ps.bound <= ps.carry_at, (k, top, ps.bound)
    assert ps.total()[:, 0].tolist() == [float(1600 * Fraction(term))] * 3


@pytest.mark.slow  # 1.2 CPU-s; the carry's trigger stays quick in the test above
def test_more_than_2_to_the_23_limbs_in_one_entry_stay_exact():
    # The same at the default carry_at, seen in the value: 9 · 2^20 terms into one pixel
    # take each entry past 2^53 unless carries run (about 1.5 CPU-s, 0.25 GB)
    ps = PixelSums(1)
    term, n = 1 - 2.0 ** -53, 1 << 20
    for _ in range(9):
        ps.add(np.zeros(n, dtype=np.int64), np.full((3, n), term))
    assert ps.total()[:, 0].tolist() == [float(9 * n * Fraction(term))] * 3


@pytest.mark.parametrize("adds", [
    [[1 + 2.0 ** -52], [-1.0], [1.0]],  # the carry leaves one held row, the next add widens it
    [[1.0], [-1.0], [0.5]],  # the carry leaves one zero row
    [[2.0 ** -52], [-2.0 ** -52], [1.0], [2.0 ** 40]],
])
def test_adds_after_a_carry_that_leaves_one_row(adds):
    want = math.fsum(t for a in adds for t in a)
    assert one_pixel(adds, carry_at=2.0 ** 31) == want
    assert one_pixel(adds) == want  # and without the carries


@pytest.mark.parametrize("terms", [
    [1 + 2.0 ** -30 + 2.0 ** -52, -1.0],  # after the cancellation the top digit is in row 1
    [2.0 ** 30 * (1 + 2.0 ** -52)],  # top digit in row 2, the lowest row non-zero
    [2.0 ** 30 * (1 + 2.0 ** -52), 2.0 ** 30, -2.0 ** 30],
    [1.0, -1.0],  # every pixel's sum exactly zero
    [0.5, 0.5],  # the top row carries into the spare one, the rows below are zero
    [-0.5, -0.5],
    [1.5 * 2.0 ** -30], [1.5 * 2.0 ** 30], [1.5], [2.0 ** 60 + 2.0 ** 8],  # x in [2^30k, 2^30k+1)
    [2.0 ** -960], [1.5 * 2.0 ** -960, 2.0 ** -960],  # the lowest exponent of the normal path
    [2.0 ** -960, 1.0], [2.0 ** -960, -2.0 ** -959, 2.0 ** -1000],
])
def test_sums_whose_digits_sit_at_the_edges_of_the_rows(terms):
    want = math.fsum(terms)
    assert one_pixel([terms]) == want
    assert one_pixel([[t] for t in terms]) == want


def test_many_limbs_in_the_top_row_are_carried_before_rounding():
    # thousands of terms into one entry: the top row holds far more than 30 bits until it
    # is carried into the spare row (both signs, and a remainder in the lower rows)
    for term in (1 - 2.0 ** -53, -(1 - 2.0 ** -53), 0.75 + 2.0 ** -40):
        terms = [term] * 5000
        assert one_pixel([terms]) == float(5000 * Fraction(term))


@pytest.mark.parametrize("terms", [
    [1.0, 2.0 ** -53, 2.0 ** -80 * (1 + 2.0 ** -52), -2.0 ** -80],  # tie + a rest in row 0
    [1.0, 2.0 ** -53, 2.0 ** -130],  # tie + a rest two rows below d2
    [2.0 ** 29, 2.0 ** -24, 2.0 ** -50],  # tie + bits of d2 below the cut (bit 10 of 28)
    [2.0 ** 29, 2.0 ** -24, 2.0 ** -60],  # tie + bit 0 of d2 alone
    [2.0 ** 29, 2.0 ** -24, -2.0 ** -60],  # a tie minus a little: down
])
def test_a_tie_broken_by_a_far_smaller_term_rounds_away_from_even(terms):
    # the sticky bit: the exact sum is just past (or short of) half an ulp
    want = math.fsum(terms)
    assert want != math.fsum(terms[:2] + [0.0]) or terms[-1] < 0
    assert one_pixel([terms]) == want


@pytest.mark.parametrize("terms,dtype,source", [
    ([1.0, 2.0 ** -24, 2.0 ** -60], np.float32, np.float32),  # bit 0 of W breaks the tie
    ([2.0 ** 29, 2.0 ** 5, 2.0 ** -31], np.float32, np.float32),
    ([1 + 2.0 ** -1 + 2.0 ** -25, -1.0], np.float32, np.float64),  # two rows held, a tie
    ([1 + 2.0 ** -1 + 3 * 2.0 ** -26, -1.0], np.float32, np.float64),
    ([1 + 2.0 ** -1 + 2.0 ** -25 + 2.0 ** -52, -1.0], np.float32, np.float64),
])
def test_float32_ties_broken_by_low_bits(terms, dtype, source):
    # float32 rounds to odd on 26 bits first: the bits it drops must reach the sticky bit
    assert all(float(source(t)) == t for t in terms)
    assert one_pixel([terms], dtype, source) == exact_nearest(terms, dtype)
