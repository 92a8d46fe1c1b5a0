"""Quartic roots on a corpus of hard random cases: no root dropped, none invented.

The 24 named quartics of the stability catalogue test famous hard cases one by one; this
check adds 1,248 seeded random quartics, 48 of each of twelve kinds (:data:`KINDS`),
192 of each of three more and 96 of one: a double root, a near-double root (relative gap
1e-12..1e-4), a double root with a complex pair, four simple roots (magnitudes 10⁻³..10³); a near-
triple cluster, a double root beside a close simple one, a small cluster beside roots
10³..10⁵ times larger, a triple root, a 4-cluster, and a small double and simple root
beside one 10⁴..10⁶ times larger, two simple roots beside a complex pair within about
its backward radius of the axis, a near-double root split by its pairing beside one
10⁵..10⁸ times larger, an exact double beside a close simple root and one 10⁶..10⁹
times larger, a tiny near-double root between two large ones of opposite signs, and a
complex pair whose real part is a root through the other factor —
where a solver's internal fallbacks (resolvent root, pairing, factor choice, Newton
refinement, eigenvalues) decide whether a tangent ray keeps its hit. Each row is
judged exactly as the catalogue does (``stability_quartic``): every reported root within
the backward-error radius of a cluster of exact roots, each real cluster reported at least
once (never more often than its size; a cluster with no exactly real member 0..m times).

The exact clusters come from the mpmath oracle (:func:`optics_checks.stability.oracle.
root_clusters`, 50 digits) on the coefficients rounded to each dtype. They cost ~35 ms a
row, so they are computed once and stored in ``data/quartic_corpus.json``
(``python -m optics_checks.checks.roots`` rewrites it; the tests recompute a sample).
"""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path

import mpmath
import numpy as np
from mpmath import mp, mpf

from ..protocol import Subject, round_to
from ..registry import check
from ..results import Outcome
from ..stability import oracle as O
from ..stability.catalogue import Case
from ..stability.checks import C_POLY, _outcome, _poly_record

#: Kinds of rows. The first four hold roots of magnitudes 10⁻³..10³; the last five are
#: the families on which the reference's earlier solver (before 2026-12-24) dropped or
#: invented roots: a near-triple cluster (two roots within a relative 10⁻⁸..10⁻⁵ of a
#: third, or a symmetric pair about it), a double root beside a simple one at a relative
#: gap of 10⁻⁸..10⁻², a double or near-double root beside two roots (real, or a complex
#: pair) 10³..10⁵ times larger, an exact triple root, and a 4-cluster (four roots within
#: a relative 10⁻¹²..10⁻⁶). On 1,200 near-triple, 1,500 random and 200 triple/4-cluster
#: quartics the earlier solver failed 34, 2 and 31 rows; the present one none.
KINDS = ("double", "near-double", "double+pair", "simple", "near-triple", "double+close",
         "cluster+large", "triple", "4-cluster", "spread", "near-real-pair", "spread-far",
         "far-split", "double-close-far", "pair-between", "pair-over-root")
