"""Snell's law and total internal reflection, against an mpmath oracle.

Error bounds are multiples of the unit roundoff ``u`` scaled by the conditioning of each
case: near the critical angle ``cos θt = sqrt(1 − η² sin²θi)`` loses accuracy like
``u·η²/cos θt`` (relative error ``~u/cos²θt``), which is intrinsic, not a defect.
Cases whose exact ``k = 1 − η² sin²θi`` lies within :func:`tir_band` of 0 may go either
way and are excluded from the TIR-sensitive comparisons (their count is reported).
"""

from __future__ import annotations

import numpy as np

from .. import oracle
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._common import (
    dot,
    forward_bound,
    forward_or_backward,
    near_special_refraction_table,
    norm,
    refraction_table,
    sin_between,
    tagged,
    tir_band,
    unit,
    worst_tagged,
)

#: Bound multiplier for the well-conditioned quantities (sines, coplanarity, length).
C_SNELL = 16.0
#: Bound multiplier for the direction against the oracle (times the conditioning).
C_ORACLE = 16.0


def _scale(eta: np.ndarray) -> np.ndarray:
    """Magnitude of the terms of either trip, forward (η) or back (1/η)."""
    return (1 + eta + 1 / eta) ** 2


def _forward(s: Subject) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
    """Cases, impl's ``t`` and ``tir``, and the mask of rows clearly transmitted."""
    tab = refraction_table(s.dtype.name)
    t, tir = s.refract(tab["d"], tab["n"], tab["eta"])
    clear = tab["k"] > tir_band(tab["eta"], s.u)
    return tab, t, tir, clear & ~tir


def _rows(tab: dict[str, np.ndarray], m: np.ndarray, **extra: np.ndarray) -> dict:
    out = {k: tab[k][m] for k in ("d", "n", "eta")}
    out.update({k: v[m] for k, v in extra.items()})
    return out


@check("snell_law", "snell", {"refract"},
       "n1 sin θ1 = n2 sin θ2 (η sin θi = sin θt) and t crosses the surface")
@forward_bound
def snell_law(s: Subject) -> Outcome:
    tab, t, tir, m = _forward(s)
    d, n, eta = tab["d"][m], tab["n"][m], tab["eta"][m]
    err = np.abs(eta * sin_between(d, n) - sin_between(t[m], n))
    err = err + np.maximum(0.0, dot(t[m], n) / norm(t[m]))  # wrong side counts as error
    return worst_case(err, C_SNELL * s.u * (1 + eta) ** 2, _rows(tab, m, t=t),
                      "|η sin θi − sin θt|")


@check("snell_coplanar", "snell", {"refract"}, "d, n and t are coplanar: |(d × n)·t| = 0")
@forward_bound
def snell_coplanar(s: Subject) -> Outcome:
    tab, t, tir, m = _forward(s)
    d, n, eta = tab["d"][m], tab["n"][m], tab["eta"][m]
    err = np.abs(dot(np.cross(unit(d), n), t[m])) / norm(t[m])
    return worst_case(err, C_SNELL * s.u * (1 + eta), _rows(tab, m, t=t), "|(d×n)·t|")


@check("snell_unit", "snell", {"refract"}, "transmitted direction has unit length")
@forward_bound
def snell_unit(s: Subject) -> Outcome:
    tab, t, tir, m = _forward(s)
    eta = tab["eta"][m]
    return worst_case(np.abs(norm(t[m]) - 1.0), C_SNELL * s.u * _scale(eta),
                      _rows(tab, m, t=t), "||t| − 1|")


@check("snell_reversible", "snell", {"refract"},
       "reversibility: refracting −t back through −n with 1/η gives −d")
@forward_bound
def snell_reversible(s: Subject) -> Outcome:
    tab, t, tir, m = _forward(s)
    d, n, eta, cos_i = tab["d"][m], tab["n"][m], tab["eta"][m], tab["cos_i"][m]
    inv = s.exact(1.0 / eta)
    # The reversed ray -t meets the surface from the other side (normal -n) and leaves as -d.
    back, back_tir = s.refract(-s.exact(t[m]), -n, inv)
    back = -back
    # Going back, k' = cos²θi: grazing incidence makes the return trip near-critical.
    ok_back = cos_i**2 > tir_band(inv, s.u)
    err = np.where(back_tir, np.inf, np.max(np.abs(back - unit(d)), axis=1))[ok_back]
    # The return trip has k' ≈ cos²θi, so its cos θ carries ~u·(1/η)²/cos θi.
    bound = (C_SNELL * s.u * _scale(eta) * (1 + 1 / np.maximum(cos_i, 1e-300)))[ok_back]
    rows = {"d": d, "n": n, "eta": eta, "t": t[m], "back": back, "back_tir": back_tir}
    return worst_case(err, bound, {k: v[ok_back] for k, v in rows.items()},
                      "|−refract(−t, −n, 1/η) − d|")


