"""Exact per-pixel sums: a pixel's value does not depend on the order or grouping of its terms.

The integrator adds each generation's contributions to the pixels of a tile; how the rays
are grouped (the ray cap's splits, tiling) must not change the image. Floating-point sums
do depend on grouping, so :class:`PixelSums` adds exactly (docs/architecture.md,
"Exact pixel sums"):

* every finite float64 term ``x`` is split into three integer-valued limbs on a fixed
  grid of scales ``2^(30 s)``: with ``2^(e-1) <= |x| < 2^e`` and ``b = floor((e - 1)/30)``,
  ``|x|`` is a whole multiple of ``2^(30 (b - 2))`` below ``2^(30 (b + 1))`` (its last bit
  is at least ``2^(e - 53)``, or ``2^-1074``), so ``|x| = l₂ 2^(30 b) + l₁ 2^(30 (b-1)) +
  l₀ 2^(30 (b-2))`` with whole ``0 <= lᵢ < 2^30``; the three are found by exact float
  operations (a power-of-two factor looked up by the exponent bits, ``trunc``, two
  subtractions whose results are subsets of the bits) and carry the sign of ``x``;
* limbs are added per (scale, channel, pixel) with ``np.add.at``: sums of integers below
  ``2^53`` in float64 are exact, and a running bound triggers a carry (each scale's
  multiple of ``2^30`` moved up, in int64) before any entry could reach ``2^52``;
* :meth:`PixelSums.total` carries to a canonical sign-magnitude form (digits in
  ``[0, 2^30)``) and rounds the exact value once, correctly to nearest-even in the
  render's dtype (the top bits and a sticky bit cut out in int64, then one conversion);
* inf and nan terms are summed apart (their IEEE sum does not depend on the order: nan if
  there is a nan or both infinities, else that infinity) and replace the finite total
  where there are any (the exact finite part is a real, even when its rounding overflows).

Memory: the scales held are the range the tile's terms touch (3-7 on the built-in scenes
tried; at most 76, for terms from ``2^-1074`` to ``2^1024``), so the state is
``3 · n_pixels · K`` float64, at most 1.8 KiB per pixel (29 MiB for a 16384-pixel tile),
and :meth:`~PixelSums.total` needs the same again in int64; one add's temporaries are a few
arrays of its ``3·M`` terms.
"""

from __future__ import annotations

import numpy as np

#: Bits per limb; 2^53 / 2^30 = 2^23 limbs can be summed before a carry is needed.
LIMB_BITS = 30
_RADIX = float(1 << LIMB_BITS)
_INV_RADIX = 1.0 / _RADIX
#: Most terms one add takes at a time (their limbs' sum stays far below 2^53).
_CHUNK = 1 << 21
#: Biased exponent of 2^-960: smaller terms are added multiplied by 2^1200 (``_UP²``), at
#: scales 40 lower, so that every term's scale factor below is a normal float.
_LOW_EXPO = 63
_UP = 2.0 ** 600
_UP_SCALES = 40
_ABS_BITS = np.int64(0x7FFF_FFFF_FFFF_FFFF)
#: |x|'s bits minus 1 below this (unsigned): a subnormal or tiny x, not 0
_SUB_BITS = np.uint64((_LOW_EXPO << 52) - 1)
#: Per biased exponent E (|x| in [2^(E-1023), 2^(E-1022))): the scale b = floor((E-1023)/30)
#: of the highest limb, and the exact factor 2^(30 (2 - b)) that makes x a whole number
#: in [2^60, 2^90) (0 below _LOW_EXPO and for inf/nan: those never use it).
_TOP = (np.arange(2048, dtype=np.int64) - 1023) // LIMB_BITS
_FACTOR = np.where(np.arange(2048) >= _LOW_EXPO,
                   np.ldexp(1.0, np.clip(LIMB_BITS * (2 - _TOP), -1022, 1023).astype(np.int32)),
                   0.0)
#: Significand bits of the output dtypes.
_MANTISSA = {np.dtype(np.float64): 53, np.dtype(np.float32): 24}


