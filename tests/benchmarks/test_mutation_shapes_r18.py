"""Cone and cylinder ``roots`` mutants classed accuracy-only in benchmarks/mutation.py's
VERDICTS (docs/function-checks.md §4, twelfth stop: shapes): their argument says they
change no answer in exact arithmetic and can move one only where the line passes within
rounding of the cone's apex, lies in a tangent plane along a generator, or grazes the
cylinder's wall; here they give the same bits as the tracer's own cone and cylinder on
batteries aimed at each premise: random lines about narrow and wide cones (k = 0.3 to 10,
origins outside and inside), lines through the apex (intersect_random_rays's apex rays),
lines perpendicular to the axis up to rounding over the apex, lines in the tangent planes
along the generators of a k = 1 cone, and rays at exactly the axial threshold
``sin = √tiny = 2⁻⁵¹¹`` of a cylinder. The controls: 1118 (killed by the over-apex rays)
changes the battery, and the algebra the arguments rest on holds (``B = −(1 + k²) ζ₀ d_ζ``
up to ``o₂·d``, the chord midpoint's depth ``ζ₀/A``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks.checks import intersections as I
from reference_tracer.shapes import cone as cone_mod
from reference_tracer.shapes import cylinder as cyl_mod

#: id -> the tracer module it mutates.
ACCURACY = {1060: "cone", 1063: "cone", 1072: "cone", 1101: "cone", 1102: "cone",
            1120: "cone", 1263: "cylinder"}


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _cones() -> list[dict]:
    out = [c for s in I.SCALES for c in I._shapes(s) if c["shape"] == "cone"]
    for r in (0.3, 1.0, 2.5, 10.0):
        out.append({"shape": "cone", "base": [0.1, 0.05, -0.3], "apex": [0.0, 0.02, 0.2],
                    "radius": r})
    return out


def _cone_rays(shape: dict, rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    apex, base = np.asarray(shape["apex"]), np.asarray(shape["base"])
    size = np.linalg.norm(base - apex)
    n = 3000
    o = rng.standard_normal((n, 3)) * rng.choice([0.1, 1.0, 3.0], (n, 1)) * size + \
        np.where(rng.random((n, 1)) < 0.5, apex, (apex + base) / 2)
    d = rng.standard_normal((n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    out = [(o, d), I._apex_rays(shape, size, rng)]
    return out


def _tangent_plane_rays(rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """k = 1 about ẑ: lines parallel to a generator in the tangent plane along it."""
    c = math.sqrt(0.5)
    gens = np.array([[c, 0, c], [-c, 0, c], [0, c, c], [0, -c, c],
                     [c, 0, -c], [-c, 0, -c], [0, c, -c], [0, -c, -c]])
    out = []
    for s in (2.0 ** -7, 1.0, 2.0 ** 7):
        shape = {"shape": "cone", "base": [0.0, 0.0, -0.5 * s], "apex": [0.0, 0.0, 0.5 * s],
                 "radius": 1.0 * s}
        g = gens[rng.integers(0, 8, 2000)]
        perp = np.round(np.cross(g, [0.0, 0.0, 1.0]) / c)
        o = np.asarray(shape["apex"]) + rng.uniform(-1, 1, (2000, 1)) * s * perp + \
            rng.uniform(-2, 2, (2000, 1)) * s * np.sign(g)
        out.append((shape, o, g))
    return out


def _threshold_rays(rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """Rays with ``|d × â|`` exactly 2⁻⁵¹¹ (the axial threshold √tiny) at an axis-ẑ
    cylinder, capped and open, from below and above, inside, outside and at the wall."""
    e = 2.0 ** -511
    out = []
    for capped in (True, False):
        shape = {"shape": "cylinder", "base": [0.25, 0.0, -0.5], "top": [0.25, 0.0, 0.5],
                 "radius": 0.375, "capped": capped}
        n = 400
        rho = np.concatenate([rng.uniform(0, 0.3, n), rng.uniform(0.45, 1, n),
                              np.full(n, 0.375)])
        ph = rng.uniform(0, 2 * math.pi, 3 * n)
        up = rng.random(3 * n) < 0.5
        o = np.stack([0.25 + rho * np.cos(ph), rho * np.sin(ph),
                      np.where(up, -2.0, 2.0)], 1)
        d = np.zeros((3 * n, 3))
        k = rng.integers(0, 4, 3 * n)
        d[np.arange(3 * n), k % 2] = np.where(k < 2, e, -e)
        d[:, 2] = np.where(up, 1.0, -1.0)
        out.append((shape, o, d))
    return out


def _battery(rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray, bool]]:
    """(shape, origins, directions, through the apex): the last flag marks the apex rays."""
    out = []
    for c in _cones():
        (o, d), (oa, da) = _cone_rays(c, rng)
        out += [(c, o, d, False), (c, oa, da, True)]
    for s in I.SCALES:
        out += [(*r, False) for r in I._over_apex(s, rng)]
    return out + [(*r, False) for r in _tangent_plane_rays(rng) + _threshold_rays(rng)]


def _roots(cls_of, battery) -> list[np.ndarray]:
    out = []
    with np.errstate(all="ignore"):
        for shape, o, d, _ in battery:
            out.append(cls_of(shape["shape"]).from_params(shape).roots(o.T, d.T))
    return out


def _classes(mod) -> dict:
    return {"cone": getattr(mod, "Cone", cone_mod.Cone),
            "cylinder": getattr(mod, "Cylinder", cyl_mod.Cylinder)}


@pytest.fixture(scope="module")
def battery():
    return _battery(np.random.default_rng(1118))


@pytest.fixture(scope="module")
def want(battery):
    return _roots(_classes(object()).get, battery)


#: Apex-ray rows (of 672) whose roots each mutant changes, found by this battery.
APEX_CHANGES = {1060: 46, 1063: 18, 1101: 40, 1102: 53}


@pytest.mark.parametrize("mid", sorted(ACCURACY))
def test_accuracy_shape_mutant_gives_the_same_bits_on_the_battery(mid, by_id, battery, want):
    """The same bits on every row but lines through the apex up to rounding; there the
    nearest t > 0 is the same bits, and every root that changes (appears, goes or moves)
    lies at the apex up to rounding (1e-13 of the cone's height)."""
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "accuracy"
    mod = S._module(m, f"reference_tracer.shapes.{ACCURACY[mid]}", "reference_tracer.shapes")
    got = _roots(_classes(mod).get, battery)
    changed = 0
    for k, (a, b) in enumerate(zip(want, got, strict=True)):
        shape, o, d, apex_rays = battery[k]
        if not apex_rays:
            assert same_bits(a, b), (mid, k, shape)
            continue
        assert same_bits(np.where(a > 0, a, np.inf).min(0), np.where(b > 0, b, np.inf).min(0))
        rows = ~np.all((a == b) | (np.isnan(a) & np.isnan(b)), axis=0)
        changed += int(rows.sum())
        apex = np.asarray(shape["apex"])
        size = float(np.linalg.norm(np.asarray(shape["base"]) - apex))
        for r in (a, b):  # every root that changes is the apex, up to rounding
            diff = ~((a == b) | (np.isnan(a) & np.isnan(b))) & np.isfinite(r)
            for i, j in zip(*np.nonzero(diff), strict=True):
                p = o[j] + r[i, j] * d[j]
                assert np.linalg.norm(p - apex) <= 1e-13 * size, (mid, k, i, j)
    assert changed == APEX_CHANGES.get(mid, 0)


def test_the_battery_sees_the_mirror_chord_mutant(by_id, battery, want):
    mod = S._module(by_id[1118], "reference_tracer.shapes.cone", "reference_tracer.shapes")
    got = _roots(_classes(mod).get, battery)
    assert not all(same_bits(a, b) for a, b in zip(want, got, strict=True))


def test_the_premises_reach_their_rows(battery):
    """The rows the arguments name occur: ζ₀ < 0 on hits (the c the abs mutants change),
    pos rows on both nappes, one-root rows, and sin exactly at the axial threshold."""
    zo_neg_hits = pos_upper = pos_lower = one = 0
    for shape, o, d, _ in battery:
        if shape["shape"] != "cone":
            continue
        c = cone_mod.Cone.from_params(shape)
        oa = o.T - c.apex
        o2 = oa - np.sum(oa * d.T, axis=0) * d.T
        zo, dz = np.sum(o2 * c.u, axis=0), d @ c.u[:, 0]
        a = 1 - (1 + c.k ** 2) * dz ** 2
        with np.errstate(all="ignore"):
            r = c.roots(o.T, d.T)
            b_exact = -(1 + c.k ** 2) * zo * dz
            mid = zo / a
        zo_neg_hits += int(np.count_nonzero(np.isfinite(r[0]) & (zo < 0)))
        pos_upper += int(np.count_nonzero((a > 0) & (mid < 0)))
        pos_lower += int(np.count_nonzero((a > 0) & (mid > 0)))
        one += int(np.count_nonzero(np.abs(a) < 1e-15))
        # B = o⊥·d⊥ − k² ζ₀ d_ζ = (o₂·d − ζ₀ d_ζ) − k² ζ₀ d_ζ, o₂·d = 0 up to rounding
        b = np.sum((o2 - zo * c.u) * (d.T - dz * c.u), axis=0) - c.k ** 2 * zo * dz
        scale = np.linalg.norm(oa, axis=0) + 1e-300
        assert np.all(np.abs(b - b_exact) <= 1e-12 * scale)
    assert zo_neg_hits > 100 and pos_upper > 100 and pos_lower > 100 and one > 100
    cyl = [(o, d) for shape, o, d, _ in battery if shape["shape"] == "cylinder"]
    assert cyl and all(np.all(np.linalg.norm(np.cross(d, [0, 0, 1.0]), axis=1) == 2.0 ** -511)
                       for _, d in cyl)
