"""Batch invariance: every protocol function answers each row as if it were alone.

A vectorised implementation may decide a scale, a guard or a branch once for the whole
batch (``v / max|v|`` over all rows, ``if any(k < 0)``, one Newton step count) and be
right on every uniform batch the other checks send. These checks send one *mixed* batch
per function — magnitudes from the smallest to the largest the dtype holds
(1e-300..1e300 in float64), grazing and normal incidence, TIR and transmission, η near 1
and far from it, u at the edges and inside — and require each row's answer to be the
same whatever batch it sits in: the mixed batch itself, the same rows reversed, in
batches of 7, alone (batch of 1), and tiled and shuffled into one batch of 65 537 rows.

"The same" means: the same discrete answers (hit or miss, the TIR flag, which outputs
are finite) and continuous answers within ``C_BATCH·u`` of the row's own magnitude
(``C_BATCH = 4``: two correct answers of one row may differ by their own roundings when
a library picks another SIMD path for another length; a row-mixing defect differs by
orders of magnitude more). Row 0 of each variant is compared with row 0 of the mixed
batch, and so on; the counterexample names the variant.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..protocol import Subject, round_to
from ..registry import SkipCheck, check
from ..results import Outcome, worst_case
from ._common import near_special_refraction_table, refraction_table, tagged

#: Allowed difference between two answers of one row, in units of u times the row's size.
C_BATCH = 4.0
#: Size of the big batch (odd, past every SIMD width and 2¹⁶).
BIG = 65_537
#: Rows answered one at a time (the first rows of the mixed batch).
SINGLES = 24
#: Size of the big batch of every shape of ``batch_intersect`` but the first (the sphere
#: gets :data:`BIG`): 7 × 65 537 rays would cost ~0.5 s of the run's 15 s budget.
SMALL_BIG = 4_099
SEED = 20261223


def _magnitudes(dt: np.dtype, count: int, margin: float = 8.0) -> np.ndarray:
    """``count`` powers of ten spread over the dtype's normal range (``margin`` decades in)."""
    fi = np.finfo(dt)
    lo, hi = np.log10(fi.tiny) + margin, np.log10(fi.max) - margin
    return 10.0 ** np.linspace(lo, hi, count)