#: Rows of a kind, in units of ``per_kind``. ``spread`` (a small double or near-double
#: root, a small simple one and one root 10⁴..10⁶ times larger) is where the companion
#: eigenvalues (normwise backward stable only) lose the small roots, so the answer rests
#: on the Ferrari factorisation converging: a factorisation step or resolvent root gone
#: wrong fails 2-8 % of such rows, hence four times the rows.
#: ``near-real-pair`` (two simple real roots and a complex pair x ± iy with y/|x| in
#: 10^-7.1..10^-6.3, within or just beyond the backward radius of the axis): the band
#: where the rule "a complex root closer to the axis than its radius may be reported 0..m
#: times, a real one never dropped" decides, each root of the pair alone (m = 1) or the
#: two together; the judge required a report of such a lone complex root until
#: 2026-12-24, against that rule (the reference drops one such pair: row 631).
#: ``far-split`` (a near-double root, relative gap 10⁻¹²..10⁻⁸, a simple root of the other
#: sign 10^0.5..10 times larger, one of the same sign 10⁵..10⁸ times larger): the
#: resolvent's largest root is then a near-double one that float64 rounding may call a
#: lone real root, and its pairing splits the near-double root between the factors;
#: until 2026-12-24 the reference then found no other pairing and its companion fallback
#: lost the pair (on 1 of these 192 rows, 880; on 1 in 2,000–4,000 of ``spread-far``), hence
#: four times the rows.
#: ``double-close-far`` (an exact double root, a simple root of its sign within a factor
#: 10^±0.15, one of the other sign 10⁶..10⁹ times larger): a factorisation that converges
#: only with the Newton refinement's help (a wrong Newton update fails ~0.5 % of such
#: rows), hence four times the rows.
#: ``pair-between`` (a tiny near-double root, magnitude 10⁻⁴..10⁻², relative gap
#: 10⁻⁷..10⁻⁵, between two simple roots of opposite signs 10⁰..10⁴ and 10⁻¹..10⁴): the
#: two candidate factorisations then differ in the sign of a β, so a backward error
#: that lets a signed β into its scale goes negative and picks the wrong one (8 % of
#: such rows change their real-root count under ``_factor_error`` without an ``abs``).
#: Added at the tenth stop, aimed at that triage class (docs/function-checks.md §4).
#: ``pair-over-root`` (a real root ``x0``, 0 in a fifth of the rows, beside a simple root or
#: a second copy of ``x0``, and a complex pair ``x0 + δ ± iy``, δ = 0 or 10⁻¹²..10⁻²·|x0|,
#: y/|x0| in 10⁻⁸..1): the pair's real part is a root through the other factor, which
#: until the eleventh stop of 2026-12-24 made the reference report it as a double root
#: however far the pair is from the axis (``t(t+1)(t²+1)`` → −1, 0, 0, 0); hence twice
#: the rows (docs/function-checks.md §2, pairs as doubles).
WEIGHT = {"spread": 4, "far-split": 4, "double-close-far": 4, "pair-over-root": 2}
PER_KIND = 48

