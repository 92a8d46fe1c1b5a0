"""The argued verdicts of pixel_sums.py's survivors of the render killer
(docs/data/mutation-render-argued.jsonl, docs/render-checks.md, "pixel_sums.py in the
census"): every row names a mutant of today's render enumeration by its id and key, the
rows are exactly the file's survivors in the thirteenth round's delta, their equivalent and
accuracy rows are verdicts, and a sample of the "equivalent" arguments is tried on inputs
aimed at each premise: the mutated module (mutation.mutated_source, run in-process) gives
the same totals bit for bit as reference_tracer.pixel_sums.

The battery is adversarial for the arguments, not a random sample: exponents at the tiny
threshold (2^-960) and at 30-bit scale boundaries, subnormals beside zeros and normal
terms, inf/nan beside tiny terms, sums that cancel to one held row, ties and near ties in
float64 and float32, carries forced by a lowered ``carry_at``. Mutants argued live are
run on it too: it must tell them apart, or it could not test anything.
"""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from quick_sample import slow_but

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402
from benchmarks import mutation_render as R  # noqa: E402

ARGUED = ROOT / "docs" / "data" / "mutation-render-argued.jsonl"
DELTA = ROOT / "docs" / "data" / "mutation-render-delta-r15.json"
#: The unit-test killer's runs (``--tests tests/reference_tracer/test_pixel_sums.py``): all
#: 138 survivors (r15), then the 24 the tests aimed at the survivors kill (r17).
UNIT_RUNS = tuple(ROOT / "docs" / "data" / f"mutation-render-unit-tests-{r}.json"
                  for r in ("r15", "r17"))
CLASSES = {"equivalent", "accuracy", "live"}

#: Equivalent rows tried here, one or more per premise: the tiny-path threshold (766,
#: 838), the subnormal flag (773-775, 819-830, 833), zeroed rare slots (790, 851, 852,
#: 854), the carry trigger and bound (799, 808, 810, 909), the scales held (795, 797, 798,
#: 862, 891, 894, 896, 900, 908, 914, 946), the rounding's width and sticky (791, 792,
#: 974-976, 987, 990, 991, 997, 1003), clips and constants (788, 800, 881).
SAMPLE = (766, 838, 773, 774, 775, 819, 821, 822, 824, 825, 826, 827, 829, 830, 833, 790,
          851, 852, 854, 799, 808, 810, 909, 795, 797, 798, 862, 891, 894, 896, 900, 908,
          914, 946, 791, 792, 974, 975, 976, 987, 990, 991, 997, 1003, 788, 800, 881)
#: Live or accuracy rows the battery must tell apart (each by the input its reason names).
TOLD = (828, 831, 888, 910, 956, 961, 967, 983, 1004)


def _rows() -> list[dict]:
    return M.load_rows(str(ARGUED))


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in R.enumerate_mutants()}


def test_rows_name_todays_survivors(by_id):
    rows = _rows()
    assert len({r["id"] for r in rows}) == len(rows) == len({r["key"] for r in rows})
    for r in rows:
        assert r["id"] in by_id and by_id[r["id"]].key() == r["key"], r["id"]
        assert by_id[r["id"]].file == "pixel_sums.py", r["id"]
        assert r["class"] in CLASSES and len(r["reason"]) > 40, r["id"]
        assert r["unit_tests"] in {"killed", "survived", "not run"}, r["id"]
    delta = json.loads(DELTA.read_text(encoding="utf-8"))["results"]
    survivors = {d["key"] for d in delta if d["file"] == "pixel_sums.py" and M.survived(d)}
    assert survivors == {r["key"] for r in rows}


def test_unit_test_verdicts_are_the_unit_test_runs():
    # killed when any run of the unit-test killer killed it (as --merge reads them), every
    # row run, and every run row a row of the file judged by the unit tests alone
    killed: dict[str, bool] = {}
    for path in UNIT_RUNS:
        for d in json.loads(path.read_text(encoding="utf-8"))["results"]:
            assert d["killer"] == "tests: test_pixel_sums.py", d["id"]
            killed[d["key"]] = killed.get(d["key"], False) or not M.survived(d)
    rows = _rows()
    assert {r["key"] for r in rows} == set(killed)
    for r in rows:
        assert r["unit_tests"] == ("killed" if killed[r["key"]] else "survived"), r["id"]