class PixelSums:
    """Exact sums of float terms into ``n_pixels`` pixels × 3 channels.

    Parameters
    ----------
    n_pixels : int
        Pixels of the accumulator (local indices ``0 … n_pixels − 1``).
    dtype : dtype
        The render's float dtype (float64 or float32) of :meth:`total`.
    """

    #: A carry runs before any limb sum could pass this (< 2^53, where float64 integer
    #: sums stop being exact); a test lowers it to exercise the carries.
    carry_at = float(1 << 52)

    def __init__(self, n_pixels: int, dtype: type = np.float64):
        self.n_pixels = int(n_pixels)
        self.dtype = np.dtype(dtype)
        if self.dtype not in _MANTISSA:
            raise ValueError(f"dtype: {self.dtype} is not float64 or float32")
        #: (K, 3·n) whole numbers: limbs[s, c·n + i] counts units of 2^(30 (low + s))
        self.limbs = np.zeros((0, 3 * self.n_pixels))
        self.low = 0
        self.bound = 0.0  # |every limb entry| <= bound
        self.nonfinite: np.ndarray | None = None  # (3·n,) IEEE sums of the inf/nan terms

    def add(self, pixels: np.ndarray, values: np.ndarray) -> None:
        """Add ``values[c, i]`` to pixel ``pixels[i]``, channel ``c`` (``values`` (3, M))."""
        pixels = np.asarray(pixels, dtype=np.int64)
        x = np.asarray(values, dtype=np.float64)  # float32 widens exactly
        for a in range(0, pixels.shape[0], _CHUNK):
            self._add(pixels[a : a + _CHUNK], x[:, a : a + _CHUNK])

    def _add(self, pixels: np.ndarray, x: np.ndarray) -> None:
        m = pixels.shape[0]
        if m == 0:
            return
        if self.bound + m * _RADIX > self.carry_at:
            self._carry()
        slot = (np.arange(3, dtype=np.int64)[:, None] * self.n_pixels + pixels).ravel()
        self._add_terms(slot, np.ascontiguousarray(x).ravel(), 0)
        self.bound += m * _RADIX

    def _add_terms(self, slot: np.ndarray, flat: np.ndarray, offset: int) -> None:
        """Add the terms ``flat`` to the flat (channel, pixel) ``slot``, at scales shifted
        by ``offset`` (the tiny terms come here again multiplied by ``2^(-30 offset)``)."""
        mag = flat.view(np.int64) & _ABS_BITS  # |x|'s bits
        expo = mag >> 52  # the biased binary exponent
        hi_e = int(expo.max())
        lo_e = int(expo.min())
        subnormal = False
        if lo_e == 0 and hi_e > 0:  # zeros (limbs 0 at any scale) or subnormals
            lo_e = int(np.min(expo, initial=2047, where=expo != 0))
            subnormal = bool(np.any((mag - 1).view(np.uint64) < _SUB_BITS))
        if lo_e < _LOW_EXPO or hi_e == 2047 or subnormal:
            # inf, nan, subnormal or below 2^-960 (not 0)
            rare = np.flatnonzero(((expo < _LOW_EXPO) | (expo == 2047)) & (mag != 0))
            v = flat[rare]
            fin = np.isfinite(v)
            if not fin.all():
                self._add_nonfinite(slot[rare[~fin]], v[~fin])
            if fin.any():  # exact: a power of two, no overflow
                self._add_terms(slot[rare[fin]], v[fin] * _UP * _UP, offset - _UP_SCALES)
            flat = flat.copy()
            flat[rare] = 0.0
            expo[rare] = 0
            ok = expo[expo != 0]
            if ok.size == 0:
                return
            lo_e, hi_e = int(ok.min()), int(ok.max())
        # flat index of the lowest limb by exponent (a zero's goes to the highest scale)
        width = 3 * self.n_pixels
        b_lo, b_hi = int(_TOP[lo_e]) + offset, int(_TOP[hi_e]) + offset
        self._cover(b_lo - 2, b_hi)
        first = (_TOP + (offset - 2 - self.low)) * width
        first[0] = first[hi_e]
        idx = np.take(first, expo)
        idx += slot
        y = flat * np.take(_FACTOR, expo)  # 2^60 <= |y| < 2^90, whole, exact
        hi = y * (_INV_RADIX * _INV_RADIX)
        np.trunc(hi, out=hi)
        tmp = hi * (_RADIX * _RADIX)
        y -= tmp  # exact: the low 60 bits of |y|, with y's sign
        mid = np.multiply(y, _INV_RADIX, out=tmp)
        np.trunc(mid, out=mid)
        y -= mid * _RADIX
        out = self.limbs.reshape(-1)
        np.add.at(out, idx, y)  # unbuffered, in order; whole numbers: exact either way
        idx += width
        np.add.at(out, idx, mid)
        idx += width
        np.add.at(out, idx, hi)

    def _add_nonfinite(self, slot: np.ndarray, v: np.ndarray) -> None:
        if self.nonfinite is None:
            self.nonfinite = np.zeros(3 * self.n_pixels)
        with np.errstate(invalid="ignore"):  # inf + (-inf) is nan, as IEEE says
            np.add.at(self.nonfinite, slot, v)

    def _cover(self, lo_s: int, hi_s: int) -> None:
        """Widen the scales held to include ``lo_s … hi_s``."""
        k = self.limbs.shape[0]
        if k == 0:
            self.limbs = np.zeros((hi_s - lo_s + 1, 3 * self.n_pixels))
            self.low = lo_s
            return
        below = max(0, self.low - lo_s)
        above = max(0, hi_s - (self.low + k - 1))
        if below or above:
            grown = np.zeros((k + below + above, 3 * self.n_pixels))
            grown[below : below + k] = self.limbs
            self.limbs = grown
            self.low -= below

    def _carry(self) -> None:
        """Carry the limbs (:func:`_carried`); the value is unchanged."""
        if self.limbs.shape[0]:
            self.limbs = _carried(self.limbs).astype(np.float64)
            self.bound = max(_RADIX, float(np.abs(self.limbs[-1]).max()))

    def total(self) -> np.ndarray:
        """The sums ``(3, n_pixels)`` in the dtype, each the exact sum rounded once to
        nearest-even, or the IEEE sum of its inf/nan terms if it has any."""
        out = np.zeros(3 * self.n_pixels)
        if self.limbs.shape[0]:
            # Canonical form: one spare scale on top holds the sign (its digit < 0 iff the
            # sum is), since every entry is below 2^52; negative sums are negated
            d = _carried(self.limbs)
            neg = d[-1] < 0
            if neg.any():
                np.negative(d, out=d, where=neg)
                d = _carried(d)
            out = _round(d, self.low, _MANTISSA[self.dtype])
            np.negative(out, out=out, where=neg)
        if self.nonfinite is not None:  # the exact finite part is a real: inf + S = inf
            out = np.where(self.nonfinite != 0.0, self.nonfinite, out)
        with np.errstate(over="ignore"):
            return out.reshape(3, self.n_pixels).astype(self.dtype)


