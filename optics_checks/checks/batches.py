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

Agreement alone would pass an implementation that answers NaN everywhere (NaN agrees
with NaN), so each check also holds the mixed batch's answers to what the protocol
promises is a number: reflect, fresnel, sample_sphere and normalize finite on every row,
refract's direction finite where it reports no TIR, intersect never NaN (``inf`` is a
miss), and a root solver's answer holding at least as many finite roots as the
polynomial has simple real roots (NaN or inf stand for "not real" only; held on the
rows whose discriminant terms 4·max|c|² the dtype represents). A row that
breaks the promise fails, named in the counterexample.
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


#: Which rows of the mixed batch's answers break the protocol's promise of numbers, and
#: what the promise is: ``(rows, answers) -> (bad (N,) bool, promise)``.
Promise = Callable[[dict[str, np.ndarray], list[np.ndarray]], tuple[np.ndarray, str]]


def _rows_of(a: np.ndarray, n: int) -> np.ndarray:
    return np.asarray(a, np.float64).reshape(n, -1)


def all_finite(rows: dict[str, np.ndarray], ref: list[np.ndarray]) -> tuple[np.ndarray, str]:
    """Every float output finite on every row."""
    n = len(next(iter(rows.values())))
    bad = np.zeros(n, dtype=bool)
    for a in ref:
        if a.dtype.kind == "f":
            bad |= ~np.all(np.isfinite(_rows_of(a, n)), axis=1)
    return bad, "finite values on every row"


def _broken_promise(rows: dict[str, np.ndarray], ref: list[np.ndarray], promise: Promise,
                    what: str) -> Outcome | None:
    """A failure naming the first row whose answer breaks ``promise``, or None."""
    bad, promised = promise(rows, ref)
    if not np.any(bad):
        return None
    i = int(np.argmax(bad))
    example = {k: v[i] for k, v in rows.items()}
    example.update({f"answer_{j}": np.asarray(a)[i] for j, a in enumerate(ref)})
    return Outcome(False, counterexample=example, cases=len(bad),
                   message=f"{what}: {int(bad.sum())} of {len(bad)} rows of the mixed batch "
                           f"break the protocol's promise of {promised} (first: row {i}, "
                           "answers in the counterexample)")


def _invariance(s: Subject, rows: dict[str, np.ndarray],
                call: Callable[[dict[str, np.ndarray]], tuple[np.ndarray, ...]],
                what: str, big_size: int = BIG, promise: Promise = all_finite) -> Outcome:
    """Compare each row's answers across :func:`_variants` with the mixed batch's.

    ``call`` takes a dict of row-indexed inputs and returns output arrays whose first axis
    is the row; float outputs are compared within ``C_BATCH·u·size``, others exactly.
    ``promise`` names the mixed batch's rows whose answers the protocol says are numbers
    and are not (NaN agrees with NaN: agreement alone cannot catch them).
    """
    n = len(next(iter(rows.values())))
    with np.errstate(all="ignore"):
        ref = [np.asarray(a) for a in call(rows)]
    broken = _broken_promise(rows, ref, promise, what)
    if broken is not None:
        return tagged(broken, "forward")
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
    from .reflection import reflection_cases

    rows = _pick(reflection_cases(s.dtype.name), 300, ("d", "n"))
    return _invariance(s, rows, lambda r: (s.reflect(r["d"], r["n"]),), "reflect")


@check("batch_refract", "batch", {"refract"},
       "refract answers each row as alone: TIR and transmission, η = 1 ± 10^-k and η far "
       "from 1, grazing and normal in one batch (per-row η), reversed, in 7s, alone, 65 537")
def batch_refract(s: Subject) -> Outcome:
    a = _pick(refraction_table(s.dtype.name), 200, ("d", "n", "eta"))
    b = _pick(near_special_refraction_table(s.dtype.name), 200, ("d", "n", "eta"))
    rows = {k: np.concatenate([a[k], b[k]]) for k in a}
    return _invariance(s, rows, lambda r: s.refract(r["d"], r["n"], r["eta"]), "refract",
                       promise=_finite_unless_tir)


def _finite_unless_tir(rows: dict[str, np.ndarray], ref: list[np.ndarray]
                       ) -> tuple[np.ndarray, str]:
    """refract's ``t`` "may hold any value where tir", and is a direction elsewhere."""
    t, tir = ref
    n = len(tir)
    return (~np.all(np.isfinite(_rows_of(t, n)), axis=1) & ~np.asarray(tir, bool),
            "a finite direction on every row it reports no TIR for")


def _no_nan(rows: dict[str, np.ndarray], ref: list[np.ndarray]) -> tuple[np.ndarray, str]:
    """intersect answers a distance or ``inf`` (a miss): never NaN."""
    return np.isnan(np.asarray(ref[0], np.float64)), "a distance or inf (a miss), never NaN"


def _real_roots_promise(real: np.ndarray, dtype: np.dtype) -> Promise:
    """At least ``real[i]`` finite roots on row ``i`` (its simple real roots), on the rows
    whose discriminant terms (``4·max|c|²``) the dtype represents: past that a textbook
    discriminant overflows to NaN, which the root checks (``stability_*``) do not hold
    against a solver and batch invariance does not either."""
    def promise(rows: dict[str, np.ndarray], ref: list[np.ndarray]) -> tuple[np.ndarray, str]:
        r = _rows_of(ref[0], len(real))
        big = np.abs(np.asarray(rows["coeffs"], np.float64)).max(axis=1)
        fits = big < np.sqrt(float(np.finfo(dtype).max) / 4)
        return (fits & (np.isfinite(r).sum(axis=1) < real),
                "a finite root for each simple real root of the polynomial (rows whose "
                "4·max|c|² is finite)")
    return promise