#: Found rows (r18): single quartics, given by their float64 coefficients (highest first,
#: monic), on which one spoiled branch of a solver drops or invents a root where the
#: reference passes — found by the mutation hunts of docs/function-checks.md §4 (twelfth
#: stop, roots) in wider random families (magnitudes 1e-6..1e9, products of short
#: decimals), so these rows are aimed, not drawn. Each is judged as
#: the random rows, its clusters the mpmath oracle's (stored). Kind ``found-<label>``;
#: the label names the roots and the branch the row exercises.
FOUND: tuple[tuple[str, tuple[float, ...]], ...] = (
    # the factorisation's Newton step (its determinant's al2·be1 − al1·be2)
    ("double-beside-huge",  # a double −1.42e-4, 0.0147, 2064
     (1.0, -2064.2400426771105, 29.770868230560485, 0.008593601257250233,
      6.140826317365087e-07)),
    ("pair-near-axis-a",  # −166, −13.5 and the pair −0.0992 ± 9.4e-9i
     (1.0, 179.83182836180936, 2282.0868047829194, 447.24163567550465, 22.084634421653956)),
    ("pair-near-axis-b",  # −1.37, 28.5 and the pair −0.0516 ± 4.7e-9i
     (1.0, -27.05710833212357, -42.02432919317915, -4.118618484665707,
      -0.10435284702580655)),
    # Cardano's one-real-root branch of the resolvent (A = −sign(Q)∛…, u = A − P/(3A))
    ("pair-near-axis-c",  # 0.0386, 20960 and the pair −0.0160 ± 2.1e-10i
     (1.0, -20959.51119640133, 139.13598169194105, 20.46822172928415, 0.2060239479715506)),
    ("double-beside-huge-b",  # a double 0.7246, −1.52, −1.09e7
     (1.0, 10902790.367546046, 763778.3553086634, -18282257.498820893, 8698363.65177435)),
    # Viète's branch of the resolvent (arccos of a cosine clipped to [−1, 1])
    ("pair-near-axis-d",  # −5947, −0.00737 and the pair 0.00518 ± 3.1e-11i
     (1.0, 5946.619276568535, -17.85447593779058, -0.2943975200502655,
      0.0011775269308400282)),
    ("double-beside-huge-c",  # a double 0.1017, −0.349, −7.3e5
     (1.0, 732654.1474507779, 106758.26563581581, -44463.77119359249, 2647.1182958944964)),
    # the resolvent's Newton polish
    ("double-beside-two",  # a double −4.70e-4, 20.2, 444
     (1.0, -463.7355694296279, 8947.364254230866, 8.41487101138321, 0.001978468921427523)),
    # the other resolvent roots (Viète's shift r2/3 and q, the deflated quadratic)
    ("double-beside-huge-d",  # −1.19, a double 0.6146, 7.2e5
     (1.0, -722347.561242199, 27235.361878049996, 784973.4161959374, -325036.05226987397)),
    ("pair-near-axis-e",  # −0.0193, 3.4e5 and the pair 0.0100 ± 1.0e-10i
     (1.0, -336383.09233054053, 255.41760367399112, 96.54281785566543,
      -0.6546006163181156)),
    ("pair-near-axis-f",  # −0.00133, 41904 and the pair 0.00581 ± 5.2e-11i
     (1.0, -41903.92985968276, 431.2507598680386, -0.7669148988262702,
      -0.00188324777529487)),
    ("double-beside-huge-e",  # −64950, a double −0.01094, 0.0030
     (1.0, 64950.31271208048, 1225.6352269778647, 3.5017377499098976,
      -0.023337496854127924)),
    ("pair-near-axis-g",  # −0.00536, 3152 and the pair 0.00151 ± 2.2e-11i
     (1.0, -3152.4882375845395, -7.372199304872768, 0.04377580629741514,
      -3.843828999319974e-05)),
    ("pair-near-axis-h",  # −0.0976, 2.49e6 and the pair 0.0803 ± 5.4e-10i
     (1.0, -2491963.499854975, 157129.94394630342, 23001.05672779147, -1569.8805406573163)),
    # the root test's 8 eps (a pair taken as a double root only within it)
    ("pair-near-axis-i",  # 8.6e-4, 1302 and the pair 4009 ± 4.9e-4i
     (1.0, -9319.68163267945, 26510464.55181795, -20926751312.795563, 18031424.824385647)),
    ("pair-near-axis-j",  # −0.0134, 41.8 and the pair −0.150 ± 1.4e-8i
     (1.0, -41.47591973219831, -13.089845974147444, -1.11108107573538,
      -0.012627775924222692)),
    ("pair-over-root-4",  # t(t + 4)((t + 4)² + 1e-8): 0, −4 and the pair −4 ± 1e-4i
     (1.0, 12.0, 48.00000001, 64.00000004, 0.0)),
    # the final Newton step where p'(y) = 0: no step (a double root 1 away stays put)
    ("doubles-one-apart",  # (t − 0.3)²(t + 0.7)² (the pair 0.3 ± 3.4e-9i after rounding)
     (1.0, 0.7999999999999999, -0.26, -0.16799999999999995, 0.0441)),
    ("double-one-from-root",  # 0.4 (double, ± 4.7e-9i after rounding), −0.6, −0.85
     (1.0, 0.6499999999999999, -0.49, -0.17599999999999993, 0.0816)),
    # the pair test's count radius (fifteenth stop: a report within the judge's radius of
    # the pair counts as one of its copies, one farther is another cluster's)
    ("double-beside-simple",  # 0.0543, a near-double −1.356409 (split 5.9e-7, radius
     # 4.0e-5) and a simple −1.356367, 1.016 of that radius away: another cluster
     (1.0, 4.014919716699254, 5.298607945383934, 2.195995892978925, -0.13541704416885778)),
    # the factorisation's backward error where a factor's terms are below 2^53·tiny
    # (sixteenth stop: its denominators' floor; a floor of −tiny makes them negative or 0)
    ("tiny-pair-off-axis",  # −1.547, 0.647 and the pair ±3.16e-150i (no root at 0)
     (1.0, 0.9, -1.0, 1e-310, -1e-299)),
    ("tiny-pair-real",  # −1.547, 0.647 and the simple roots ±3.16e-150
     (1.0, 0.9, -1.0, 1e-310, 1e-299)),
)
SEED = 20261215
DATA = Path(__file__).with_name("data") / "quartic_corpus.json"


