"""The stability checks: one registered check per family, one record per named case.

Each check evaluates every case of its family (:mod:`optics_checks.stability.catalogue`)
against the mpmath oracle and returns the worst case (largest error/bound ratio) as the
counterexample, with one record per case in ``details``: the case id, the error (and in
units of ``u``), the bound, the ratio and a status (``passed``, ``failed``, ``ambiguous``
where either answer is legitimate, ``n/a`` where the inputs do not exist in the dtype).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from typing import Any

import mpmath
import numpy as np
from mpmath import mp, mpf

from .. import shapes as oracles
from ..checks.energy import fresnel_bound
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, jsonable
from . import oracle as O
from . import spawned
from .catalogue import Case, by_family

#: Multipliers of the bounds (see each family's ``bound`` text in the catalogue).
C_POLY = 32.0
C_HIT = 16.0
C_REFR = 16.0
C_NORM = 8.0
C_SPAWN = spawned.C_NEIGHBOUR


def _record(case: Case, error: float, bound: float, u: float, status: str | None = None,
            note: str = "", **extra: Any) -> dict[str, Any]:
    ratio = (0.0 if error == 0 else math.inf) if bound == 0 else error / bound
    if math.isnan(ratio):
        ratio = math.inf
    if status is None:
        status = "passed" if ratio <= 1.0 else "failed"
    return {"id": case.id, "status": status, "error": error, "error_u": error / u,
            "bound": bound, "ratio": ratio if status not in ("ambiguous", "n/a") else 0.0,
            "note": note, **extra}


def _outcome(records: list[dict[str, Any]], what: str, kind: str = "forward") -> Outcome:
    """Worst record; ``kind`` (forward or backward) names the bound in the message."""
    worst = max(records, key=lambda r: r["ratio"])
    bad = [r for r in records if r["status"] == "failed"]
    amb = sum(r["status"] == "ambiguous" for r in records)
    na = sum(r["status"] == "n/a" for r in records)
    tail = "".join([f"; {amb} ambiguous (either answer accepted)" if amb else "",
                    f"; {na} not representable in this dtype" if na else ""])
    if bad:
        msg = (f"{len(bad)} of {len(records)} cases fail ({', '.join(r['id'] for r in bad)}); "
               f"worst {worst['id']}: {what} {worst['error']:.3g} = {worst['ratio']:.3g} x "
               f"{kind} bound")
    else:
        msg = (f"worst {worst['id']}: {what} {worst['error']:.3g} = {worst['ratio']:.3g} x "
               f"{kind} bound")
    return Outcome(not bad, float(worst["error"]), float(worst["bound"]), jsonable(worst),
                   len(records), msg + tail, details=jsonable(records))


# --- polynomials ---------------------------------------------------------------------------

@functools.lru_cache(maxsize=256)
def _clusters(coeffs: tuple[float, ...], u: float) -> list[dict]:
    with mp.workdps(O.DIGITS):
        return O.root_clusters(coeffs, u, C_POLY)


def _poly_coeffs(case: Case) -> list[float]:
    if "coeffs" in case.data:
        return [float(x) for x in case.data["coeffs"]]
    roots = []
    for r in case.data["roots"]:
        if isinstance(r, complex):
            roots += [mpmath.mpc(r.real, r.imag), mpmath.mpc(r.real, -r.imag)]
        else:
            roots.append(mpf(r))
    with mp.workdps(O.DIGITS):
        return [float(mpmath.re(c)) for c in O.poly_from_roots(roots)]


def _poly_record(case: Case, s: Subject, coeffs: np.ndarray, got: np.ndarray,
                 clusters: list[dict] | None = None) -> dict:
    """Record of one polynomial: reported roots matched to the exact clusters (computed
    here, or given precomputed by the same oracle)."""
    if not np.all(np.isfinite(coeffs)):
        return _record(case, 0.0, 1.0, s.u, "n/a", "coefficients overflow the dtype")
    if clusters is None:
        clusters = _clusters(tuple(float(c) for c in coeffs), s.u)
    # no radius below half the dtype's smallest subnormal: a subnormal root's backward
    # radius (4.7e-338 for a root 6.6e-324) is finer than the floats there, where even the
    # correctly rounded root is that far off (normal-range radii are >= 8u|x|, above it)
    floor = mpf(float(np.finfo(s.dtype).smallest_subnormal)) / 2
    clusters = [dict(cl, radius=max(cl["radius"], floor)) for cl in clusters]
    reported = sorted(float(x) for x in got if np.isfinite(x))
    centres = [mpmath.re(cl["centre"]) for cl in clusters]
    # each report goes to the nearest real cluster whose radius holds it
    near, dist = [], []
    for x in reported:
        # |x − Re centre| to each real cluster (computed once: the error below reuses it)
        xm = mpf(x)
        dx = {i: abs(xm - centres[i]) for i, cl in enumerate(clusters) if cl["real"]}
        dist.append(dx)
        # (a root 0 of a polynomial with no constant term has radius 0: distance 0 there)
        reach = sorted((float(dx[i] / cl["radius"]) if cl["radius"] else 0.0, i)
                       for i, cl in enumerate(clusters)
                       if cl["real"] and dx[i] <= cl["radius"])
        if not reach:
            return _record(case, math.inf, 0.0, s.u, note=f"spurious real root {x!r}",
                           reported=reported)
        near.append([i for _, i in reach])
    assign = [r[0] for r in near]
    if _count_fault(clusters, assign) is not None:
        # a report inside two clusters' radii may belong to either: the judge looks for
        # any assignment that keeps every count rule before it calls one broken
        assign = next((list(a) for a in itertools.product(*near)
                       if _count_fault(clusters, a) is None), assign)
    used = [assign.count(i) for i in range(len(clusters))]
    worst, wbound, note = 0.0, 1.0, ""
    ratio = 0.0
    for dx, bi in zip(dist, assign, strict=True):
        cl = clusters[bi]
        c_abs = abs(centres[bi])
        err = float(dx[bi] / (c_abs if c_abs else 1))
        bnd = float(cl["radius"] / (c_abs if c_abs else 1))
        if bnd and err / bnd >= ratio:
            ratio, worst, wbound = err / bnd, err, bnd
    for cl, k in zip(clusters, used, strict=True):
        # A real root of the given coefficients is never free to drop, repeated or not; a
        # cluster with no exactly real member (a complex pair closer to the axis than the
        # backward radius, together or each root alone) may be reported 0..m times.
        if cl["real"] and k == 0 and cl["exact_real"]:
            what = ("a simple real root" if cl["m"] == 1 else
                    f"a real root of multiplicity {cl['m']}")
            return _record(case, math.inf, 0.0, s.u, note=f"{what} is missing (dropped root)",
                           reported=reported)
        if k > cl["m"]:
            return _record(case, math.inf, 0.0, s.u, note="a root is reported too often",
                           reported=reported)
    multiple = [cl["m"] for cl in clusters if cl["real"] and cl["m"] > 1]
    if multiple:
        note = (f"clusters of {multiple} roots: 1..m real reports accepted (0 only for a "
                "cluster with no exactly real root)")
    return _record(case, worst, wbound, s.u, note=note, reported=reported,
                   unit="relative")


def _count_fault(clusters: list[dict], assign: Sequence[int]) -> str | None:
    """What count rule ``assign`` (cluster index per reported root) breaks, or None."""
    for i, cl in enumerate(clusters):
        k = sum(a == i for a in assign)
        if cl["real"] and k == 0 and cl["exact_real"]:
            return "missing"
        if k > cl["m"]:
            return "often"
    return None


def _ascending(case: Case, s: Subject, got: np.ndarray, rec: dict) -> dict:
    """``rec``, or a failure when the finite roots of ``got`` are not in ascending order
    (``solve_quadratic`` promises them sorted; the root matching itself is order-free)."""
    fin = got[np.isfinite(got)]
    if np.all(np.diff(fin) >= 0):
        return rec
    return _record(case, math.inf, 0.0, s.u, note=f"roots {got.tolist()} are not ascending "
                   "(the protocol promises sorted roots)", reported=got.tolist())


def _poly_family(s: Subject, family: str, degree: int) -> Outcome:
    cases = by_family(family)
    with np.errstate(over="ignore"):  # float32: cases 3, 19, 22, 24 overflow (reported n/a)
        coeffs = s.exact(np.array([_poly_coeffs(c) for c in cases]))
    finite = np.all(np.isfinite(coeffs), axis=1)
    got = np.full((len(cases), degree), np.nan)
    if finite.any():
        solve = s.solve_quadratic if degree == 2 else s.solve_quartic
        with np.errstate(all="ignore"):
            got[finite] = solve(coeffs[finite])
    recs = [_poly_record(c, s, coeffs[i], got[i]) for i, c in enumerate(cases)]
    if degree == 2:  # the protocol promises ascending roots: asserted, never sorted here
        recs = [_ascending(c, s, got[i], r) for i, (c, r) in enumerate(zip(cases, recs,
                                                                           strict=True))]
    # the cluster radius is a backward bound: how far the roots of coefficients within
    # C·u of the given ones can move (Wilkinson)
    return _outcome(recs, "relative root error", "backward")


_QUAD_IDS = ", ".join(c.id for c in by_family("quadratic"))
_QUARTIC_IDS = ", ".join(c.id for c in by_family("quartic"))


@check("stability_quadratic", "stability", {"solve_quadratic"},
       f"stable quadratic roots, bound C·u·cond per root; cases: {_QUAD_IDS}")
def stability_quadratic(s: Subject) -> Outcome:
    return _poly_family(s, "quadratic", 2)


@check("stability_quartic", "stability", {"solve_quartic"},
       "the 24 hard quartics of Algorithm 1010 (Orellana & De Michele 2020) and 3 pairs "
       "over a real root, real roots against 50-digit roots of the rounded coefficients; "
       f"cases: {_QUARTIC_IDS}")
def stability_quartic(s: Subject) -> Outcome:
    return _poly_family(s, "quartic", 4)


# --- single-ray intersections ---------------------------------------------------------------

def _round_shape(s: Subject, shape: dict) -> dict:
    return spawned._round_shape(s.dtype, shape)


@functools.lru_cache(maxsize=256)
def _hit_oracle(case_id: str, dtype_name: str) -> dict:
    case = next(c for fam in ("sphere", "cylinder_cone", "torus") for c in by_family(fam)
                if c.id == case_id)
    dt = np.dtype(dtype_name)
    shape = spawned._round_shape(dt, case.data["shape"])
    o, d = spawned._rnd(dt, case.data["o"]), spawned._rnd(dt, case.data["d"])
    t, cos = oracles.nearest([shape], o, d)
    margin = math.inf
    if shape["shape"] == "sphere":  # distance of the line from tangency (r − h)
        with mp.workdps(O.DIGITS):
            oc = O.vsub(O.vec(o), O.vec(shape["center"]))
            dv = O.vunit(O.vec(d))
            perp = O.vsub(oc, O.vmul(O.vdot(oc, dv), dv))
            margin = float(abs(mpf(shape["radius"]) - O.vnorm(perp)))
    return {"shape": shape, "o": o, "d": d, "t": t, "cos": cos, "margin": margin}


def _hit_family(s: Subject, family: str) -> Outcome:
    recs = []
    for case in by_family(family):
        ex = _hit_oracle(case.id, s.dtype.name)
        shape, o, d, t_ex = ex["shape"], ex["o"], ex["d"], ex["t"]
        with np.errstate(all="ignore"):
            t = float(s.intersect(shape, o[None, :], d[None, :])[0])
        centre = np.asarray(shape.get("center", shape.get("base", shape.get("point", [0.0] * 3))))
        if case.data.get("x_scale") == "object":
            x = float(shape.get("radius", 1.0))
        else:
            x = float(np.linalg.norm(o - centre))
        kappa = case.data.get("kappa", 1.0 + 1.0 / max(ex["cos"], 1e-300))
        band = C_HIT * s.u * x
        ambiguous = ex["margin"] <= band
        extra = {"t": t, "t_exact": t_ex, "unit": "absolute"}
        if math.isinf(t_ex):
            if math.isinf(t) or ambiguous:
                recs.append(_record(case, 0.0, 1.0, s.u, "ambiguous" if ambiguous and
                                    math.isfinite(t) else None, "miss", **extra))
            else:
                recs.append(_record(case, math.inf, 0.0, s.u, note="phantom hit", **extra))
            continue
        bound = C_HIT * s.u * (t_ex + x) * kappa
        if not math.isfinite(t):
            status = "ambiguous" if ambiguous else None
            recs.append(_record(case, math.inf if not ambiguous else 0.0,
                                0.0 if not ambiguous else bound, s.u, status,
                                "missed" + (" (within the tangency band)" if ambiguous else ""),
                                **extra))
            continue
        err = abs(t - t_ex)
        recs.append(_record(case, err, bound, s.u, note=f"relative {err / t_ex:.3g}",
                            rel_error=err / t_ex, **extra))
    return _outcome(recs, "|t − t*|")


def _ids(family: str) -> str:
    return ", ".join(c.id for c in by_family(family))


@check("stability_sphere", "stability", {"intersect"},
       f"ray–sphere hits: far, b = 0, limb grazing; cases: {_ids('sphere')}")
def stability_sphere(s: Subject) -> Outcome:
    return _hit_family(s, "sphere")


@check("stability_cylinder_cone", "stability", {"intersect"},
       f"cylinders and cones: axis-parallel rays, cap rims, apex; cases: {_ids('cylinder_cone')}")
def stability_cylinder_cone(s: Subject) -> Outcome:
    return _hit_family(s, "cylinder_cone")


@check("stability_torus", "stability", {"intersect"},
       f"ray–torus: far origins, near-tangent inner equator, hole; cases: {_ids('torus')}")
def stability_torus(s: Subject) -> Outcome:
    return _hit_family(s, "torus")


# --- refraction, Fresnel, vectors -------------------------------------------------------------

@functools.lru_cache(maxsize=64)
def _refr_oracle(case_id: str, dtype_name: str) -> dict:
    case = next(c for f in ("refraction", "robustness") for c in by_family(f) if c.id == case_id)
    dt = np.dtype(dtype_name)
    d, n = spawned._rnd(dt, case.data["d"]), spawned._rnd(dt, case.data["n"])
    eta = float(spawned._rnd(dt, case.data["eta"]))
    return {"d": d, "n": n, "eta": eta, **O.refract(d, n, eta)}


@check("stability_refraction", "stability", {"refract"},
       "refraction near the critical angle (1e-6, 1e-9 rad both sides), grazing, η = 1, "
       f"extreme η, normal incidence; cases: {_ids('refraction')}")
def stability_refraction(s: Subject) -> Outcome:
    return _refraction_family(s, "refraction")


@check("robustness_refraction", "robustness", {"refract", "robustness"},
       "opt-in (--only robustness; adapter declares robustness = True): inputs outside "
       "the protocol's domain, answered as if the normal were face-forwarded; cases: "
       f"{_ids('robustness')}")
def robustness_refraction(s: Subject) -> Outcome:
    return _refraction_family(s, "robustness")


def _refraction_family(s: Subject, family: str) -> Outcome:
    recs = []
    for case in by_family(family):
        ex = _refr_oracle(case.id, s.dtype.name)
        eta, k = ex["eta"], ex["k"]
        with np.errstate(all="ignore"):
            t, tir = s.refract(ex["d"][None, :], ex["n"][None, :], eta)
        t, tir = t[0], bool(tir[0])
        band = 8.0 * s.u * (1.0 + eta * eta)
        extra = {"t": t.tolist(), "tir": tir, "k_exact": k, "t_exact": ex["t"],
                 "unit": "absolute"}
        if abs(k) <= band:
            ok = tir or bool(np.all(np.isfinite(t)))
            recs.append(_record(case, 0.0 if ok else math.inf, 1.0, s.u,
                                "ambiguous" if ok else None,
                                f"|k| = {abs(k):.3g} within the TIR band {band:.3g}", **extra))
            continue
        if k < 0:
            recs.append(_record(case, 0.0 if tir else math.inf, 1.0 if tir else 0.0, s.u,
                                note="TIR required" + ("" if tir else ", not reported"),
                                **extra))
            continue
        if tir:
            recs.append(_record(case, math.inf, 0.0, s.u, note="false TIR", **extra))
            continue
        ct = ex["cos_t"]
        err = float(np.max(np.abs(t - np.asarray(ex["t"]))))
        bound = C_REFR * s.u * (1 + eta + (1 + eta * eta) / ct)
        n_unit = np.asarray(ex["n"]) / np.linalg.norm(ex["n"])
        ct_got = abs(float(np.dot(t, n_unit)))
        recs.append(_record(case, err, bound, s.u,
                            note=f"relative error of cos θt {abs(ct_got - ct) / ct:.3g}",
                            cos_t_exact=ct, **extra))
    return _outcome(recs, "|t − t*|")


@functools.lru_cache(maxsize=64)
def _fresnel_oracle(case_id: str, dtype_name: str) -> dict:
    case = next(c for c in by_family("fresnel") if c.id == case_id)
    dt = np.dtype(dtype_name)
    c = float(spawned._rnd(dt, case.data["cos_i"]))
    eta = float(spawned._rnd(dt, case.data["eta"]))
    with mp.workdps(O.DIGITS):
        k = 1 - mpf(eta) ** 2 * (1 - mpf(c) ** 2)
        ct = float(mp.sqrt(k)) if k > 0 else 0.0
    return {"cos_i": c, "eta": eta, "R": O.fresnel(c, eta), "cos_t": ct}


@check("stability_fresnel", "stability", {"fresnel"},
       "Fresnel at grazing incidence and η = 1 (the η = 1 grazing convention 0 vs 1 is "
       f"accepted either way, only there); cases: {_ids('fresnel')}")
def stability_fresnel(s: Subject) -> Outcome:
    recs = []
    for case in by_family("fresnel"):
        ex = _fresnel_oracle(case.id, s.dtype.name)
        c, eta = ex["cos_i"], ex["eta"]
        with np.errstate(all="ignore"):
            r = float(s.fresnel(np.array([c]), np.array([eta]))[0])
        bound = float(fresnel_bound(np.array([c]), np.array([ex["cos_t"]]), np.array([eta]),
                                    s.u)[0])
        accept = case.data.get("accept", [ex["R"]])
        err = min(abs(r - a) for a in accept)
        note = (f"convention: R = {r:.3g} (accepted {accept})" if "accept" in case.data else "")
        recs.append(_record(case, err if math.isfinite(r) else math.inf, bound, s.u, note=note,
                            R=r, R_exact=ex["R"], cos_i=c, eta=eta, unit="absolute"))
    return _outcome(recs, "|R − R*|")


@check("stability_vectors", "stability", {"normalize"},
       f"normalising tiny, huge, subnormal and largest-finite vectors; cases: {_ids('vectors')}")
def stability_vectors(s: Subject) -> Outcome:
    recs = []
    for case in by_family("vectors"):
        v = s.exact(np.array([case.data["v"][s.dtype.name]]))
        exact = np.array(O.unit(v[0]))
        with np.errstate(all="ignore"):
            got = s.normalize(v)[0]
        err = float(np.max(np.abs(got - exact)))
        recs.append(_record(case, err if np.all(np.isfinite(got)) else math.inf, C_NORM * s.u,
                            s.u, v=v[0].tolist(), got=got.tolist(), unit="absolute"))
    return _outcome(recs, "max |v̂ − v̂*|")


# --- self-intersection ---------------------------------------------------------------------------

@check("stability_self_intersection", "stability", {"intersect_spawned"},
       "rays spawned from hit points on every shape at scales 1e-8..1e8 under random "
       "translations never re-hit their own surface, thin shells 1e-5 thick are not skipped, "
       f"no shadow acne at grazing light; cases: {_ids('self_intersection')}")
def stability_self_intersection(s: Subject) -> Outcome:
    recs = []
    for case in by_family("self_intersection"):
        worst: dict[str, Any] | None = None
        n_rays = n_bad = 0
        for b in spawned.rays(case.data["kind"], s.dtype.name):
            with np.errstate(all="ignore"):
                t = s.intersect_spawned(b["shapes"], b["surface"], b["points"], b["directions"])
            t_ex, pmax = b["t"], b["pmax"]
            hit = np.isfinite(t_ex)
            with np.errstate(all="ignore"):
                bound = np.where(hit, C_SPAWN * s.u * pmax / np.maximum(b["ndot"], 1e-300)
                                 + C_HIT * s.u * (np.where(hit, t_ex, 0) + pmax)
                                 * (1 + 1 / np.maximum(b["cos_hit"], 1e-300)), 0.0)
                err = np.where(hit, np.abs(t - t_ex), np.where(np.isfinite(t), np.abs(t), 0.0))
                # a NaN is no answer: neither a miss nor a hit (the protocol returns t or inf)
                err = np.where((hit & ~np.isfinite(t)) | np.isnan(t), np.inf, err)
                ratio = np.where(bound > 0, err / np.where(bound > 0, bound, 1),
                                 np.where(err > 0, np.inf, 0.0))
            n_rays += len(t)
            n_bad += int(np.count_nonzero(ratio > 1))
            i = int(np.argmax(ratio))
            if worst is None or ratio[i] > worst["ratio"]:
                kind = ("NaN" if np.isnan(t[i]) else
                        "re-hit" if not hit[i] and np.isfinite(t[i]) else
                        "missed" if hit[i] and not np.isfinite(t[i]) else "t error")
                worst = {"ratio": float(ratio[i]), "error": float(err[i]),
                         "bound": float(bound[i]), "what": kind, "t": float(t[i]),
                         "t_exact": float(t_ex[i]), "point": b["points"][i].tolist(),
                         "direction": b["directions"][i].tolist(), "shapes": b["shapes"],
                         "surface": b["surface"]}
        assert worst is not None
        bad = worst["ratio"] > 1
        note = f"{n_bad} of {n_rays} rays fail; worst: {worst['what']}"
        recs.append(_record(case, worst["error"], worst["bound"], s.u, None if bad else "passed",
                            note, rays=n_rays, failing_rays=n_bad,
                            **{k: v for k, v in worst.items() if k not in ("ratio", "error",
                                                                             "bound")}))
    return _outcome(recs, "error")
