"""Two optics.py placeholders argued equivalent in benchmarks/mutation.py's VERDICTS
(docs/function-checks.md §4, twelfth stop): the mutated module gives the same bits as the
tracer's own ``refract`` (20: the sqrt placeholder under TIR) and ``fresnel`` (42:
``cos_transmitted``'s cos θt under TIR, fresnel its one caller) on inputs aimed at the
premise: total internal reflection just past the critical angle, exactly at it (k = 0),
grazing incidence, η = 1 and its neighbours, extreme and non-finite η, both precisions.
The control: 17 and 39 (TIR at k ≤ 0 instead of k < 0) change these outputs."""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import optics

EQUIVALENT = (20, 42)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}




def _inputs(dtype):
    f = np.finfo(np.float64)
    etas = np.array([1.0, 1.0 + f.eps, 1.0 - f.eps / 2, 1.5, 1 / 1.5, 2.0, 0.5, 1.33, 1e-8, 1e8,
                     0.0, np.inf, np.nan])
    cr = np.sqrt(1.0 - 1.0 / np.array([1.5, 2.0, 1.33]) ** 2)  # cos of the critical angles
    around = np.concatenate([np.nextafter(c, c + s * np.arange(1, 40)) for c in cr
                             for s in (-1.0, 1.0)])
    cos = np.concatenate([[0.0, -0.0, 5e-324, 1e-300, 1e-8, 0.5, 1.0, -0.3, np.nan],
                          cr, around, np.linspace(0.0, 1.0, 257)])
    # k = 0 exactly: 4·s2 = 1 with s2 = (1 − c)(1 + c) = 0.25 to the bit, near cos 30°
    c30 = np.nextafter(np.sqrt(0.75), np.sqrt(0.75) + np.arange(-60, 61))
    cos = np.concatenate([cos, c30])
    cc, ee = (x.ravel() for x in np.meshgrid(cos, etas))
    return cc.astype(dtype), ee.astype(dtype)


def _run(mod, dtype):
    cos, eta = _inputs(dtype)
    sin = np.sqrt(np.maximum(0.0, 1.0 - cos.astype(np.float64) ** 2)).astype(dtype)
    d = np.stack([sin, np.zeros_like(sin), -cos])
    n = np.stack([np.zeros_like(sin), np.zeros_like(sin), np.ones_like(sin)])
    with np.errstate(all="ignore"):
        t, tir = mod.refract(d, n, eta)
        return [t, tir, mod.fresnel(cos, eta), mod.fresnel(-cos, eta)]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("mid", EQUIVALENT)
def test_equivalent_optics_mutant_gives_the_same_bits(mid, dtype, by_id):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    got = _run(S._module(m, f"optics_r17_{mid}", "reference_tracer"), dtype)
    want = _run(optics, dtype)
    for a, b in zip(want, got, strict=True):
        assert same_bits(a, b), (mid, m.key())
    assert want[1].any() and not want[1].all()  # the battery holds TIR rows and others


def test_the_battery_reaches_k_equal_to_zero_and_sees_the_strictness_mutant(by_id):
    cos, eta = _inputs(np.float64)
    with np.errstate(all="ignore"):
        k = 1.0 - eta * eta * np.maximum(0.0, (1.0 - cos) * (1.0 + cos))
    assert np.any((k == 0.0) & (cos > 0.0))  # at the critical angle to the bit, not grazing
    m = by_id[17]  # refract's TIR test k <= 0: the same battery tells it apart
    got = _run(S._module(m, "optics_r17_17", "reference_tracer"), np.float64)
    assert not same_bits(got[1], _run(optics, np.float64)[1])