def _roots(kind: str, rng: np.random.Generator) -> np.ndarray:
    """The exact roots (complex, 4) of one row of ``kind``."""
    if kind in ("double", "near-double", "double+pair", "simple"):
        r = (10.0 ** rng.uniform(-3, 3, 4)) * rng.choice([-1.0, 1.0], 4)
        roots = r.astype(complex)
        if kind == "double":
            roots[1] = roots[0]
        elif kind == "near-double":
            roots[1] = roots[0] * (1 + 10.0 ** rng.uniform(-12, -4))
        elif kind == "double+pair":
            roots[1] = roots[0]
            roots[2] = r[2] + 1j * abs(r[3])
            roots[3] = np.conj(roots[2])
        return roots
    if kind in ("triple", "4-cluster"):
        r = (10.0 ** rng.uniform(-3, 3, 2)) * rng.choice([-1.0, 1.0], 2)
        if kind == "triple":
            return np.array([r[0], r[0], r[0], r[1]], dtype=complex)
        spread = 10.0 ** rng.uniform(-12, -6, 4) * rng.choice([-1.0, 1.0], 4)
        return (r[0] * (1 + spread)).astype(complex)
    r, s = (10.0 ** rng.uniform(-2, 2, 2)) * rng.choice([-1.0, 1.0], 2)
    if kind == "near-triple":
        d1, d2 = (10.0 ** rng.uniform(-8, -5, 2)) * rng.choice([-1.0, 1.0], 2)
        if rng.random() < 0.5:
            return np.array([r, r * (1 + d1), r * (1 + d2), s], dtype=complex)
        return np.array([r, r * (1 + d1), r * (1 - d1), s], dtype=complex)
    if kind == "double+close":
        d = 10.0 ** rng.uniform(-8, -2) * rng.choice([-1.0, 1.0])
        return np.array([r, r, r * (1 + d), s], dtype=complex)
    if kind == "near-real-pair":
        x = (10.0 ** rng.uniform(-2, 3, 3)) * rng.choice([-1.0, 1.0], 3)
        y = abs(x[2]) * 10.0 ** rng.uniform(-7.1, -6.3)
        return np.array([x[0], x[1], x[2] + 1j * y, x[2] - 1j * y])
    if kind == "spread-far":  # spread's small roots beside one 1e6..1e9 times larger
        c = 10.0 ** rng.uniform(-3, 0) * rng.choice([-1.0, 1.0])
        gap = 0.0 if rng.random() < 0.5 else 10.0 ** rng.uniform(-12, -3)
        simple = c * 10.0 ** rng.uniform(-1, 1) * rng.choice([-1.0, 1.0])
        big = abs(c) * 10.0 ** rng.uniform(6, 9) * rng.choice([-1.0, 1.0])
        return np.array([c, c * (1 + gap), simple, big], dtype=complex)
    if kind == "double-close-far":
        c = 10.0 ** rng.uniform(-3, 0) * rng.choice([-1.0, 1.0])
        return np.array([c, c, c * 10.0 ** rng.uniform(-0.15, 0.15),
                         -c * 10.0 ** rng.uniform(6, 9)], dtype=complex)
    if kind == "far-split":
        c = 10.0 ** rng.uniform(-3, 0) * rng.choice([-1.0, 1.0])
        big = c * 10.0 ** rng.uniform(5, 8)
        return np.array([c, c * (1 + 10.0 ** rng.uniform(-12, -8)),
                         -c * 10.0 ** rng.uniform(0.5, 1), big], dtype=complex)
    if kind == "spread":
        c = 10.0 ** rng.uniform(-3, -1) * rng.choice([-1.0, 1.0])
        gap = 0.0 if rng.random() < 0.5 else 10.0 ** rng.uniform(-12, -4)
        simple = c * 10.0 ** rng.uniform(-1, 1) * rng.choice([-1.0, 1.0])
        big = abs(c) * 10.0 ** rng.uniform(4, 6) * rng.choice([-1.0, 1.0])
        return np.array([c, c * (1 + gap), simple, big], dtype=complex)
    if kind == "pair-over-root":
        x0 = 0.0 if rng.random() < 0.2 else 10.0 ** rng.uniform(-3, 3) * rng.choice([-1.0, 1.0])
        scale = abs(x0) if x0 else 10.0 ** rng.uniform(-3, 3)
        delta = (0.0 if rng.random() < 0.5
                 else scale * 10.0 ** rng.uniform(-12, -2) * rng.choice([-1.0, 1.0]))
        y = scale * 10.0 ** rng.uniform(-8, 0)
        other = (10.0 ** rng.uniform(-3, 3) * rng.choice([-1.0, 1.0]) if rng.random() < 0.5
                 else x0)  # a simple root beside, or a double root under the pair
        return np.array([x0, other, x0 + delta + 1j * y, x0 + delta - 1j * y])
    if kind == "pair-between":
        eps = 10.0 ** rng.uniform(-4, -2) * rng.choice([-1.0, 1.0])
        sign = rng.choice([-1.0, 1.0])
        return np.array([-sign * 10.0 ** rng.uniform(0, 4), eps,
                         eps * (1 + 10.0 ** rng.uniform(-7, -5)),
                         sign * 10.0 ** rng.uniform(-1, 4)], dtype=complex)
    # cluster+large: a small (near-)double root beside two roots 1e3..1e5 times larger
    c = 10.0 ** rng.uniform(-3, -1) * rng.choice([-1.0, 1.0])
    gap = 0.0 if rng.random() < 0.5 else 10.0 ** rng.uniform(-12, -4)
    big = abs(c) * 10.0 ** rng.uniform(3, 5, 2) * rng.choice([-1.0, 1.0], 2)
    far = [big[0] + 1j * big[1], big[0] - 1j * big[1]] if rng.random() < 0.5 else list(big)
    return np.array([c, c * (1 + gap), *far], dtype=complex)


