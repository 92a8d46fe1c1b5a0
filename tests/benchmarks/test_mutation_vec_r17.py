"""vec.py mutants argued equivalent in benchmarks/mutation.py's VERDICTS (docs/function-checks.md
§4, twelfth stop): the mutated module gives the same bits as the tracer's own on batches
aimed at each premise: zero, signed-zero, subnormal, tiny, huge, overflowing, infinite and
NaN columns, alone and mixed in one batch (the length's safe-range test and the divide's
huge-column branch are decided per batch), set_cols on one-row and three-row batches with
boolean and integer indices, rgb on the one-row batches its callers pass. The control: 875
(the huge test ``|`` for ``&``) changes a mixed batch's zero column."""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import vec

EQUIVALENT = (782, 790, 794, 839, 858, 883)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}




def _columns(rng) -> np.ndarray:
    f = np.finfo(np.float64)
    special = [[0.0, 0.0, 0.0], [-0.0, 0.0, -0.0], [5e-324, 0.0, 0.0], [1e-200, -1e-200, 0.0],
               [1e-160, 0.0, 0.0], [1e154, 1e154, 0.0], [1.5e154, 0.0, 0.0], [f.max, f.max, 0.0],
               [f.max, -f.max, f.max], [1e300, 1.0, 0.0], [np.inf, 1.0, 0.0],
               [np.inf, np.inf, 0.0], [np.nan, 1.0, 0.0], [np.nan, np.nan, np.nan],
               [1.0, 0.0, 0.0], [0.6, 0.8, 0.0], [3.0, 4.0, 12.0]]
    rnd = rng.normal(size=(40, 3)) * 10.0 ** rng.integers(-300, 300, (40, 1)).astype(float)
    return np.concatenate([np.array(special), rnd]).T


def _vec_run(mod, rng):
    cols = _columns(rng)
    out = []
    with np.errstate(all="ignore"):
        batches = [cols, cols[:, :1], cols[:, 14:17]]  # mixed, one zero column, all ordinary
        batches += [cols[:, [k]] for k in range(cols.shape[1])]  # each column alone
        batches += [cols[:, [0, 7]], cols[:, [1, 8, 14]], cols[:, [0, 10]], cols[:, [4, 6, 7]]]
        for b in batches:
            out += [mod.norm(b), *mod.unit_and_length(b), mod.normalize(b), mod._length(b)[0]]
        for rows in (1, 3):
            a = rng.normal(size=(rows, 50))
            for idx in (rng.random(50) < 0.4, np.flatnonzero(rng.random(50) < 0.3)):
                for v in (2.5, rng.normal(size=(rows, int(np.count_nonzero(idx) if idx.dtype
                                                          == bool else idx.size)))):
                    x = a.copy()
                    mod.set_cols(x, idx, v)
                    out.append(x)
            x = np.asfortranarray(rng.normal(size=(rows, 20)))  # the fancy-assignment path
            mod.set_cols(x, np.arange(0, 20, 3), 7.0)
            out.append(x)
        for n in (1, 7, 65):
            out.append(mod.rgb(rng.normal(size=(1, n))))  # the one-row batches callers pass
    return out


@pytest.mark.parametrize("mid", EQUIVALENT)
def test_equivalent_vec_mutant_gives_the_same_bits(mid, by_id):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    want = _vec_run(vec, np.random.default_rng(mid))
    got = _vec_run(S._module(m, f"vec_r17_{mid}", "reference_tracer"), np.random.default_rng(mid))
    assert len(want) == len(got)
    for k, (a, b) in enumerate(zip(want, got, strict=True)):
        assert same_bits(a, b), (mid, m.key(), k)


def test_the_battery_sees_the_huge_test_mutant(by_id):
    m = by_id[875]
    want = _vec_run(vec, np.random.default_rng(875))
    got = _vec_run(S._module(m, "vec_r17_875", "reference_tracer"), np.random.default_rng(875))
    assert not all(same_bits(a, b) for a, b in zip(want, got, strict=True))
