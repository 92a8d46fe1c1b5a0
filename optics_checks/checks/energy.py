"""Fresnel reflectance: golden values, R + T = 1 with the flux factor, Stokes reciprocity.

``T`` is computed by the oracle from the *transmission* amplitudes
``t_s, t_p`` and the flux factor ``(n_t cos θt)/(n_i cos θi)``, so ``R + T = 1`` is an
independent identity, not ``R`` compared with itself.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .. import cases, oracle
from ..protocol import Subject, round_to
from ..registry import check
from ..results import Outcome, worst_case
from ._common import forward_bound, forward_or_backward, tagged, tir_band, worst_tagged

#: Bound multiplier for reflectances.
C_FRESNEL = 32.0

#: Golden values (label, angle of incidence in degrees, eta = n_i/n_t, R, half-unit of the
#: last printed digit). Sources: Mitsuba 3 ``test_fresnel.py`` / ``test_dielectric.py``,
#: re-checked in docs/verification-methods.md §0; Brewster: r_p = 0, |r_s| = 5/13, R = 25/338.
GOLDEN = (
    ("normal incidence, air to glass", 0.0, 1 / 1.5, 0.04, 0.0),
    ("normal incidence, glass to air", 0.0, 1.5, 0.04, 0.0),
    ("45 deg, air to glass", 45.0, 1 / 1.5, 0.0502399110122, 5e-14),
    ("80 deg, air to glass", 80.0, 1 / 1.5, 0.387704354691473, 5e-16),
    ("10 deg inside glass", 10.0, 1.5, 0.0400829592, 5e-11),
    ("Brewster angle atan(1.5): r_p = 0, R = r_s^2/2", math.degrees(math.atan(1.5)), 1 / 1.5,
     25 / 338, 0.0),
    ("TIR inside glass at 45 deg", 45.0, 1.5, 1.0, 0.0),
    ("TIR inside glass at 80 deg", 80.0, 1.5, 1.0, 0.0),
    ("grazing incidence, air to glass", 90.0, 1 / 1.5, 1.0, 0.0),
    ("index matched (eta = 1) at 30 deg", 30.0, 1.0, 0.0, 0.0),
)

#: Points where correct renderers legitimately disagree: name -> (default, accepted
#: values). At η = 1 and cos θi = 0 the reflectance is a 0/0 limit: R = 0 at every angle
#: for an index-matched interface (Mitsuba 3, the reference) but R → 1 at grazing for every
#: η ≠ 1 (pbrt-v4's ``FrDielectric`` returns 1). Every check that touches the point accepts
#: both values (the stability catalogue's ``fresnel-eta-one-grazing`` too); a declaration
#: in the implementation's ``conventions`` dict only changes the report.
CONVENTIONS = {"fresnel_index_matched_grazing": (0.0, (0.0, 1.0))}

#: Golden cases whose value is a convention: (label, degrees, eta, convention name, quantum).
CONVENTION_GOLDEN = (
    ("index matched (eta = 1) at grazing incidence: 0 (Mitsuba) or 1 (pbrt)", 90.0, 1.0,
     "fresnel_index_matched_grazing", 0.0),
)


def convention(s: Subject, name: str) -> float:
    """The implementation's declared value for convention ``name`` (default: the physical one).

    Raises
    ------
    ValueError
        For a declared value that is not one of the accepted alternatives.
    """
    default, allowed = CONVENTIONS[name]
    value = float((getattr(s.impl, "conventions", None) or {}).get(name, default))
    if value not in allowed:
        raise ValueError(f"conventions[{name!r}] must be one of {allowed}, got {value}")
    return value


def fresnel_bound(cos_i: np.ndarray, cos_t: np.ndarray, eta: np.ndarray, u: float) -> np.ndarray:
    """Allowed error of ``R``: ``C·u·(1 + |∂R/∂cos θt|·(1 + η²)/cos θt)``.

    ``cos θt`` carries an error ``~u(1 + η²)/cos θt`` in any straightforward evaluation;
    the rest of the formula is well conditioned.
    """
    sens = oracle.fresnel_ct_sensitivity(cos_i, cos_t, eta)
    sens = np.where(cos_t > 0, sens, 0.0)  # under TIR R = 1 exactly
    ct = np.maximum(cos_t, math.sqrt(u))
    return C_FRESNEL * u * (1.0 + sens * (1.0 + eta * eta) / ct)


def _fresnel_answers(cos_i: np.ndarray, eta: np.ndarray, dt: np.dtype) -> dict[str, np.ndarray]:
    cos_i, eta = round_to(dt, cos_i), round_to(dt, eta)
    R, T, cos_t, k = oracle.fresnel_exact(cos_i, eta)
    return {"cos_i": cos_i, "eta": eta, "R": R, "T": T, "cos_t": cos_t, "k": k}


@functools.lru_cache(maxsize=4)
def _energy_table(dtype_name: str) -> dict[str, np.ndarray]:
    c = cases.cosines()
    rng = np.random.default_rng(7)
    cs, es = [], []
    for eta in cases.ETAS:
        extra = np.cos(cases.critical_angles(eta, 20, rng)) if eta > 1 else np.empty(0)
        cc = np.concatenate([c, extra])
        cs.append(cc)
        es.append(np.full(len(cc), eta))
    return _fresnel_answers(np.concatenate(cs), np.concatenate(es), np.dtype(dtype_name))


@functools.lru_cache(maxsize=4)
def _near_special_table(dtype_name: str) -> dict[str, np.ndarray]:
    return _fresnel_answers(*cases.near_special_incidences(), np.dtype(dtype_name))


@check("fresnel_golden", "energy", {"fresnel"},
       "golden reflectances at η = 1.5: 0.04 normal, 0.0502399110122 at 45°, "
       "0.387704354691473 at 80°, Brewster, TIR gives 1; η = 1 grazing: 0 or 1")
def fresnel_golden(s: Subject) -> Outcome:
    labels, got, want, bounds, cin, ein = [], [], [], [], [], []
    conv = [(label, deg, eta, CONVENTIONS[name][1], quantum)
            for label, deg, eta, name, quantum in CONVENTION_GOLDEN]
    declared = {name: convention(s, name) for *_, name, _ in CONVENTION_GOLDEN}
    rows = [(label, deg, eta, (value,), quantum) for label, deg, eta, value, quantum in GOLDEN]
    for label, deg, eta, values, quantum in rows + conv:
        c64 = 0.0 if deg == 90.0 else math.cos(math.radians(deg))
        c = s.exact([c64])
        e = float(s.exact(eta))
        r = s.fresnel(c, e)  # scalar eta: the protocol allows float or (N,)
        R_at, _, ct, _ = oracle.fresnel_exact(c, np.array([e]))
        R_64, _, _, _ = oracle.fresnel_exact(np.array([c64]), np.array([eta]))
        shift = abs(R_at[0] - R_64[0])  # effect of rounding the inputs to the working dtype
        b = fresnel_bound(c, ct, np.array([e]), s.u)[0] + quantum + shift
        labels.append(label)
        got.append(r[0])
        want.append(min(values, key=lambda v: abs(r[0] - v)))  # nearest accepted value
        bounds.append(b)
        cin.append(c[0])
        ein.append(e)
    got, want = np.array(got), np.array(want)
    out = tagged(worst_case(np.abs(got - want), np.array(bounds),
                            {"case": np.array(labels), "cos_i": np.array(cin),
                             "eta": np.array(ein), "R": got, "golden": want}, "|R − golden|"),
                 "forward")
    name = CONVENTION_GOLDEN[0][3]
    seen = got[len(rows)]
    follows = "pbrt (1)" if seen == 1.0 else "Mitsuba (0)" if seen == 0.0 else f"neither ({seen!r})"
    agree = "" if seen == declared[name] else ", not the declared one"
    out.message += (f"; η = 1 grazing: R = {seen:.3g}, the {follows} convention"
                    f" (declared {declared[name]:g}{agree})")
    return out


def _fresnel_backward(cos_i: np.ndarray, eta: np.ndarray, r: np.ndarray, dtype: np.dtype,
                      u: float) -> tuple[np.ndarray, np.ndarray]:
    """Distance of ``r`` from the exact reflectances of inputs within K ulps, and its slack."""
    lo, hi = oracle.fresnel_box(cos_i, eta, oracle.scalar_box(cos_i, dtype),
                                oracle.scalar_box(eta, dtype))
    err = np.maximum(0.0, np.maximum(lo - r, r - hi))
    return np.where(np.isfinite(r), err, np.inf), np.full(len(r), C_FRESNEL * u)


def _energy_outcome(s: Subject, tab: dict[str, np.ndarray]) -> Outcome:
    c, eta = tab["cos_i"], tab["eta"]
    with np.errstate(all="ignore"):
        r = s.fresnel(c, eta)
        err_f = np.where(np.isfinite(r), np.abs(r + tab["T"] - 1.0), np.inf)
    bound_f = fresnel_bound(c, tab["cos_t"], eta, s.u)
    err, bound, kind = forward_or_backward(
        err_f, bound_f, lambda m: _fresnel_backward(c[m], eta[m], r[m], s.dtype, s.u))
    return worst_tagged(err, bound, kind,
                        {"cos_i": c, "eta": eta, "R": r, "T_exact": tab["T"], "R_exact": tab["R"]},
                        "|R + T − 1|")


@check("fresnel_energy", "energy", {"fresnel"},
       "R + T = 1, T from the transmission amplitudes with the flux factor; R = 1 under TIR "
       "(forward bound, else backward: R exact for inputs within K ulps)")
def fresnel_energy(s: Subject) -> Outcome:
    return _energy_outcome(s, _energy_table(s.dtype.name))


@check("fresnel_near_special", "energy", {"fresnel"},
       "R + T = 1 as fresnel_energy at η = 1 ± 10^-k (k = 1..15) for cos θi from 1 down to "
       "10^-15 and 0, and at the critical angle ± 10^-k")
def fresnel_near_special(s: Subject) -> Outcome:
    return _energy_outcome(s, _near_special_table(s.dtype.name))


@check("fresnel_reciprocity", "energy", {"fresnel"},
       "Stokes reciprocity F(θi, η) = F(θt, 1/η)")
@forward_bound
def fresnel_reciprocity(s: Subject) -> Outcome:
    tab = _energy_table(s.dtype.name)
    c, eta, k, ct = tab["cos_i"], tab["eta"], tab["k"], tab["cos_t"]
    keep = (k > tir_band(eta, s.u)) & (eta != 1.0)
    c, eta, ct = c[keep], eta[keep], ct[keep]
    c2, eta2 = s.exact(ct), s.exact(1.0 / eta)
    R2x, _, ct2, k2 = oracle.fresnel_exact(c2, eta2)
    back = np.abs(k2) > tir_band(eta2, s.u)  # the return trip may itself be near-critical
    r1, r2 = s.fresnel(c, eta), s.fresnel(c2, eta2)
    exact_gap = np.abs(tab["R"][keep] - R2x)  # nonzero only through rounding cos θt
    bound = (fresnel_bound(c, ct, eta, s.u) + fresnel_bound(c2, ct2, eta2, s.u) + exact_gap)
    return worst_case(np.abs(r1 - r2)[back], bound[back],
                      {"cos_i": c[back], "eta": eta[back], "cos_t": c2[back], "F_forward": r1[back],
                       "F_reverse": r2[back]}, "|F(θi, η) − F(θt, 1/η)|")