def corpus(seed: int = SEED, per_kind: int = PER_KIND) -> tuple[np.ndarray, list[str]]:
    """Monic quartic coefficients (N, 5), highest first, float64, and each row's kind."""
    rng = np.random.default_rng(seed)
    rows, kinds = [], []
    for kind in KINDS:
        for _ in range(per_kind * WEIGHT.get(kind, 1)):
            rows.append(np.real(np.poly(_roots(kind, rng))))
            kinds.append(kind)
    for label, row in FOUND:
        rows.append(np.array(row))
        kinds.append(f"found-{label}")
    return np.array(rows), kinds


def _encode(cl: dict) -> dict:
    c = cl["centre"]
    return {"re": mpmath.nstr(mpmath.re(c), 40), "im": mpmath.nstr(mpmath.im(c), 40),
            "m": cl["m"], "radius": mpmath.nstr(cl["radius"], 40), "real": bool(cl["real"]),
            "exact_real": bool(cl["exact_real"])}


def _decode(cl: dict) -> dict:
    with mp.workdps(O.DIGITS):
        im = mpf(cl["im"])
        centre = mpf(cl["re"]) if im == 0 else mpmath.mpc(mpf(cl["re"]), im)
        return {"centre": centre, "m": cl["m"], "radius": mpf(cl["radius"]),
                "real": cl["real"], "exact_real": cl["exact_real"]}


def exact_clusters(coeffs: np.ndarray, dtype: np.dtype) -> list[list[dict]]:
    """The oracle's clusters of every row, for inputs rounded to ``dtype`` (slow)."""
    u = float(np.finfo(dtype).eps) / 2
    out = []
    with mp.workdps(O.DIGITS):
        for row in round_to(dtype, coeffs):
            out.append([_encode(c) for c in O.root_clusters(tuple(map(float, row)), u,
                                                            C_POLY)])
    return out