def test_argued_rows_are_verdicts():
    for r in _rows():
        v = R.VERDICTS.get(r["key"])
        if r["class"] == "live":
            assert v is None, r["id"]
        else:
            assert v is not None and v[0] == r["class"], r["id"]


# ------------------------------------------------------------------ battery


def _module(src: str, name: str) -> types.ModuleType:
    mod = types.ModuleType(name)
    exec(compile(src, name, "exec"), mod.__dict__)  # numpy only: no package imports
    return mod


def _cases() -> list:
    """(n_pixels, dtype, carry_at or None, [(pixels, values (3, M)), ...]) per case; the
    dtype is the sum's and the terms', or a pair (the sum's, the terms')."""
    rng = np.random.default_rng(23)
    out = []

    def one(vals, npix=1):  # each column one term; the three channels rotated
        v = np.asarray(vals, float)
        return np.stack([v, np.roll(v, 1), np.roll(v, 2)]), rng.integers(0, npix, v.size)

    # exponents at the tiny threshold and the scale boundaries, both signs
    ks = np.array([-1074, -1022, -990, -961, -960, -959, -31, -30, 0, 29, 30, 60, 990, 1020])
    edge = np.concatenate([np.ldexp(1.0, ks), np.ldexp(2 - 2.0 ** -52, ks - 1),
                           np.ldexp(1.5, ks), [np.finfo(float).max]])
    edge = np.concatenate([edge, -edge[::3]])
    for npix in (1, 3):
        v, p = one(edge, npix)
        for dt in (np.float64, np.float32):
            out.append((npix, dt, None, [(p, v)]))
        parts = [(p[j:j + 5], v[:, j:j + 5]) for j in range(0, p.size, 5)]
        out.append((npix, np.float64, None, parts))
    # subnormals and tiny terms beside zeros and normal ones (the subnormal flag)
    for normal in (1.0, 2.0 ** -959, 2.0 ** -960, 2.0 ** -900):
        for small in (5e-324, 1e-310, np.ldexp(2 - 2.0 ** -52, -961), 2.0 ** -1000):
            v, p = one([normal, -normal, 0.0, -0.0, small])
            out.append((1, np.float64, None, [(p, v)]))
            v, p = one([normal, 0.0, small, np.inf])
            out.append((1, np.float64, None, [(p, v)]))
    # random exponents over the whole range, several adds (scales grow both ways)
    e = rng.integers(-1074, 1020, size=(3, 600))
    v = np.ldexp(rng.uniform(1, 2, (3, 600)), e) * rng.choice([-1, 1], (3, 600))
    p = rng.integers(0, 4, 600)
    out.append((4, np.float64, None, [(p[j:j + 100], v[:, j:j + 100]) for j in range(0, 600, 100)]))
    out.append((4, np.float32, None, [(p, v)]))
    # inf/nan with finite and tiny terms; overflow of the finite part
    big = np.finfo(float).max
    for vals in ([np.inf, 1e-310, 1.0], [np.nan, -np.inf, 2.0 ** -1000], [big, big, -1.0],
                 [np.inf, -np.inf, 0.0], [big, big, np.inf]):
        v, p = one(vals)
        out.append((1, np.float64, None, [(p, v)]))
    # cancellations: to zero, to one held row, to a top digit in row 1 or 2
    for vals in ([1.0, -1.0], [1 + 2.0 ** -52, -1.0], [1 + 2.0 ** -30 + 2.0 ** -52, -1.0],
                 [2.0 ** 30 + 2.0 ** -22, -2.0 ** 30], [1 + 2.0 ** -30, -1.0, 0.0]):
        v, p = one(vals)
        out.append((1, np.float64, None, [(p, v)]))
        for ca in (2.0 ** 31, 2.0 ** 32):  # carries between the adds
            tail = (np.zeros(1, int), np.ones((3, 1)))
            out.append((1, np.float64, ca, [(p[j:j + 1], v[:, j:j + 1]) for j in range(p.size)]
                        + [tail, tail]))
    # ties and near ties: float64 and float32 (with its double rounding)
    ties = []
    for base in (1.0, 3.0, 2.0 ** 70, 1.5 * 2.0 ** 29, 2.0 ** 59 + 1):
        for eps in (2.0 ** -53, 3 * 2.0 ** -54, 2.0 ** -24, 2.0 ** -25, 3 * 2.0 ** -26):
            for tail in ([], [2.0 ** -60], [2.0 ** -80], [-2.0 ** -80],
                         [2.0 ** -80 * (1 + 2.0 ** -52), -2.0 ** -80]):
                ties.append([base, base * eps] + [base * t for t in tail])
    for dt in (np.float64, np.float32):
        for sign in (1.0, -1.0):
            terms = [(i, sign * t) for i, row in enumerate(ties) for t in row]
            pix = np.array([i for i, _ in terms])
            vals = np.array([t for _, t in terms])
            out.append((len(ties), dt, None, [(pix, np.stack([vals, vals[::-1][::-1], vals]))]))
    # many limbs near 2^30 with carries forced (the carry trigger and bound)
    for ca in (2.0 ** 31, 2.0 ** 34):
        w = np.full((3, 400), 2.0 ** 30 - 1) * rng.choice([-1, 1], (3, 400))
        z = np.zeros(400, int)
        out.append((1, np.float64, ca, [(z[j:j + 40], w[:, j:j + 40]) for j in range(0, 400, 40)]))
        w = rng.normal(size=(3, 800)) * 2.0 ** rng.integers(-60, 60, (3, 800))
        p = rng.integers(0, 3, 800)
        out.append((3, np.float64, ca, [(p[j:j + 50], w[:, j:j + 50]) for j in range(0, 800, 50)]))
    # float64 terms into a float32 sum (add takes any floats): a tie of the top two digits
    # after the top one cancelled, with only two scales held
    for vals in ([1 + 2.0 ** -1 + 2.0 ** -25, -1.0], [1 + 2.0 ** -1 + 3 * 2.0 ** -26, -1.0]):
        v, p = one(vals)
        out.append((1, (np.float32, np.float64), None, [(p, v)]))
    out.append((2, np.float64, None, []))  # no add at all
    return out