_MASK = (1 << LIMB_BITS) - 1


def _carried(a: np.ndarray) -> np.ndarray:
    """``a`` (K, N), whole numbers below 2^53 (float64 or int64), as int64 with every scale
    carried into the next (floor), into one more scale on top, zero top scales dropped:
    digits below the top in ``[0, 2^30)``, the top one signed, the same values."""
    d = np.empty((a.shape[0] + 1, a.shape[1]), np.int64)
    d[:-1] = a  # exact: whole numbers below 2^53
    d[-1] = 0
    for s in range(d.shape[0] - 1):
        d[s + 1] += d[s] >> LIMB_BITS  # arithmetic shift: floor division by 2^30
        d[s] &= _MASK
    k = d.shape[0]
    while k > 1 and not d[k - 1].any():
        k -= 1
    return d[:k]


def _round(d: np.ndarray, low: int, p: int) -> np.ndarray:
    """float64 of the non-negative numbers ``Σ_s d[s] 2^(30 (low + s))`` (int64 digits in
    ``[0, 2^30)``, (K, N)): rounded to nearest-even for ``p = 53``; for ``p < 53`` rounded
    to odd on ``p + 2`` bits, so that one more rounding to ``p`` bits is correct."""
    k, n = d.shape
    nz = d != 0
    # One pass up the scales: where scale j holds a non-zero digit, it is the highest so
    # far: h = j, (d0, d1, d2) = digits j, j - 1, j - 2, rest = any non-zero below j - 2
    h, d0, d1, d2 = (np.zeros(n, np.int64) for _ in range(4))
    rest, under = np.zeros(n, bool), np.zeros(n, bool)
    for j in range(k):
        if j >= 3:
            under |= nz[j - 3]
        m = nz[j]
        np.copyto(h, j, where=m)
        np.copyto(d0, d[j], where=m)
        if j >= 1:
            np.copyto(d1, d[j - 1], where=m)
        if j >= 2:
            np.copyto(d2, d[j - 2], where=m)
        np.copyto(rest, under, where=m)
    # X = d0 2^60 + d1 2^30 + d2 (nb + 60 bits, nb the bits of d0 >= 1): its top 62 bits
    # W (61 if nb = 1) and a sticky bit for all below, in bit 0 (below the rounding bit)
    nb = np.frexp(d0.astype(np.float64))[1].astype(np.int64)  # int64: shifts up to 36
    s = np.maximum(nb - 2, 0)
    w = (d0 << (60 - s)) | (d1 << (30 - s)) | (d2 >> s)
    sticky = ((d2 & ((1 << s) - 1)) != 0) | rest
    if p < 53:  # round to odd on p + 2 bits: drop bits(W) - p - 2 more into the sticky bit
        drop = 60 + nb - s - (p + 2)
        sticky |= (w & ((1 << drop) - 1)) != 0
        w >>= drop
        s += drop
    w |= sticky
    with np.errstate(over="ignore"):
        out = np.ldexp(w.astype(np.float64), (s + LIMB_BITS * (h + low - 2)).astype(np.int32))
    return np.where(d0 != 0, out, 0.0)