def append_data(path: Path = DATA) -> None:
    """Compute the clusters of the rows the stored data lacks (rows appended to the
    corpus: new kinds at the end of :data:`KINDS`, or :data:`FOUND`) and append them,
    the stored rows' bits and clusters unchanged."""
    import safe_io

    data = safe_io.read_json(path, max_bytes=64 << 20)
    coeffs, kinds = corpus()
    have = len(data["coeffs"])
    if kinds[:have] != data["kinds"]:
        raise RuntimeError("the stored rows are not a prefix of the corpus: use write_data")
    new = coeffs[have:]
    data["coeffs"] += new.tolist()
    data["kinds"] += kinds[have:]
    for dt in ("float64", "float32"):
        data["clusters"][dt] += exact_clusters(new, np.dtype(dt))
    _store(path, data)


def write_data(path: Path = DATA) -> None:
    """Recompute the stored clusters (both dtypes) and write them."""
    coeffs, kinds = corpus()
    data = {"seed": SEED, "per_kind": PER_KIND, "c_poly": C_POLY, "digits": O.DIGITS,
            "coeffs": coeffs.tolist(), "kinds": kinds,
            "clusters": {dt: exact_clusters(coeffs, np.dtype(dt))
                         for dt in ("float64", "float32")}}
    _store(path, data)


def _store(path: Path, data: dict) -> None:
    """Write ``data`` as the stored corpus, atomically: an interrupted regeneration (minutes
    of mpmath) leaves the old file whole, never a truncated one."""
    import safe_io

    text = json.dumps(data, indent=0)
    safe_io.atomic_write(path, lambda f: f.write(text), mode="w")


@functools.lru_cache(maxsize=2)
def _table(dtype_name: str) -> tuple[np.ndarray, list[str], list[list[dict]]]:
    import safe_io

    data = safe_io.read_json(DATA, max_bytes=64 << 20)
    # The stored coefficients are the corpus: the clusters were computed for these bits.
    # Regenerating them from the seed only guards against a changed generator: numpy's
    # SIMD power differs in the last bits between CPUs (4.6e-15 relative seen on 21 rows
    # between an Intel and an AMD machine), so it is compared to 1e-12, not bit for bit.
    coeffs, kinds = np.array(data["coeffs"]), list(data["kinds"])
    again, kinds_again = corpus(data["seed"], data["per_kind"])
    if (kinds_again != kinds or not np.allclose(again, coeffs, rtol=1e-12, atol=0.0)
            or data["c_poly"] != C_POLY):
        raise RuntimeError(f"{DATA} is stale: run python -m optics_checks.checks.roots")
    return coeffs, kinds, [[_decode(c) for c in row] for row in data["clusters"][dtype_name]]


@check("roots_quartic_corpus", "roots", {"solve_quartic"},
       "1,248 seeded hard quartics (double, near-double, double + complex pair, simple, "
       "near-triple, double beside a close root, a small cluster beside roots 1e3..1e5 "
       "larger, triple, 4-cluster, small roots beside one 1e4..1e6 larger, a complex "
       "pair near the axis, a near-double split by its pairing, a double beside a close "
       "root and a huge one, a tiny near-double between two large roots of opposite "
       "signs, a complex pair over a real root): no real root dropped, "
       "none invented (backward bound)")
def roots_quartic_corpus(s: Subject) -> Outcome:
    coeffs, kinds, clusters = _table(s.dtype.name)
    given = s.exact(coeffs)
    with np.errstate(all="ignore"):
        got = s.solve_quartic(given)
    recs = []
    for i, (row, kind) in enumerate(zip(given, kinds, strict=True)):
        case = Case(f"{kind}-{i:03d}", "quartic", kind, "roots_quartic_corpus", "", "", {})
        recs.append(_poly_record(case, s, row, got[i], clusters[i]))
    return _outcome(recs, "relative root error", "backward")


if __name__ == "__main__":  # pragma: no cover - data generation
    (append_data if sys.argv[1:] == ["--append"] else write_data)()
    print(f"wrote {DATA}", file=sys.stderr)