def _simple_real(roots: np.ndarray, sep: float = 1e-3) -> np.ndarray:
    """Per row of complex ``roots``: how many are real and apart from the others by more
    than ``sep`` times the largest root (so real whatever the coefficients' rounding)."""
    roots = np.asarray(roots, complex)
    size = np.abs(roots).max(axis=1, keepdims=True)
    real = np.abs(roots.imag) <= 1e-12 * size
    gap = np.abs(roots[:, :, None] - roots[:, None, :])
    gap[:, np.arange(roots.shape[1]), np.arange(roots.shape[1])] = np.inf
    return np.sum(real & (gap.min(axis=2) > sep * size), axis=1)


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
       "its largest (1e-300..1e300 in float64), rows whose length overflows and zero rows "
       "in one batch, reversed, in 7s, alone, 65 537")
def batch_normalize(s: Subject) -> Outcome:
    rng = np.random.default_rng(SEED)
    mags = _magnitudes(s.dtype, 61)
    dirs = rng.standard_normal((len(mags), 3))
    v = s.exact(dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * mags[:, None])
    # and rows whose length overflows the dtype (components up to 0.9 of its largest
    # float): an overflow rescale decided for the whole batch shows only beside others
    big = float(np.finfo(s.dtype).max)
    over = s.exact(np.array([[0.9, -0.8, 0.7], [-0.7, 0.9, 0.8], [0.8, 0.7, -0.9],
                             [-0.9, -0.9, 0.9]]) * big)
    v = v[rng.permutation(len(v))]
    v = np.concatenate([over, _ZERO_ROWS.astype(s.dtype), v])  # first: also run alone
    return _invariance(s, {"v": v}, lambda r: (s.normalize(r["v"]),), "normalize",
                       promise=_finite_where_nonzero)


#: Zero rows (+0 and signed zeros) of ``batch_normalize``: the protocol promises no value
#: for them, but one answer whatever the batch (a rescale of the overflowing rows decided
#: for the whole batch, v / max|v| applied to a zero row too, turns it into 0/0 there).
_ZERO_ROWS = np.array([[0.0, 0.0, 0.0], [-0.0, 0.0, -0.0]])


def _finite_where_nonzero(rows: dict[str, np.ndarray], ref: list[np.ndarray]
                          ) -> tuple[np.ndarray, str]:
    """normalize's promise: a finite answer on every non-zero row (the protocol's unit
    vectors are along the non-zero rows only; a zero row is held to batch invariance)."""
    bad, _ = all_finite(rows, ref)
    return (bad & np.any(rows["v"] != 0, axis=1),
            "finite values on every non-zero row")


def _scaled_polys(s: Subject, roots: np.ndarray, count: int, max_exp: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Polynomials of ``roots`` (rows) with roots scaled by 10^±max_exp/deg and
    coefficients by 10^±max_exp/2, within the dtype's range, and each one's row of
    ``roots``."""
    rng = np.random.default_rng(SEED)
    deg = roots.shape[1]
    rows = []
    for i in range(count):
        mu = 10.0 ** rng.uniform(-max_exp / (2 * deg), max_exp / (2 * deg))
        lam = 10.0 ** rng.uniform(-max_exp / 2, max_exp / 2)
        rows.append(lam * np.real(np.poly(roots[i % len(roots)] * mu)))
    with np.errstate(over="ignore"):
        c = s.exact(np.array(rows))
    keep = (np.all(np.isfinite(c) & (np.abs(c) < np.finfo(s.dtype).max / 1e8), axis=1)
            & (c[:, 0] != 0))
    return c[keep], np.arange(count)[keep] % len(roots)


@check("batch_solve_quadratic", "batch", {"solve_quadratic"},
       "solve_quadratic answers each row as alone: roots and coefficients scaled over the "
       "dtype's range, real and complex pairs, double roots, reversed, in 7s, alone, 65 537")
def batch_solve_quadratic(s: Subject) -> Outcome:
    rng = np.random.default_rng(SEED)
    r = rng.uniform(-3, 3, (40, 2))
    r[::4, 1] = r[::4, 0]  # double roots
    pairs = r.astype(complex)
    pairs[1::4] = r[1::4, 0:1] + 1j * np.array([[1.0, -1.0]]) * np.abs(r[1::4, 1:2])
    c, src = _scaled_polys(s, pairs, 120, 0.8 * np.log10(np.finfo(s.dtype).max))
    return _invariance(s, {"coeffs": c}, lambda q: (s.solve_quadratic(q["coeffs"]),),
                       "solve_quadratic",
                       promise=_real_roots_promise(_simple_real(pairs)[src], s.dtype))


@check("batch_solve_quartic", "batch", {"solve_quartic"},
       "solve_quartic answers each row as alone: the quartic corpus with roots and "
       "coefficients scaled over the dtype's range, reversed, in 7s, alone, 65 537")
def batch_solve_quartic(s: Subject) -> Outcome:
    from .roots import corpus

    coeffs, _ = corpus()
    roots = np.array([np.roots(c) for c in coeffs[::4]])
    c, src = _scaled_polys(s, roots, 96, 0.4 * np.log10(np.finfo(s.dtype).max))

    def call(q):
        out = np.asarray(s.solve_quartic(q["coeffs"]), dtype=np.float64)
        return (np.sort(out, axis=1),)  # "any order": compare the sets of roots
    return _invariance(s, {"coeffs": c}, call, "solve_quartic",
                       promise=_real_roots_promise(_simple_real(roots)[src], s.dtype))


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
                BIG if i == 0 else SMALL_BIG, promise=_no_nan))
        except SkipCheck:
            continue
    if not outs:
        raise SkipCheck("the implementation intersects none of the shapes")
    from ..results import combine

    return combine(*outs)


__all__ = ["C_BATCH", "round_to"]