def _snell_backward(tab: dict[str, np.ndarray], t: np.ndarray, tir: np.ndarray,
                    dtype: np.dtype, u: float) -> tuple[np.ndarray, np.ndarray]:
    """Backward acceptance of refracted rows: distance of ``t`` from the exact answers of
    inputs within K ulps (the range of ``cos θt`` over the box, plus ``C·u·(1 + η)`` for
    the well-conditioned rest); TIR is exact where the box reaches ``k <= 0``."""
    eta = tab["eta"]
    dc = oracle.cos_i_box(tab["d"], tab["n"], dtype)
    de = oracle.scalar_box(eta, dtype)
    k_lo, k_hi, ct_lo, ct_hi = oracle.snell_box(tab["cos_i"], eta, dc, de)
    ct = tab["cos_t"]
    # every component of t moves with cos θt (t = ηd + (η cos θi − cos θt) n) and, to first
    # order, by η·|Δd| + cos θi·|Δη| + η|Δ cos θi| with the inputs
    spread = np.maximum(np.abs(ct_hi - ct), np.abs(ct - ct_lo))
    slack = C_ORACLE * u * (1 + eta) + eta * (dc + oracle.K_ULPS * 2 * u) + de
    err = np.max(np.abs(t - tab["t"]), axis=1)
    err = np.where(tir, np.where(k_lo <= 0, 0.0, np.inf), err)
    return err, spread + slack


def _oracle_outcome(s: Subject, tab: dict[str, np.ndarray], t: np.ndarray, tir: np.ndarray
                    ) -> Outcome:
    """``t`` against the oracle on the exactly transmitted rows: forward, else backward."""
    m = tab["k"] > 0  # exactly transmitted (the exact TIR rows are the TIR flag's)
    sub = {k: v[m] for k, v in tab.items()}
    eta, ct = sub["eta"], sub["cos_t"]
    with np.errstate(all="ignore"):
        err_f = np.where(tir[m], np.inf, np.max(np.abs(t[m] - sub["t"]), axis=1))
        err_f = np.where(np.isfinite(err_f), err_f, np.inf)
    bound_f = C_ORACLE * s.u * (1 + eta + (1 + eta**2) / ct)
    err, bound, kind = forward_or_backward(
        err_f, bound_f, lambda r: _snell_backward({k: v[r] for k, v in sub.items()}, t[m][r],
                                                  tir[m][r], s.dtype, s.u))
    return worst_tagged(err, bound, kind,
                        {"d": sub["d"], "n": sub["n"], "eta": eta, "t": t[m], "tir": tir[m],
                         "t_exact": sub["t"], "cos_t_exact": ct}, "|t − t_exact|")


def _tir_outcome(s: Subject, tab: dict[str, np.ndarray], t: np.ndarray, tir: np.ndarray
                 ) -> Outcome:
    """The TIR flag against the exact sign of ``k`` outside the rounding band; transmitted
    directions must be finite."""
    k, eta = tab["k"], tab["eta"]
    band = tir_band(eta, s.u)
    clear = np.abs(k) > band
    wrong = clear & (tir != (k < 0))
    err = np.where(wrong, np.abs(k), 0.0)[clear]
    rows = {"d": tab["d"], "n": tab["n"], "eta": eta, "tir": tir, "k_exact": k}
    out = tagged(worst_case(err, band[clear], {a: v[clear] for a, v in rows.items()},
                            "|1 − η² sin²θi| of a misclassified case"), "forward")
    nan = clear & ~tir & ~np.all(np.isfinite(t), axis=1)
    if nan.any():
        i = int(np.flatnonzero(nan)[0])
        out.passed = False
        out.message += f"; {int(nan.sum())} transmitted directions are not finite (e.g. case {i})"
    return out


@check("snell_oracle", "snell", {"refract"},
       "t agrees with the mpmath oracle within C·u·(1 + η + (1 + η²)/cos θt) (forward), "
       "else is the exact t of inputs within K ulps (backward; near-critical rows included)")
