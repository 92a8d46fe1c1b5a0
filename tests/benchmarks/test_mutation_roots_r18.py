"""roots.py mutants given verdicts at the twelfth stop (docs/function-checks.md §4, "Twelfth
stop: roots"): the premises of the accuracy arguments, on aimed and random quartics.

* 447 (``|imag| < pair`` for ``<=``) and 444 (``&`` for ``|``) in ``_companion_roots``:
  with ``pair_tol = 0`` (``solve_quartic``'s default, the protocol's path) the mutated
  module gives the same bits as the tracer's on quartics that reach the eigenvalues
  (near-triple clusters, 4-clusters, triples beside simple roots) and random ones; they
  differ only through the torus's ``pair_tol`` (447 a tie there, 444 a band: live).
* 292 (``big != 1`` for ``!= 0`` in the resolvent's Cardano branch): at the tie
  ``big == 1.0`` the mutant's roots stay within 1e-15 of the row's largest root.
* Every verdict named here is in VERDICTS with its class.
"""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import roots

ACCURACY = (224, 292, 343, 383, 387, 447, 467, 489, 501, 522, 528, 538, 650)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _module(m):
    return S._module(m, "reference_tracer.roots", "reference_tracer")


def test_the_verdicts_are_there(by_id):
    for i in ACCURACY:
        assert M.VERDICTS[by_id[i].key()][0] == "accuracy", i
    assert {by_id[i].function for i in (444, 447)} == {"_companion_roots"}


def _hard(rng, n=400) -> np.ndarray:
    """Quartics whose factorisation does not converge (the companion subset) and others."""
    r = 10.0 ** rng.uniform(-2, 2, n) * rng.choice([-1.0, 1.0], n)
    s = 10.0 ** rng.uniform(-2, 2, n) * rng.choice([-1.0, 1.0], n)
    d1, d2 = 10.0 ** rng.uniform(-8, -5, (2, n))
    rows = [np.poly([r[i], r[i] * (1 + d1[i]), r[i] * (1 - d1[i]), s[i]]) for i in range(n)]
    rows += [np.poly(r[i] * (1 + np.array([d1[i], -d1[i], d2[i], -d2[i]]))) for i in range(n)]
    rows += [np.poly([r[i], r[i], r[i], s[i]]) for i in range(n)]
    rows += [np.poly(10.0 ** rng.uniform(-3, 3, 4) * rng.choice([-1.0, 1.0], 4))
             for _ in range(n)]
    return np.array(rows)


@pytest.mark.parametrize("mid", [444, 447])
def test_companion_mutants_are_bit_for_bit_without_pair_tol(by_id, mid):
    rng = np.random.default_rng(18)
    coeffs = _hard(rng)
    spy, real = [], roots._companion_roots

    def counted(*args):
        spy.append(len(args[0]))
        return real(*args)

    roots._companion_roots = counted
    try:
        with np.errstate(all="ignore"):
            want = roots.quartic(tuple(coeffs.T))
    finally:
        roots._companion_roots = real
    assert sum(spy) >= 100  # the eigenvalues decide these rows
    with np.errstate(all="ignore"):
        got = _module(by_id[mid]).quartic(tuple(coeffs.T))
    assert same_bits(got, want)


def _big(a, b, cc, d):
    """The tracer's Cardano ``big`` and ``Δ > 0`` for the monic quartic's resolvent."""
    r2, r1, r0 = -b, a * cc - 4.0 * d, -(a * a * d - 4.0 * b * d + cc * cc)
    shift = r2 / 3.0
    p, q = r1 - r2 * shift, r0 - shift * (r1 - 2.0 * shift * shift)
    disc = (0.5 * q) ** 2 + (p / 3.0) ** 3
    sq = np.sqrt(max(disc, 0.0))
    return -np.copysign(np.cbrt(abs(0.5 * q) + sq), q), disc > 0.0


def _ties(rng, want=12) -> np.ndarray:
    """Quartics (unscaled: the bound of the coefficients in [0.5, 1)) at big == 1.0."""
    out = []
    while len(out) < want:
        a, b, cc = rng.uniform(-1, 1, 3)
        ds = np.linspace(-1, 1, 401)
        f = [(_big(a, b, cc, d)[0] - 1.0) if _big(a, b, cc, d)[1] else np.nan for d in ds]
        for i in range(400):
            if not (np.isfinite(f[i]) and np.isfinite(f[i + 1]) and f[i] * f[i + 1] < 0):
                continue
            lo, hi = ds[i], ds[i + 1]
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if (_big(a, b, cc, mid)[0] - 1.0) * f[i] > 0:
                    lo = mid
                else:
                    hi = mid
            for k in range(-40, 41):
                d = mid + k * np.spacing(mid)
                bound = max(abs(a), abs(b) ** 0.5, abs(cc) ** (1 / 3), abs(d) ** 0.25)
                if _big(a, b, cc, d) == (1.0, True) and 0.5 <= bound < 1.0:
                    out.append([a, b, cc, d])
                    break
    return np.array(out)


def test_292_at_its_tie_moves_roots_by_rounding_only(by_id):
    with np.errstate(all="ignore"):
        rows = _ties(np.random.default_rng(292))
        want = roots.quartic(tuple(rows.T))
        got = _module(by_id[292]).quartic(tuple(rows.T))
    assert np.array_equal(np.isfinite(got), np.isfinite(want))
    scale = np.max(np.where(np.isfinite(want), np.abs(want), 0.0), axis=0)
    fin = np.isfinite(want)
    diff = np.abs(np.where(fin, got, 0.0) - np.where(fin, want, 0.0))
    assert np.all(diff <= 1e-15 * scale)
    assert np.any(diff > 0)  # the tie is reached: some row's roots change
