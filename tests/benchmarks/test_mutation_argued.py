"""The argued verdicts of the census's "unchanged" survivors
(docs/data/mutation-functions-argued.jsonl, docs/function-checks.md §4): every row names a
mutant of today's enumeration by its id and key, and every "equivalent" row's argument is
tried on inputs aimed at its premise: the mutated source (mutation.mutated_source) gives
the same bits as the tracer's own function there.

The batteries are adversarial for the arguments, not random samples: exact zeros, ties and
special directions (rays along a face, through an apex, parallel to a cut, along an axis),
since an argument of the form "the changed value is masked where X" is only tested by
inputs where X happens.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from bitwise import same_bits
from quick_sample import slow_but

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402
from benchmarks import mutation_sizes as S  # noqa: E402

ARGUED = ROOT / "docs" / "data" / "mutation-functions-argued.jsonl"
CLASSES = {"equivalent", "accuracy", "live"}


def _rows() -> list[dict]:
    return M.load_rows(str(ARGUED))


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def test_rows_name_todays_unchanged_survivors(by_id):
    rows = _rows()
    assert len({r["id"] for r in rows}) == len(rows) == len({r["key"] for r in rows})
    triage = {json.loads(x)["key"]: json.loads(x)
              for x in M.TRIAGE.read_text(encoding="utf-8").splitlines()}
    # a retired point's row (its code edited away since, its id never reused) stays as the
    # record of what was argued; the merge leaves it out of the score
    retired = {e["id"]: e["name"] for e in M.enumerate_points()[2].retired}
    for r in rows:
        assert (r["id"] in by_id and by_id[r["id"]].key() == r["key"]
                or retired.get(r["id"]) == r["key"]), r["id"]
        assert r["class"] in CLASSES and len(r["reason"]) > 40, r["id"]
        assert triage[r["key"]]["class"] == "unchanged"  # argued only what no battery moved
    # every unchanged survivor of the triage is argued
    assert {k for k, t in triage.items() if t["class"] == "unchanged"} == {r["key"] for r in rows}


# ------------------------------------------------------------------ batteries




def _unit(v):
    return v / np.linalg.norm(v, axis=0)


def _quartic_coeffs(rng) -> np.ndarray:
    """(N, 5) quartics aimed at the exact cases: integer and repeated roots, zero roots,
    biquadratics, complex pairs on and off the axis, small-integer coefficients."""
    rows = []
    n = 400
    for spread in (1.0, 1e-3, 1e3):
        r = rng.normal(size=(n, 4)) * spread
        rows.append(np.stack([np.poly(x) for x in r]))
    ints = rng.integers(-3, 4, size=(n, 4)).astype(float)
    rows.append(np.stack([np.poly(x) for x in ints]))                       # repeated, zero
    rows.append(np.stack([np.poly(np.repeat(rng.integers(-2, 3, 2), 2)) for _ in range(60)]))
    rows.append(np.stack([np.poly([x] * 3 + [y]) for x, y in rng.integers(-2, 3, (60, 2))]))
    bq = rng.integers(-4, 5, size=(n, 2)).astype(float)                      # biquadratic
    rows.append(np.column_stack([np.ones(n), np.zeros(n), bq[:, 0], np.zeros(n), bq[:, 1]]))
    p, q = rng.normal(size=(2, n))
    pair = np.column_stack([np.ones(n), p, p * p / 4 + np.abs(q)])           # complex pair
    rows.append(np.stack([np.polymul(a, b) for a, b in zip(pair, pair[::-1], strict=True)]))
    rows.append(rng.integers(-3, 4, size=(n, 5)).astype(float))               # any integers
    c = np.vstack(rows)
    return c[c[:, 0] != 0.0]


def _quartic_battery(rng) -> list:
    c = _quartic_coeffs(rng)
    bad = np.array([[0.0, 1, 2, 3, 4], [0.0, 0, 0, 0, 0], [1e-300, 1e300, 0, 0, 1],
                    [np.inf, 1, 1, 1, 1], [np.nan, 1, 1, 1, 1], [1, np.nan, 0, 0, 0]])
    return [tuple(np.vstack([c, bad]).T), tuple((c[:, 1:] / c[:, :1]).T)]


def _roots_run(mod, rng) -> list:
    out = []
    with np.errstate(all="ignore"):
        for coeffs in _quartic_battery(rng):
            out.append(mod.quartic(coeffs))
            if len(coeffs) == 4:
                out.append(mod.quartic(coeffs, pair_tol=1e-8))
        # quadratics: exact zeros of b and c, a = 0 (linear), negative and NaN discriminants
        vals = np.array([0.0, -0.0, 1.0, -1.0, 2.0, 0.25, -3.0, 1e-300, 1e300, np.nan])
        g = np.array(np.meshgrid(vals, vals, vals, vals)).reshape(4, -1)
        out.append(mod.quadratic_general_half_b(*g))
        a, b, c = (x[np.isfinite(x)] for x in g[:3])
        keep = a != 0.0
        out.append(mod.quadratic(*(np.resize(x, keep.size)[keep] for x in (a, b, c))))
        r = rng.normal(size=(3, 5000))
        out.append(mod.quadratic(r[0], r[1], r[2]))
    return out


def _rays(rng, n=600):
    o = rng.uniform(-3, 3, (3, n))
    d = _unit(rng.normal(size=(3, n)))
    return o, d


def _axis_rays(rng, n=600):
    """Rays along ±x, ±y, ±z from grid points (exact zeros in d, origins on face planes)."""
    axes = np.concatenate([np.eye(3), -np.eye(3)], axis=1)
    d = axes[:, rng.integers(0, 6, n)]
    grid = np.array([-3.0, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0])
    o = rng.choice(grid, size=(3, n))
    return o, d


def _shape_rays(rng, special=()):
    parts = [_rays(rng), _axis_rays(rng)]
    for pt in special:  # rays through a special point (apex, centre, rim)
        o, d = _rays(rng, 200)
        parts.append((np.asarray(pt, float)[:, None] - 2.5 * d, d))
    return (np.concatenate([p[0] for p in parts], axis=1),
            np.concatenate([p[1] for p in parts], axis=1))


def _shape_run(build, special=()):
    def run(mod, rng):
        shape = build(mod)
        o, d = _shape_rays(rng, special)
        with np.errstate(all="ignore"):
            r = shape.roots(o, d)
            t = np.where(np.isfinite(r[0]), r[0], np.nan)
            p = (o + t * d)[:, np.isfinite(t)]
            p = np.concatenate([p, np.asarray(special, float).T.reshape(3, -1)], axis=1)
            return [r, shape.normal(p), shape.refine(p)]
    return run


def _torus_run(mod, rng):
    from reference_tracer.object_tests import segment_hits

    tor = mod.Torus((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 2.0, 0.5)
    o, d = _rays(rng, 1500)
    oa, da = _axis_rays(rng, 1500)
    o, d = np.concatenate([o, oa], axis=1), np.concatenate([d, da], axis=1)
    tm = rng.choice([0.5, 1.0, 3.0, 6.0, np.inf], o.shape[1])
    with np.errstate(all="ignore"):
        return [tor.roots(o, d), tor.occludes(o, d, tm), tor.clears(o, d, tm),
                segment_hits(tor, True, o, d, np.where(np.isfinite(tm), tm, 1e3))]


def _cone(m):
    return m.Cone((0.0, 0.0, 1.0), (0.0, 0.0, 0.0), 1.0)


def _cone_bounds(mod, rng):
    """Bounding spheres of cones with h = r exactly (c = (h² − r²)/2h = 0), the premise of
    1201, and with h ≷ r, at signed-zero and random positions."""
    out = []
    for base, apex in [((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), ((-0.0, 0.0, -0.0), (0.0, 0.0, -1.0)),
                       ((0.0, -0.0, 0.0), (-1.0, 0.0, 0.0)), *(
                           (tuple(b), tuple(b + 2.0 ** rng.integers(-3, 4) * np.eye(3)[k]))
                           for b, k in zip(rng.integers(-4, 5, (20, 3)).astype(float),
                                           rng.integers(0, 3, 20), strict=True))]:
        h = float(np.linalg.norm(np.subtract(apex, base)))
        for r in (h, 0.5 * h, 2.0 * h):
            b = mod.Cone(base, apex, r).bounding_sphere()
            out += [np.asarray(b.centre, dtype=np.float64), np.float64(b.radius)]
    return out


_RUNS = {
    "roots.py": _roots_run,
    "shapes/box.py": _shape_run(lambda m: m.Box((0.0, 0.0, 0.0), 2.0)),
    "shapes/cylinder.py": _shape_run(lambda m: m.Cylinder((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 1.0),
                                     special=[(0, 0, 0), (0, 0, 1), (1, 0, 0.5)]),
    "shapes/cone.py": _shape_run(_cone, special=[(0, 0, 0), (0, 0, 1), (1, 0, 1)]),
    "shapes/half_cylinder.py": _shape_run(
        lambda m: m.HalfCylinder((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 1.0, (0.0, 1.0, 0.0)),
        special=[(0, 0, 0.5), (1, 0, 0), (-1, 0, 1), (0, -1, 0.5)]),
    "shapes/torus.py": _torus_run,
}
_RUNS_BY_ID = {1201: _cone_bounds}

#: The "equivalent" rows tried here: all of them.
TRIED = [107, 111, 130, 298, 304, 309, 314, 347, 348, 394, 417, 496, 498, 508, 509, 532, 533,
         542, 546, 552, 569, 619, 653, 661, 662, 980, 995, 1006, 1096, 1111, 1132, 1157,
         1227, 1254, 1267, 1273, 1274, 1303, 1318, 1321, 1327, 1332, 1396, 1403, 1408, 1410,
         1417, 1434, 1468, 1470, 1634, 1635, 1636, 1741, 1787, 1791, 1849, 1851,
         1923, 1927, 1939]


def _package(m) -> str:
    return "reference_tracer.shapes" if m.file.startswith("shapes/") else "reference_tracer"


def _original(m):
    import importlib

    return importlib.import_module(_package(m) + "." + Path(m.file).stem)


def test_tried_rows_are_the_argued_equivalents():
    eq = {r["id"] for r in _rows() if r["class"] == "equivalent"}
    assert set(TRIED) == eq and len(TRIED) == len(eq)  # every equivalence tried, not only read


def _first_of_each_file(mids) -> set[int]:
    """The first of ``mids`` in each tracer file (a row's key starts with its file)."""
    files = {r["id"]: r["key"].split(":")[0] for r in _rows()}
    return {next(m for m in mids if files[m] == f) for f in dict.fromkeys(files[m] for m in mids)}


# the quick loop tries one mutant per file, so every battery of _RUNS; the full suite all
@pytest.mark.parametrize("mid", slow_but(TRIED, _first_of_each_file(TRIED)))
def test_equivalent_mutant_gives_the_same_bits_on_aimed_inputs(mid, by_id):
    m = by_id[mid]
    run = _RUNS_BY_ID.get(mid) or _RUNS[m.file]
    want = run(_original(m), np.random.default_rng(mid))
    got = run(S._module(m, f"argued_{mid}", _package(m)), np.random.default_rng(mid))
    assert len(want) == len(got)
    for a, b in zip(want, got, strict=True):
        assert same_bits(a, b), f"mutant {mid} ({m.key()}) changes an output"


def _certificates(rows, prefix):
    return [r["id"] for r in rows if r["key"].startswith("shapes/torus.py")
            and r["class"] == "accuracy" and r["reason"].startswith(prefix)]


@pytest.mark.parametrize("mid", _certificates(_rows(), "Cautious by construction"))
def test_cautious_certificate_certifies_a_subset_with_the_same_answers(mid, by_id):
    """A torus certificate argued cautious certifies no segment the original does not,
    and every segment's answer (certificates, then the quartic) is the same."""
    m = by_id[mid]
    want = _torus_run(_original(m), np.random.default_rng(mid))
    got = _torus_run(S._module(m, f"argued_{mid}", _package(m)), np.random.default_rng(mid))
    assert not (got[1] & ~want[1]).any() and not (got[2] & ~want[2]).any()
    assert same_bits(want[3], got[3])


@pytest.mark.parametrize("mid", _certificates(_rows(), "A tie or a boundary case"))
def test_sound_certificate_gives_the_same_answers(mid, by_id):
    m = by_id[mid]
    want = _torus_run(_original(m), np.random.default_rng(mid))
    got = _torus_run(S._module(m, f"argued_{mid}", _package(m)), np.random.default_rng(mid))
    assert same_bits(want[3], got[3])


def test_signed_zero_only_mutant_keeps_every_value(by_id):
    """1201 (accuracy, size 0): the cone's bounding sphere at h = r keeps every value; only
    a zero coordinate's sign may change (which is why it is not called equivalent)."""
    m = by_id[1201]
    want = _cone_bounds(_original(m), np.random.default_rng(1201))
    got = _cone_bounds(S._module(m, "argued_1201", _package(m)), np.random.default_rng(1201))
    assert all(np.array_equal(a, b) for a, b in zip(want, got, strict=True))
    assert not all(same_bits(a, b) for a, b in zip(want, got, strict=True))


@pytest.mark.parametrize("mid", [79, 976, 1218, 1392, 1576])
def test_battery_sees_a_killable_mutant(mid, by_id):
    """The control of the equivalence test: a mutant argued killable changes the
    battery's outputs (else a passing equivalence test would mean nothing)."""
    m = by_id[mid]
    run = _RUNS.get(m.file) or _shape_run(
        lambda mod: mod.Rectangle((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
    want = run(_original(m), np.random.default_rng(mid))
    got = run(S._module(m, f"argued_{mid}", _package(m)), np.random.default_rng(mid))
    assert not all(same_bits(a, b) for a, b in zip(want, got, strict=True))


def test_accuracy_rows_change_only_where_and_by_what_they_say(by_id):
    """Four accuracy arguments measured: 115 moves roots of a b_half = 0 quadratic (with
    disc = -a·c, as the contract asks) by rounding only; 1150 turns a cone normal only at
    points within rounding of the rim; 1460 and 1462 move refined points by ulps."""
    rng = np.random.default_rng(24)
    orig = _original(by_id[115])
    mut = S._module(by_id[115], "argued_115", "reference_tracer")
    a = np.concatenate([rng.normal(size=4000), [1.0, 2.0, -3.0, 1e-300, 1e300]])
    c = np.concatenate([rng.normal(size=4000) * np.abs(rng.normal(size=4000)) ** 3,
                        [-1.0, -8.0, 3.0, -1e-300, -1e300]])
    b = np.zeros_like(a)
    with np.errstate(all="ignore"):
        x, y = (m.quadratic_general_half_b(a, b, c, -a * c) for m in (orig, mut))
    fin = np.isfinite(x)
    assert np.array_equal(fin, np.isfinite(y)) and not same_bits(x, y)
    scale = np.maximum(np.abs(x[fin]), np.finfo(float).tiny)
    assert np.max(np.abs(x[fin] - y[fin]) / scale) <= 4 * np.finfo(float).eps

    run = _shape_run(_cone, special=[(0, 0, 0), (0, 0, 1), (1, 0, 1)])
    m = by_id[1150]
    cone = _original(m).Cone((0.0, 0.0, 1.0), (0.0, 0.0, 0.0), 1.0)
    o, d = _shape_rays(np.random.default_rng(1150), [(0, 0, 0), (0, 0, 1), (1, 0, 1)])
    want = run(_original(m), np.random.default_rng(1150))
    got = run(S._module(m, "argued_1150", _package(m)), np.random.default_rng(1150))
    assert same_bits(want[0], got[0])
    with np.errstate(all="ignore"):
        r = cone.roots(o, d)
        t = np.where(np.isfinite(r[0]), r[0], np.nan)
        p = np.concatenate([(o + t * d)[:, np.isfinite(t)],
                            np.array([(0, 0, 0), (0, 0, 1), (1, 0, 1)], float).T], axis=1)
    turned = (want[1] != got[1]).any(axis=0)
    assert turned.any()
    rim = (np.abs(p[2] - 1.0) < 1e-12) & (np.abs(np.hypot(p[0], p[1]) - 1.0) < 1e-12)
    assert np.all(rim[turned])

    for mid in (1460, 1462):
        m = by_id[mid]
        hc = _RUNS[m.file]
        want = hc(_original(m), np.random.default_rng(mid))
        got = hc(S._module(m, f"argued_{mid}", _package(m)), np.random.default_rng(mid))
        assert same_bits(want[0], got[0]) and same_bits(want[1], got[1])
        assert np.max(np.abs(want[2] - got[2])) <= 4 * np.finfo(float).eps
