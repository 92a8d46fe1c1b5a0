"""vec.py mutants of the twelfth stop (vecs24), docs/function-checks.md §4 "Twelfth stop:
vec, sampling, attenuation, flat shapes".

Equivalent (benchmarks/mutation.py VERDICTS), the same bits on batteries aimed at their
premises:

* 876, ``_divide``'s ``np.any(isfinite(a))`` for ``np.all``: a column's length is inf only
  where :func:`vec._scaled_norm` overflowed with a finite scale, i.e. every component
  finite (an inf or NaN component gives a NaN length), so any = all on those columns.
* 777, 778, 780, 783, ``set_cols``' path test and row view: every caller passes a 1-D
  array or a 2-D one (a batch of rows); for those both paths write the same elements
  whatever the layout (``reshape(-1, shape[-1])`` of a 2-D array is the array itself, a
  view even when it is not C-contiguous; of a 1-D one a (1, N) view) and ``shape[1]`` is
  ``shape[-1]``. The mutants differ only on arrays of 3 or more dimensions (the row loop
  writes into a reshaped copy of a non-contiguous one; 783's row count is wrong), which
  the battery shows and no caller passes.

Accuracy-only: 856, 857, 861, 862 (the safe-range tests ``>=``/``<=``): only a column whose
squared length is exactly ``safe_lo`` or ``safe_hi`` changes path (the direct
sqrt(x² + y² + z²) for the rescaled one, or back); measured here on 2,000 such columns per
end and precision, alone and beside an out-of-range one: at most 2.25u in the length
(relative) and in the unit vector's components, inside stability_vectors' 8u and
batch_normalize's 4u.
"""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import precision, vec

EQUIVALENT = (777, 778, 780, 783, 876)
ACCURACY = (856, 857, 861, 862)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _mod(by_id, mid):
    return S._module(by_id[mid], f"vec_r18_{mid}", "reference_tracer")


def _columns(rng, dt) -> np.ndarray:
    f = np.finfo(dt)
    big, sub = float(f.max), float(f.smallest_subnormal)
    special = [[0.0, 0.0, 0.0], [-0.0, 0.0, -0.0], [sub, 0.0, 0.0], [sub, sub, sub],
               [3 * sub, 4 * sub, 0.0], [big, big, 0.0], [big, -big, big],
               [0.9 * big, 0.8 * big, 0.0], [-big, -0.5 * big, 1.0], [big, 1.0, 0.0],
               [np.inf, 1.0, 0.0], [-np.inf, 0.0, 0.0], [np.inf, np.inf, 0.0],
               [np.inf, np.nan, 1.0], [np.nan, big, big], [np.nan, 1.0, 0.0],
               [np.nan, np.nan, np.nan], [1.0, 0.0, 0.0], [0.6, 0.8, 0.0], [3.0, 4.0, 12.0]]
    e = int(np.log10(float(f.max))) - 1
    rnd = rng.normal(size=(60, 3)) * 10.0 ** rng.integers(-e, e, (60, 1)).astype(float)
    over = rng.uniform(-1, 1, (20, 3)) * big  # lengths near and past the largest finite
    with np.errstate(over="ignore"):
        return np.concatenate([np.array(special), rnd, over]).astype(dt).T


def _divide_run(mod, rng):
    out = []
    for dt in (np.float64, np.float32):
        c = _columns(rng, dt)
        n = c.shape[1]
        with np.errstate(all="ignore"):
            batches = [c, c[:, ::-1], *(c[:, [k]] for k in range(n))]
            batches += [c[:, rng.permutation(n)[:7]] for _ in range(40)]
            for b in batches:
                out += [*mod.unit_and_length(b), mod.normalize(b)]
    return out


def _set_cols_run(mod, rng):
    out = []
    for dt in (np.float64, np.float32, np.int64):
        for rows in (None, 1, 2, 3, 4, 8, 16):  # None: 1-D (world.nearest's obj)
            shape = (40,) if rows is None else (rows, 40)
            a = (rng.normal(size=shape) * 100).astype(dt)
            for idx in (rng.random(40) < 0.4, np.flatnonzero(rng.random(40) < 0.3),
                        np.arange(0), np.arange(40)):
                k = int(np.count_nonzero(idx)) if idx.dtype == bool else idx.size
                vs = [dt(2.5), (rng.normal(size=shape[:-1] + (k,)) * 100).astype(dt)]
                if rows is not None:
                    vs.append((rng.normal(size=(1, k)) * 100).astype(dt))  # one row, broadcast
                for v in vs:
                    x = a.copy()
                    mod.set_cols(x, idx, v)
                    out.append(x)
            x = a.copy()  # strided views (1-D, 2-D) and a Fortran-ordered 2-D array
            mod.set_cols(x[..., ::2], np.array([0, 3, 5]), dt(7))
            out.append(x)
            if rows is not None:
                x = np.asfortranarray(a)
                mod.set_cols(x, np.array([1, 4, 39]), dt(-3))
                out.append(np.ascontiguousarray(x))
    return out


