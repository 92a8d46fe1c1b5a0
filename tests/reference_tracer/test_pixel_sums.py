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