def _variants(n: int, big_size: int = BIG) -> list[tuple[str, list[np.ndarray]]]:
    """Row index groups of each variant: each group is one call."""
    rng = np.random.default_rng(SEED)
    idx = np.arange(n)
    big = np.concatenate([np.tile(idx, big_size // n), idx[:big_size % n]])
    big = big[rng.permutation(big_size)]
    return [("reversed", [idx[::-1]]),
            ("batches of 7", [idx[i:i + 7] for i in range(0, n, 7)]),
            ("alone", [idx[i:i + 1] for i in range(min(SINGLES, n))]),
            (f"in one batch of {big_size}", [big])]


def _invariance(s: Subject, rows: dict[str, np.ndarray],
                call: Callable[[dict[str, np.ndarray]], tuple[np.ndarray, ...]],
                what: str, big_size: int = BIG) -> Outcome:
    """Compare each row's answers across :func:`_variants` with the mixed batch's.

    ``call`` takes a dict of row-indexed inputs and returns output arrays whose first axis
    is the row; float outputs are compared within ``C_BATCH·u·size``, others exactly.
    """
    n = len(next(iter(rows.values())))
    with np.errstate(all="ignore"):
        ref = [np.asarray(a) for a in call(rows)]
    scale = np.zeros(n)
    for a in ref:
        if a.dtype.kind == "f":
            fin = np.where(np.isfinite(a), np.abs(a), 0.0).reshape(n, -1)
            scale = np.maximum(scale, fin.max(axis=1))
    err = np.zeros(n)
    where = np.full(n, "", dtype=object)
    for name, groups in _variants(n, big_size):
        for g in groups:
            with np.errstate(all="ignore"):
                got = [np.asarray(a) for a in call({k: v[g] for k, v in rows.items()})]
            for a, b in zip(ref, got, strict=True):
                a = a[g]
                if a.dtype.kind == "f":
                    a2, b2 = a.reshape(len(g), -1), np.asarray(b, np.float64).reshape(len(g), -1)
                    same_fin = np.isfinite(a2) == np.isfinite(b2)
                    same_inf = np.where(np.isinf(a2), a2 == b2, True)
                    with np.errstate(invalid="ignore"):
                        diff = np.where(np.isfinite(a2) & np.isfinite(b2), np.abs(a2 - b2), 0.0)
                    e = np.where(np.all(same_fin & same_inf, axis=1), diff.max(axis=1), np.inf)
                    e = e / np.maximum(scale[g], np.finfo(np.float64).tiny)
                else:
                    e = np.where(np.all((a == b).reshape(len(g), -1), axis=1), 0.0, np.inf)
                upd = e > err[g]
                err[g[upd]] = e[upd]
                where[g[upd]] = name
    inputs = {k: v for k, v in rows.items()}
    inputs["differs_when"] = where
    out = worst_case(err, np.full(n, C_BATCH * s.u), inputs,
                     f"{what}: difference from the mixed batch, relative to the row")
    if not out.passed:
        out.message += (f" (worst when {out.counterexample['differs_when']}): an answer must "
                        "not depend on the other rows of its batch")
    return tagged(out, "forward")


def _pick(tab: dict[str, np.ndarray], count: int, keys: tuple[str, ...]) -> dict:
    rng = np.random.default_rng(SEED)
    i = np.sort(rng.choice(len(tab[keys[0]]), min(count, len(tab[keys[0]])), replace=False))
    return {k: np.asarray(tab[k])[i] for k in keys}


@check("batch_reflect", "batch", {"reflect"},
       "reflect answers each row as alone: grazing and normal rows mixed, reversed, in 7s, "
       "alone, and in one batch of 65 537")
def batch_reflect(s: Subject) -> Outcome:
    from .reflection import reflection_table

    rows = _pick(reflection_table(s.dtype.name), 300, ("d", "n"))
    return _invariance(s, rows, lambda r: (s.reflect(r["d"], r["n"]),), "reflect")


@check("batch_refract", "batch", {"refract"},
       "refract answers each row as alone: TIR and transmission, η = 1 ± 10^-k and η far "
       "from 1, grazing and normal in one batch (per-row η), reversed, in 7s, alone, 65 537")
def batch_refract(s: Subject) -> Outcome:
    a = _pick(refraction_table(s.dtype.name), 200, ("d", "n", "eta"))
    b = _pick(near_special_refraction_table(s.dtype.name), 200, ("d", "n", "eta"))
    rows = {k: np.concatenate([a[k], b[k]]) for k in a}
    return _invariance(s, rows, lambda r: s.refract(r["d"], r["n"], r["eta"]), "refract")


@check("batch_fresnel", "batch", {"fresnel"},
       "fresnel answers each row as alone: grazing to normal, TIR, η = 1 ± 10^-k mixed, "
       "reversed, in 7s, alone, 65 537")
def batch_fresnel(s: Subject) -> Outcome:
    from .energy import _energy_table, _near_special_table

    a = _pick(_energy_table(s.dtype.name), 200, ("cos_i", "eta"))
    b = _pick(_near_special_table(s.dtype.name), 200, ("cos_i", "eta"))
    rows = {k: np.concatenate([a[k], b[k]]) for k in a}
    return _invariance(s, rows, lambda r: (s.fresnel(r["cos_i"], r["eta"]),), "fresnel")


@check("batch_sample_sphere", "batch", {"sample_sphere"},
       "sample_sphere answers each row as alone: u within 10^-k of the edges and inside, "
       "reversed, in 7s, alone, 65 537")
def batch_sample_sphere(s: Subject) -> Outcome:
    from .sampling import _edge_u

    edge, _ = _edge_u(s)
    inner = s.exact(np.random.default_rng(SEED).random((200, 2)))
    u = np.concatenate([edge, inner, [[0.0, 0.0], [0.5, 0.5]]])
    return _invariance(s, {"u": u}, lambda r: (s.sample_sphere(r["u"]),), "sample_sphere")


@check("batch_normalize", "batch", {"normalize"},
       "normalize answers each row as alone: magnitudes from the dtype's smallest normal to "
       "its largest (1e-300..1e300 in float64) in one batch, reversed, in 7s, alone, 65 537")
def batch_normalize(s: Subject) -> Outcome:
    rng = np.random.default_rng(SEED)
    mags = _magnitudes(s.dtype, 61)
    dirs = rng.standard_normal((len(mags), 3))
    v = s.exact(dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * mags[:, None])
    v = v[rng.permutation(len(v))]
    return _invariance(s, {"v": v}, lambda r: (s.normalize(r["v"]),), "normalize")


def _scaled_polys(s: Subject, roots: np.ndarray, count: int, max_exp: float) -> np.ndarray:
    """Monic polynomials of ``roots`` (rows) with roots scaled by 10^±max_exp/deg and
    coefficients by 10^±max_exp/2, within the dtype's range."""
    rng = np.random.default_rng(SEED)
    deg = roots.shape[1]
    rows = []
    for i in range(count):
        mu = 10.0 ** rng.uniform(-max_exp / (2 * deg), max_exp / (2 * deg))
        lam = 10.0 ** rng.uniform(-max_exp / 2, max_exp / 2)
        rows.append(lam * np.real(np.poly(roots[i % len(roots)] * mu)))
    with np.errstate(over="ignore"):
        c = s.exact(np.array(rows))
    return c[np.all(np.isfinite(c) & (np.abs(c) < np.finfo(s.dtype).max / 1e8), axis=1)
             & (c[:, 0] != 0)]


@check("batch_solve_quadratic", "batch", {"solve_quadratic"},
       "solve_quadratic answers each row as alone: roots and coefficients scaled over the "
       "dtype's range, real and complex pairs, double roots, reversed, in 7s, alone, 65 537")
def batch_solve_quadratic(s: Subject) -> Outcome:
    rng = np.random.default_rng(SEED)
    r = rng.uniform(-3, 3, (40, 2))
    r[::4, 1] = r[::4, 0]  # double roots
    pairs = r.astype(complex)
    pairs[1::4] = r[1::4, 0:1] + 1j * np.array([[1.0, -1.0]]) * np.abs(r[1::4, 1:2])
    c = _scaled_polys(s, pairs, 120, 0.8 * np.log10(np.finfo(s.dtype).max))
    return _invariance(s, {"coeffs": c}, lambda q: (s.solve_quadratic(q["coeffs"]),),
                       "solve_quadratic")


@check("batch_solve_quartic", "batch", {"solve_quartic"},
       "solve_quartic answers each row as alone: the quartic corpus with roots and "
       "coefficients scaled over the dtype's range, reversed, in 7s, alone, 65 537")
def batch_solve_quartic(s: Subject) -> Outcome:
    from .roots import corpus

    coeffs, _ = corpus()
    roots = np.array([np.roots(c) for c in coeffs[::4]])
    c = _scaled_polys(s, roots, 96, 0.4 * np.log10(np.finfo(s.dtype).max))

    def call(q):
        out = np.asarray(s.solve_quartic(q["coeffs"]), dtype=np.float64)
        return (np.sort(out, axis=1),)  # "any order": compare the sets of roots
    return _invariance(s, {"coeffs": c}, call, "solve_quartic")


@check("batch_intersect", "batch", {"intersect"},
       "intersect answers each row as alone: rays with hits from 1e-12 to 1e8 times the "
       "object's size and misses in one batch per shape, reversed, in 7s, alone, 65 537 "
       "(sphere) or 4 099 (the other shapes)")
def batch_intersect(s: Subject) -> Outcome:
    from .intersections import _scale_table

    outs = []
    for i, b in enumerate(_scale_table(s.dtype.name)):
        o = np.concatenate([b["o"], b["o"] + 10.0 * b["size"]])  # shifted copies: misses too
        d = np.concatenate([b["d"], -b["d"]])
        try:
            outs.append(_invariance(s, {"o": o, "d": d}, lambda r, sh=b["shape"]: (
                s.intersect(sh, r["o"], r["d"]),), f"intersect {b['shape']['shape']}",
                BIG if i == 0 else SMALL_BIG))
        except SkipCheck:
            continue
    if not outs:
        raise SkipCheck("the implementation intersects none of the shapes")
    from ..results import combine

    return combine(*outs)


__all__ = ["C_BATCH", "round_to"]