def snell_oracle(s: Subject) -> Outcome:
    tab = refraction_table(s.dtype.name)
    t, tir = s.refract(tab["d"], tab["n"], tab["eta"])
    return _oracle_outcome(s, tab, t, tir)


@check("tir_condition", "tir", {"refract"},
       "tir is reported exactly when η sin θi > 1 (outside the rounding band)")
def tir_condition(s: Subject) -> Outcome:
    tab = refraction_table(s.dtype.name)
    t, tir = s.refract(tab["d"], tab["n"], tab["eta"])
    return _tir_outcome(s, tab, t, tir)


@check("snell_near_special", ("snell", "tir"), {"refract"},
       "η = 1 ± 10^-k (k = 1..15) at every incidence down to cos θi = 10^-15 and 0, and the "
       "critical angle ± 10^-k: t against the oracle (forward, else backward) and the TIR flag")
def snell_near_special(s: Subject) -> Outcome:
    tab = near_special_refraction_table(s.dtype.name)
    with np.errstate(all="ignore"):
        t, tir = s.refract(tab["d"], tab["n"], tab["eta"])
    return combine(_oracle_outcome(s, tab, t, tir), _tir_outcome(s, tab, t, tir))


#: Relative indices (> 1) whose critical angle is located by bisection.
CRITICAL_ETAS = np.array([1.0001, 1.05, 1.2, 1.333, 1.5, 2.0, 2.42, 4.0, 10.0])


@check("tir_critical_angle", "tir", {"refract"},
       "the onset of TIR, located by bisection, is asin(1/η); never TIR for η < 1")
@forward_bound
def tir_critical_angle(s: Subject) -> Outcome:
    eta = s.exact(CRITICAL_ETAS)
    m = len(eta)
    n = np.tile([0.0, 0.0, 1.0], (m, 1))

    def tir_at(theta: np.ndarray) -> np.ndarray:
        d = s.exact(np.stack([np.sin(theta), np.zeros(m), -np.cos(theta)], axis=1))
        return s.refract(d, n, eta)[1]

    lo, hi = np.zeros(m), np.full(m, np.pi / 2)
    ends = np.concatenate([tir_at(lo), tir_at(hi)])
    tc = np.arcsin(1.0 / eta)
    # Rounding band in k mapped to angle (dk/dθ = 2η cos θc at the critical angle),
    # plus the rounding of the input direction.
    bound = tir_band(eta, s.u) / (2 * eta * np.cos(tc)) + 8 * s.u
    if ends[:m].any() or not ends[m:].all():
        bad = int(np.flatnonzero(ends[:m] | ~ends[m:])[0])
        first = Outcome(False, np.inf, float(bound[bad]), {"eta": eta[bad],
                        "tir_at_normal": ends[bad], "tir_at_grazing": ends[m + bad]}, m,
                        "TIR must be off at normal incidence and on at grazing incidence")
    else:
        for _ in range(64):
            mid = 0.5 * (lo + hi)
            on = tir_at(mid)
            hi, lo = np.where(on, mid, hi), np.where(on, lo, mid)
        measured = 0.5 * (lo + hi)
        first = worst_case(np.abs(measured - tc), bound,
                           {"eta": eta, "measured": measured, "asin(1/eta)": tc},
                           "|θc measured − asin(1/η)|")
    # From the less dense side (η < 1) there is no TIR, even at exactly grazing incidence.
    inv = s.exact(1.0 / CRITICAL_ETAS)
    theta = np.array([np.pi / 2 - 1e-6, np.pi / 2 - 1e-12, np.pi / 2])
    th = np.repeat(theta, m)
    d = s.exact(np.stack([np.sin(th), np.zeros(th.size), -np.cos(th)], axis=1))
    d[th == np.pi / 2] = [1.0, 0.0, 0.0]
    _, tir = s.refract(d, np.tile([0.0, 0.0, 1.0], (th.size, 1)), np.tile(inv, 3))
    second = worst_case(tir.astype(float), 0.5, {"eta": np.tile(inv, 3), "d": d, "tir": tir},
                        "TIR flag")
    wrong = int(np.count_nonzero(tir))
    # a flag, not a measured error: say what it counts (the generic "worst … x bound" garbles)
    second.message = (f"TIR reported for η < 1 in {wrong} of {tir.size} cases up to grazing "
                      f"incidence (there is none from the less dense side)" if wrong else
                      f"no TIR reported for η < 1 ({tir.size} cases up to grazing incidence)")
    return combine(first, second)
