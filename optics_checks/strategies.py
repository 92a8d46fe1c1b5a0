"""Hypothesis strategies for property tests of optics implementations.

Import this module only where Hypothesis is installed (it is a test dependency). The
bands match :mod:`optics_checks.cases`, which the built-in checks use deterministically.

Examples
--------
>>> from hypothesis import given
>>> from optics_checks import strategies as st_o
>>> @given(st_o.refraction_inputs(band="near_critical"))
... def test_unit(case):
...     d, n, eta = case
...     ...
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from .cases import ANGLE_BANDS, APPROACH_EXPONENTS, ETAS, approach
from .protocol import round_to

#: Band names accepted by :func:`incidence_angles` (``near_critical`` needs an eta > 1).
BANDS = (*ANGLE_BANDS, "near_critical", "any")


@st.composite
def unit_vectors(draw: st.DrawFn, dtype: type = np.float64) -> np.ndarray:
    """Unit 3-vectors, shape (3,), including exact axes and near-axis directions."""
    special = st.sampled_from([np.eye(3)[i] * s for i in range(3) for s in (1.0, -1.0)])
    comp = st.floats(-1.0, 1.0, allow_nan=False, width=64)
    raw = draw(st.one_of(special, st.tuples(comp, comp, comp).map(np.array)))
    if np.linalg.norm(raw) < 1e-3:
        raw = np.array([0.0, 0.0, 1.0]) + raw
    v = raw / np.linalg.norm(raw)
    return round_to(dtype, v)


def approaching(x0: float, sides: tuple[int, ...] = (-1, 1)) -> st.SearchStrategy[float]:
    """``x0 ± 10^-k`` (k = 1..15; the strategy of :func:`optics_checks.cases.approach`)."""
    return st.sampled_from([float(x) for x in approach(x0, sides, APPROACH_EXPONENTS)])


def indices_of_refraction(extremes: bool = True) -> st.SearchStrategy[float]:
    """Absolute indices: common materials, a continuum in [1, 4], and extremes."""
    common = st.sampled_from([1.0, 1.000293, 1.333, 1.5, 1.77, 2.42, 4.0])
    cont = st.floats(1.0, 4.0, allow_nan=False)
    if not extremes:
        return st.one_of(common, cont)
    ext = st.sampled_from([1.0 + 1e-12, 1.0 + 1e-6, 10.0, 100.0])
    return st.one_of(common, cont, ext)


def relative_etas(extremes: bool = True) -> st.SearchStrategy[float]:
    """``eta = n_i/n_t`` on both sides of 1 (ratios of two indices, plus :data:`ETAS`)."""
    ior = indices_of_refraction(extremes)
    ratios = st.tuples(ior, ior).map(lambda p: p[0] / p[1])
    if not extremes:
        return st.one_of(st.sampled_from(ETAS), ratios)
    return st.one_of(st.sampled_from(ETAS), ratios, approaching(1.0))


@st.composite
def incidence_angles(draw: st.DrawFn, band: str = "any", eta: float | None = None) -> float:
    """Angle of incidence in radians from a band of :data:`BANDS`.

    ``near_critical`` draws within 1e-12..1e-1 rad of ``asin(1/eta)`` on either side
    (``eta`` > 1 required); ``grazing`` within 1e-9..1e-2 rad of 90°.
    """
    if band == "any":
        band = draw(st.sampled_from([b for b in BANDS if b not in ("any", "near_critical")]
                                    + (["near_critical"] if eta and eta > 1 else [])))
    if band == "near_critical":
        if eta is None or eta <= 1:
            raise ValueError("band 'near_critical' needs eta > 1")
        off = 10.0 ** draw(st.floats(-12.0, -1.0))
        sign = draw(st.sampled_from([-1.0, 1.0]))
        return float(min(max(math.asin(1 / eta) + sign * off, 0.0), math.pi / 2))
    lo, hi, spacing = ANGLE_BANDS[band]
    if band == "grazing":
        return math.pi / 2 - 10.0 ** draw(st.floats(math.log10(lo), math.log10(hi)))
    return draw(st.floats(lo, hi))


@st.composite
def incident_directions(draw: st.DrawFn, band: str = "any", eta: float | None = None,
                        dtype: type = np.float64) -> tuple[np.ndarray, np.ndarray]:
    """``(d, n)``: unit normal and a unit direction toward the surface (``d·n <= 0``)."""
    n = draw(unit_vectors())
    theta = draw(incidence_angles(band, eta))
    a = draw(unit_vectors())
    tg = a - np.dot(a, n) * n
    if np.linalg.norm(tg) < 1e-6:
        tg = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    tg /= np.linalg.norm(tg)
    d = -math.cos(theta) * n + math.sin(theta) * tg
    d /= np.linalg.norm(d)
    d_r, n_r = round_to(dtype, d), round_to(dtype, n)
    # At θ = 90° (d·n = −cos θ = −6e-17) rounding can leave d·n > 0 (1.3e-15 seen), which
    # the protocol excludes: tilt d toward −n by doubling steps until d·n ≤ 0 as computed
    # in float64 and in ``dtype``.
    step = float(np.finfo(dtype).eps)
    while not (float(np.sum(d_r * n_r)) <= 0.0
               and float(np.sum(d_r.astype(dtype) * n_r.astype(dtype))) <= 0.0):
        d = d - step * n
        d /= np.linalg.norm(d)
        d_r, step = round_to(dtype, d), 2.0 * step
    return d_r, n_r


@st.composite
def refraction_inputs(draw: st.DrawFn, band: str = "any", dtype: type = np.float64
                      ) -> tuple[np.ndarray, np.ndarray, float]:
    """``(d, n, eta)`` with ``d, n`` of shape (1, 3) ready for ``refract``."""
    eta = draw(relative_etas())
    if band == "near_critical" and eta <= 1:
        eta = 1.0 / eta if eta < 1 else 1.5
    d, n = draw(incident_directions(band, eta, dtype))
    return d[None, :], n[None, :], float(np.asarray(eta).astype(dtype))


def sphere_sampler_inputs(max_size: int = 256) -> st.SearchStrategy[np.ndarray]:
    """Arrays ``u`` of shape (N, 2) in [0, 1), including 0 and the largest float below 1."""
    below_one = float(np.nextafter(1.0, 0.0))
    elem = st.one_of(st.sampled_from([0.0, 0.5, below_one, 1e-300]),
                     approaching(0.0, sides=(1,)), approaching(1.0, sides=(-1,)),
                     st.floats(0.0, 1.0, exclude_max=True))
    return hnp.arrays(np.float64, st.tuples(st.integers(1, max_size), st.just(2)), elements=elem)