def _totals(mod, cases) -> list:
    got = []
    for npix, dt, ca, adds in cases:
        dt, terms = dt if isinstance(dt, tuple) else (dt, dt)
        try:
            ps = mod.PixelSums(npix, dt)
            if ca is not None:
                ps.carry_at = ca
            with np.errstate(all="ignore"):
                for p, v in adds:
                    ps.add(p, v.astype(terms))
                got.append(ps.total().tobytes())
        except Exception as e:  # a mutant that raises differs from the original
            got.append(type(e).__name__)
    return got


@pytest.fixture(scope="module")
def reference():
    cases = _cases()
    orig = _module((R.PACKAGE / "pixel_sums.py").read_text(encoding="utf-8"), "ps_orig")
    return cases, _totals(orig, cases)


@pytest.mark.parametrize("mid", slow_but(SAMPLE, SAMPLE[:1]))  # one quick, all in the full suite
def test_equivalent_argument_holds_bit_for_bit(mid, by_id, reference):
    rows = {r["id"]: r for r in _rows()}
    assert rows[mid]["class"] == "equivalent"
    cases, want = reference
    mod = _module(M.mutated_source(by_id[mid], R.PACKAGE), f"ps_{mid}")
    got = _totals(mod, cases)
    assert [k for k in range(len(cases)) if got[k] != want[k]] == []


@pytest.mark.parametrize("mid", TOLD)
def test_the_battery_tells_live_and_accuracy_rows_apart(mid, by_id, reference):
    rows = {r["id"]: r for r in _rows()}
    assert rows[mid]["class"] in ("live", "accuracy")
    cases, want = reference
    mod = _module(M.mutated_source(by_id[mid], R.PACKAGE), f"ps_{mid}")
    assert _totals(mod, cases) != want