@pytest.mark.parametrize("mid", EQUIVALENT)
def test_equivalent_vec_mutant_gives_the_same_bits(mid, by_id):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    mod = _mod(by_id, mid)
    for run in (_divide_run, _set_cols_run):
        want = run(vec, np.random.default_rng(mid))
        got = run(mod, np.random.default_rng(mid))
        assert len(want) == len(got)
        for k, (a, b) in enumerate(zip(want, got, strict=True)):
            assert a.dtype == b.dtype and same_bits(a, b), (mid, run.__name__, k)


def test_infinite_lengths_have_only_finite_components():
    """876's premise: wherever _length answers inf, every component of the column is
    finite (so the rescale test's all and any agree)."""
    rng = np.random.default_rng(876)
    for dt in (np.float64, np.float32):
        c = _columns(rng, dt)
        with np.errstate(all="ignore"):
            length = vec.norm(c)
        inf = np.isinf(length)
        assert inf.any() and np.all(np.isfinite(c[:, inf]))


@pytest.mark.parametrize("mid", (777, 780, 783))
def test_the_set_cols_mutants_differ_outside_the_callers_layouts(mid, by_id):
    """The premise matters: a 3-D array (not C-contiguous for 777 and 780) tells each
    mutant apart."""
    mod = _mod(by_id, mid)
    a = np.zeros((2, 3, 5)) if mid == 783 else np.asfortranarray(np.zeros((2, 3, 5)))
    want, got = a.copy(order="K"), a.copy(order="K")
    vec.set_cols(want, np.array([1, 4]), 9.0)
    try:
        mod.set_cols(got, np.array([1, 4]), 9.0)
    except ValueError:
        return
    assert not same_bits(want, got)


def _boundary(dt, target, rng, count):
    """``count`` columns whose computed ``dot(a, a)`` is exactly ``target``."""
    t, out = dt(target), []
    while len(out) < count:
        d = rng.standard_normal(3)
        if rng.random() < 0.3:
            d[rng.integers(3)] = 0.0
        a = (d / np.linalg.norm(d) * np.sqrt(float(t))).astype(dt).reshape(3, 1)
        for _ in range(40):
            s2 = vec.dot(a, a)[0]
            if s2 == t:
                out.append(a[:, 0].copy())
                break
            k = rng.integers(3)
            a[k, 0] = np.nextafter(a[k, 0], np.copysign(np.inf, a[k, 0]) if s2 < t else dt(0))
    return np.array(out).T


@pytest.mark.parametrize("mid", ACCURACY)
def test_safe_range_ties_move_lengths_by_at_most_two_and_a_quarter_u(mid, by_id):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "accuracy"
    mod = _mod(by_id, mid)
    rng = np.random.default_rng(mid)
    changed = 0
    for dt, prec in ((np.float64, precision.FLOAT64), (np.float32, precision.FLOAT32)):
        u = float(np.finfo(dt).eps) / 2
        target = prec.safe_lo if mid in (856, 861) else prec.safe_hi
        cols = _boundary(dt, target, rng, 300)
        other = np.array([[1e-200 if dt is np.float64 else 1e-25], [0.0], [0.0]], dtype=dt)
        worst = 0.0
        for k in range(cols.shape[1]):
            col = cols[:, k:k + 1]
            for b in (col, np.concatenate([col, other], axis=1)):
                with np.errstate(all="ignore"):
                    (n0, r0), (n1, r1) = vec.unit_and_length(b), mod.unit_and_length(b)
                changed += int(r0[0] != r1[0] or np.any(n0[:, 0] != n1[:, 0]))
                worst = max(worst, abs(float(r0[0]) - float(r1[0])) / float(r0[0]),
                            float(np.max(np.abs(n0[:, 0].astype(float) - n1[:, 0]))))
        assert worst <= 2.26 * u, (dt, worst / u)
    assert changed > 0  # the ties are reached: the mutant is not equivalent


def test_subnormal_length_tie_moves_units_by_at_most_two_u(by_id):
    # 2016 (lead, after the subnormal fix): ``length <= smallest_normal`` for ``<``: only a
    # column whose computed length is exactly the smallest normal takes the rescale
    # (v / max|v|) / |v / max|v|| instead of v / |v|; both are within a few u of the unit
    m = by_id[2016]
    assert M.VERDICTS[m.key()][0] == "accuracy"
    mod = _mod(by_id, 2016)
    rng = np.random.default_rng(2016)
    changed = 0
    for dt in (np.float64, np.float32):
        u = float(np.finfo(dt).eps) / 2
        tiny = np.finfo(dt).smallest_normal
        d = rng.normal(size=(3, 4000)).astype(dt)
        with np.errstate(all="ignore"):
            cols = (d / vec.norm(d) * tiny).astype(dt)
            cols = cols[:, vec.norm(cols) == tiny]
            cols = np.concatenate([cols, np.array([[tiny], [0], [0]], dtype=dt)], axis=1)
            n0, n1 = vec.normalize(cols), mod.normalize(cols)
        changed += int(np.count_nonzero(np.any(n0 != n1, axis=0)))
        assert np.max(np.abs(n0.astype(float) - n1)) <= 2 * u
    assert changed > 0  # the tie is reached: not equivalent
