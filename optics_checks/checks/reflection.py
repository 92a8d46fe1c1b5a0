"""Law of reflection: the exact mirror direction, equal angles, coplanarity, unit length,
reflecting twice gives d.

``reflection_oracle`` compares ``r`` with the mpmath mirror direction of the (rounded)
inputs; it is the check that rejects a retro-reflector ``−d`` (which satisfies the four
laws) and answers that are wrong only near grazing incidence. The four property checks
stay: they say *which* law a wrong answer breaks. The cases are the refraction table plus
grazing cases at ``|d·n|`` = 10^-k (k = 1..15), 1e-17, 1e-300 and 0, and exactly
along the normal.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .. import cases, oracle
from ..protocol import Subject, round_to
from ..registry import check
from ..results import Outcome
from ._common import dot, norm, refraction_table, tagged, unit, worst_case

#: Forward bound in units of the unit roundoff: ``d − 2(d·n)n`` rounds about 6 times and
#: the inputs are unit only to within ~2u.
C_REFLECT = 32.0

#: ``|d·n|`` of the grazing cases: 0, 1e-300, 1e-17 and ``10^-k`` for k = 1..15 (the
#: near-special generator :func:`optics_checks.cases.approach` at 0, from above).
GRAZING_COS = (0.0, 1e-300, 1e-17, *map(float, cases.approach(0.0, sides=(1,))))


def grazing_cases(seed: int = 20261215) -> tuple[np.ndarray, np.ndarray]:
    """Grazing and normal-incidence ``(d, n)`` (float64, ``d·n <= 0`` exactly).

    Axis-aligned normals (both signs) with ``d = √(1 − c²) e_j − c n`` make ``d·n`` exact;
    ``n = (0, 0.6, 0.8)``-type normals with ``d ⟂ n`` exactly (``d·n = 0`` in floating
    point as well) add non-axis rows; random normals add ``c`` ≥ 1e-12 (where rounding
    cannot move ``d`` across the surface) and ``d = −n``.
    """
    rng = np.random.default_rng(seed)
    ds, ns = [], []
    eye = np.eye(3)
    for i in range(3):
        for sgn in (1.0, -1.0):
            n = sgn * eye[i]
            for j in ((i + 1) % 3, (i + 2) % 3):
                for c in GRAZING_COS:
                    ds.append(math.sqrt(1 - c * c) * eye[j] - c * n)
                    ns.append(n)
            ds.append(-n)
            ns.append(n)
    for n, d in (([0.0, 0.6, 0.8], [0.0, 0.8, -0.6]), ([0.6, 0.0, -0.8], [0.8, 0.0, 0.6]),
                 ([0.0, 0.6, 0.8], [1.0, 0.0, 0.0])):
        ds.append(d)
        ns.append(n)
    n = rng.standard_normal((40, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    a = rng.standard_normal((40, 3))
    tg = a - np.sum(a * n, axis=1, keepdims=True) * n
    tg /= np.linalg.norm(tg, axis=1, keepdims=True)
    for c in (1e-12, 1e-9, 1e-6):
        ds += list(math.sqrt(1 - c * c) * tg - c * n)
        ns += list(n)
    ds += list(-n)
    ns += list(n)
    return np.array(ds), np.array(ns)


@functools.lru_cache(maxsize=4)
def reflection_cases(dtype_name: str) -> dict[str, np.ndarray]:
    """The refraction cases plus :func:`grazing_cases`, rounded (``d`` and ``n``)."""
    dt = np.dtype(dtype_name)
    tab = refraction_table(dtype_name)
    gd, gn = grazing_cases()
    gd, gn = round_to(dt, gd), round_to(dt, gn)
    keep = np.sum(gd * gn, axis=1) <= 0  # float32 rounding of a random grazing row
    out = {"d": np.concatenate([tab["d"], gd[keep]]), "n": np.concatenate([tab["n"], gn[keep]])}
    for v in out.values():
        v.setflags(write=False)
    return out


@functools.lru_cache(maxsize=4)
def reflection_table(dtype_name: str) -> dict[str, np.ndarray]:
    """:func:`reflection_cases` with their exact mirror directions ``r``: only
    :func:`reflection_oracle` needs them, so the other checks skip the mpmath loop."""
    cases = reflection_cases(dtype_name)
    r = oracle.reflect_exact(cases["d"], cases["n"])
    r.setflags(write=False)
    return {**cases, "r": r}


def _reflect(s: Subject) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    tab = reflection_cases(s.dtype.name)
    d, n = tab["d"], tab["n"]
    with np.errstate(all="ignore"):
        return d, n, s.reflect(d, n)


def _finite_or_inf(err: np.ndarray, *arrays: np.ndarray) -> np.ndarray:
    """``err`` with ``inf`` wherever an output is not finite (a NaN answer is a failure)."""
    bad = np.zeros(len(err), dtype=bool)
    for a in arrays:
        bad |= ~np.all(np.isfinite(a.reshape(len(err), -1)), axis=1)
    return np.where(bad, np.inf, err)


@check("reflection_oracle", "reflection", {"reflect"},
       "r equals the exact (mpmath) mirror direction d − 2(d·n̂)n̂ within C·u, grazing "
       "|d·n| down to 0 and normal incidence included")
def reflection_oracle(s: Subject) -> Outcome:
    tab = reflection_table(s.dtype.name)
    d, n = tab["d"], tab["n"]
    with np.errstate(all="ignore"):
        r = s.reflect(d, n)
        err = _finite_or_inf(np.max(np.abs(r - tab["r"]), axis=1), r)
    return tagged(worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r, "r_exact": tab["r"],
                                                   "cos_i": -dot(d, n)}, "|r − r_exact|"),
                  "forward")


@check("reflection_angle", "reflection", {"reflect"},
       "angle of reflection equals angle of incidence (cos θr = cos θi, r on the incident side)")
def reflection_angle(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    with np.errstate(all="ignore"):
        err = _finite_or_inf(np.abs(dot(r, n) / norm(r) + dot(unit(d), n)), r)
    return tagged(worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r},
                             "|cos θr − cos θi|"), "forward")


@check("reflection_coplanar", "reflection", {"reflect"},
       "reflected direction lies in the plane of d and n: |(d × n)·r| = 0")
def reflection_coplanar(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    with np.errstate(all="ignore"):
        err = _finite_or_inf(np.abs(dot(np.cross(unit(d), n), r)) / norm(r), r)
    return tagged(worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r}, "|(d×n)·r|"),
                  "forward")


@check("reflection_unit", "reflection", {"reflect"}, "reflected direction has unit length")
def reflection_unit(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    with np.errstate(all="ignore"):
        err = _finite_or_inf(np.abs(norm(r) - 1.0), r)
    return tagged(worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r}, "||r| − 1|"),
                  "forward")


@check("reflection_involution", "reflection", {"reflect"},
       "reflecting r back (normal −n, on its side) returns d")
def reflection_involution(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    with np.errstate(all="ignore"):
        back = s.reflect(s.exact(r), -n)
        err = _finite_or_inf(np.max(np.abs(back - d), axis=1), back)
    return tagged(worst_case(err, 2 * C_REFLECT * s.u, {"d": d, "n": n, "r": r, "back": back},
                             "|reflect(r, −n) − d|"), "forward")
