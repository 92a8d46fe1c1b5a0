"""Sizes of survivors' changes, for the accuracy-only verdicts of ``benchmarks/mutation.py``
(docs/function-checks.md §4): a mutant's function beside the original's on seeded inputs.

Usage::

    python benchmarks/mutation_sizes.py roots 91 160     # quartics and quadratics
    python benchmarks/mutation_sizes.py torus 1691 1713  # Torus.roots on random rays
    python benchmarks/mutation_sizes.py vec 874          # norm / normalize, mixed batches
    python benchmarks/mutation_sizes.py judge 319 471    # wider quartics, judged (mpmath)
    python benchmarks/mutation_sizes.py triage-roots|triage-shadow|triage-shapes|triage-surface \
        docs/data/mutation-functions-census.jsonl        # the measured triage, rows to stdout

``roots``: on the 624 rows of ``roots_quartic_corpus``'s data, 20,000 torus-ray quartics
(random rays at scales 1e-3, 1, 1e3, recorded from ``Torus.roots``) and 20,000 products of
real roots (magnitudes 1e-4..1e4, half with a pair 1e-12..1e-2 apart), and on 20,000
quadratics (half within 1e-16..1e-8 of a double root): per corpus, the rows whose number
of real roots changes, the rows changed at all, and the largest change relative to the
row's largest root. ``torus``: 21,000 rays (3 scales): rays whose hit count changes, the
largest |Δt|/(R + r). ``judge``: six wider quartic families (:func:`_hunt_families`),
the changed rows judged by the corpus's rule (:func:`judge`). ``vec``: 200,000 rows of
magnitudes 1e-300..1e300 and 200,000 of order 1: the largest relative change of
``norm``, absolute of ``normalize``.
"""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks import mutation as M  # noqa: E402


def _module(m, name: str, package: str) -> types.ModuleType:
    """The mutated source of ``m`` as a fresh module (shape classes registered aside)."""
    from reference_tracer.shapes import SHAPES

    mod = types.ModuleType(name)
    mod.__package__ = package
    saved = dict(SHAPES)
    SHAPES.clear()
    try:
        exec(compile(M.mutated_source(m), m.file, "exec"), mod.__dict__)
    finally:
        SHAPES.clear()
        SHAPES.update(saved)
    return mod


def _root_corpora(rng: np.random.Generator) -> dict:
    import reference_tracer.shapes.torus as T
    from reference_tracer.shapes import build

    data = json.loads((ROOT / "optics_checks/checks/data/quartic_corpus.json").read_text())
    c = np.asarray(data["coeffs"], dtype=np.float64)
    corp: dict = {"corpus": c[:, 1:] / c[:, :1]}
    rec = []
    real = T.quartic

    def grab(coeffs, pair_tol=None):
        rec.append((np.stack(coeffs, axis=1), pair_tol))
        return real(coeffs, pair_tol=pair_tol)

    T.quartic = grab
    try:
        for s in (1e-3, 1.0, 1e3):
            tor = build({"shape": "torus", "center": [0.1 * s, -0.2 * s, 0.05 * s],
                         "axis": [0.3, 0.2, 0.9], "major_radius": s, "minor_radius": 0.35 * s})
            tgt = tor.centre + 1.4 * s * rng.uniform(-1, 1, (3, 7000))
            o = tor.centre + 4 * s * rng.normal(size=(3, 7000))
            d = tgt - o
            tor.roots(o, d / np.linalg.norm(d, axis=0))
    finally:
        T.quartic = real
    corp["torus"] = (np.concatenate([r[0] for r in rec]),
                     np.concatenate([np.broadcast_to(r[1], (r[0].shape[0],)) for r in rec]))
    n = 20000
    r = rng.choice([-1, 1], (n, 4)) * 10 ** rng.uniform(-4, 4, (n, 4))
    near = rng.random(n) < 0.5
    r[near, 1] = r[near, 0] * (1 + 10 ** rng.uniform(-12, -2, near.sum()))
    corp["clustered"] = np.array([np.poly(x) for x in r])[:, 1:]
    qa = np.stack([np.ones(n), rng.normal(size=n) * 10 ** rng.uniform(-3, 3, n),
                   rng.normal(size=n)], 1)
    h = n // 2
    qa[:h, 2] = qa[:h, 1] ** 2 / 4 * (1 + rng.choice([-1, 1], h) * 10 ** rng.uniform(-16, -8, h))
    corp["quadratic"] = qa
    return corp


def _solve(mod, corp: dict, key: str) -> np.ndarray:
    v = corp[key]
    with np.errstate(all="ignore"):
        if key == "quadratic":
            return mod.quadratic(*v.T).T
        if key == "torus":
            return mod.quartic(tuple(v[0].T), pair_tol=v[1]).T
        return mod.quartic(tuple(v.T)).T


def _compare(g0: np.ndarray, g1: np.ndarray) -> tuple[int, int, float]:
    """(rows whose real-root count changed, rows changed, max change / largest |root|)."""
    f0, f1 = np.isfinite(g0), np.isfinite(g1)
    cnt = f0.sum(1) != f1.sum(1)
    s0 = np.sort(np.where(f0, g0, np.inf), 1)
    s1 = np.sort(np.where(f1, g1, np.inf), 1)
    scale = np.max(np.where(f0, np.abs(g0), 0.0), 1)[:, None]
    with np.errstate(all="ignore"):
        rel = np.where(np.isfinite(s0) & np.isfinite(s1),
                       np.abs(s1 - s0) / np.where(scale > 0, scale, 1.0), 0.0)
    changed = (~((s0 == s1) | (~np.isfinite(s0) & ~np.isfinite(s1)))).any(1)
    return int(cnt.sum()), int(changed.sum()), float(np.max(np.where(cnt[:, None], 0.0, rel)))


def roots(ms: list) -> None:
    import reference_tracer.roots as R

    corp = _root_corpora(np.random.default_rng(29))
    base = {k: _solve(R, corp, k) for k in corp}
    for m in ms:
        mod = _module(m, "reference_tracer.roots", "reference_tracer")
        parts = [f"{k}: {_compare(base[k], _solve(mod, corp, k))}" for k in corp]
        print(m.id, m.function, m.line, m.before, "->", m.after, " | ".join(parts), flush=True)


def _hunt_families(rng: np.random.Generator, n: int = 2000) -> dict:
    """Exact roots (n, 4) of the families the ``judge`` kind searches: wider than the
    corpus's (magnitudes 1e-6..1e6, a root 1e6..1e9 times larger, complex pairs near the
    axis), where a spoiled Ferrari path's fallbacks may lose accuracy."""
    def sg(*shape):
        return rng.choice([-1.0, 1.0], shape)

    fams = {"simple-wide": (10 ** rng.uniform(-6, 6, (n, 4)) * sg(n, 4)).astype(complex)}
    r = 10 ** rng.uniform(-5, 5, (n, 4)) * sg(n, 4)
    pair = r.astype(complex)
    pair[:, 2] = r[:, 2] + 1j * np.abs(r[:, 3])
    pair[:, 3] = np.conj(pair[:, 2])
    fams["pair-wide"] = pair
    c = 10 ** rng.uniform(-3, 0, n) * sg(n)
    gap = np.where(rng.random(n) < 0.5, 0.0, 10 ** rng.uniform(-12, -3, n))
    fams["spread-extreme"] = np.stack([c, c * (1 + gap), c * 10 ** rng.uniform(-1, 1, n) * sg(n),
                                       np.abs(c) * 10 ** rng.uniform(6, 9, n) * sg(n)], 1
                                      ).astype(complex)
    fams["double+huge"] = np.stack([c, c, c * 10 ** rng.uniform(-1, 1, n) * sg(n),
                                    np.abs(c) * 10 ** rng.uniform(6, 9, n) * sg(n)], 1
                                   ).astype(complex)
    x = 10 ** rng.uniform(-2, 3, (n, 3)) * sg(n, 3)
    y = np.abs(x[:, 2]) * 10 ** rng.uniform(-12, -6, n)
    fams["near-real-pair"] = np.stack([x[:, 0], x[:, 1], x[:, 2] + 1j * y, x[:, 2] - 1j * y], 1)
    base, ratio = 10 ** rng.uniform(-4, 0, n), 10 ** rng.uniform(1, 3, n)
    fams["ladder"] = (np.stack([base, base * ratio, base * ratio ** 2, base * ratio ** 3], 1)
                      * sg(n)[:, None]).astype(complex)
    return {k: np.real(np.array([np.poly(v) for v in rows])) for k, rows in fams.items()}


def judge(ms: list, per_family: int = 25) -> None:
    """The ``judge`` kind: on :func:`_hunt_families` (2,000 quartics each, seed 31), the
    rows whose answer a mutant changes (a root count, or any root by more than 1e-12 of
    its own magnitude), up to ``per_family`` of the largest changes per family, judged by
    ``roots_quartic_corpus``'s rule against the mpmath clusters (~35 ms a row), for the
    mutant and for the reference (a row the reference fails judges the reference)."""
    import reference_tracer.roots as R
    from optics_checks.adapters.reference import ReferenceAdapter
    from optics_checks.protocol import Subject
    from optics_checks.stability.catalogue import Case
    from optics_checks.stability.checks import _poly_record

    fams = _hunt_families(np.random.default_rng(31))
    subject = Subject(ReferenceAdapter())

    def solve(mod) -> dict:
        ad = ReferenceAdapter()
        ad._roots = mod
        with np.errstate(all="ignore"):
            return {k: ad.solve_quartic(v) for k, v in fams.items()}

    base = solve(R)
    for m in ms:
        got = solve(_module(m, "reference_tracer.roots", "reference_tracer"))
        parts = []
        for k, coeffs in fams.items():
            f0, f1 = np.isfinite(base[k]), np.isfinite(got[k])
            s0 = np.sort(np.where(f0, base[k], np.inf), 1)
            s1 = np.sort(np.where(f1, got[k], np.inf), 1)
            with np.errstate(all="ignore"):
                rel = np.nan_to_num(np.where(np.isfinite(s0) & np.isfinite(s1),
                                             np.abs(s1 - s0) / np.abs(s0), 0.0), nan=1.0).max(1)
            rows = np.flatnonzero((f0.sum(1) != f1.sum(1)) | (rel > 1e-12))
            fail = ref_fail = 0
            for j in rows[np.argsort(-rel[rows])][:per_family]:
                case = Case(f"{k}-{j}", "quartic", k, "judge", "", "", {})
                if _poly_record(case, subject, coeffs[j], got[k][j])["status"] == "failed":
                    fail += 1
                    ref_fail += _poly_record(case, subject, coeffs[j],
                                             base[k][j])["status"] == "failed"
            parts.append(f"{k}: {len(rows)} changed, {min(len(rows), per_family)} judged, "
                         f"{fail} fail ({ref_fail} the reference fails too)")
        print(m.id, m.function, m.line, m.before, "->", m.after, " | ".join(parts), flush=True)


def torus(ms: list) -> None:
    import reference_tracer.shapes.torus as T

    rng = np.random.default_rng(7)
    sets = []
    for s in (1e-3, 1.0, 1e3):
        c = np.array([[0.1], [-0.2], [0.05]]) * s
        tgt = c + 1.4 * s * rng.uniform(-1, 1, (3, 7000))
        o = c + 4 * s * rng.normal(size=(3, 7000))
        d = tgt - o
        sets.append((s, c, o, d / np.linalg.norm(d, axis=0)))

    def run(mod):
        out = []
        for s, c, o, d in sets:
            with np.errstate(all="ignore"):
                r = mod.Torus(c, [0.3, 0.2, 0.9], s, 0.35 * s).roots(o, d)
            out.append(np.sort(np.where(r > 0, r, np.inf), axis=0))
        return out

    base = run(T)
    for m in ms:
        got = run(_module(m, "reference_tracer.shapes.torus", "reference_tracer.shapes"))
        parts = []
        for (s, *_), g0, g1 in zip(sets, base, got, strict=True):
            f0, f1 = np.isfinite(g0), np.isfinite(g1)
            both = f0 & f1
            with np.errstate(invalid="ignore"):
                rel = float(np.max(np.abs(g1 - g0)[both]) / (1.35 * s)) if both.any() else 0.0
            parts.append(f"s={s:g}: count changed {int((f0.sum(0) != f1.sum(0)).sum())}, "
                         f"max |Δt|/(R+r) {rel:.2g}")
        print(m.id, m.function, m.line, "; ".join(parts), flush=True)


def vec(ms: list) -> None:
    import reference_tracer.vec as V

    rng = np.random.default_rng(3)
    sets = {"mixed": rng.normal(size=(3, 200000)) * 10.0 ** rng.uniform(-300, 300, 200000),
            "safe": rng.normal(size=(3, 200000))}
    for m in ms:
        mod = _module(m, "reference_tracer.vec", "reference_tracer")
        parts = []
        for name, x in sets.items():
            with np.errstate(all="ignore"):
                n0, n1 = V.norm(x), mod.norm(x)
                u0, u1 = V.normalize(x), mod.normalize(x)
            parts.append(f"{name}: norm max rel {np.nanmax(np.abs(n1 - n0) / n0):.2g}, "
                         f"normalize max abs {np.nanmax(np.abs(u1 - u0)):.2g}, rows changed "
                         f"{int((u1 != u0).any(0).sum())}")
        print(m.id, m.function, m.line, "; ".join(parts), flush=True)


# --- triage at scale: every live survivor of a census, measured, classified --------------

#: Rows of each quartic battery judged by roots_quartic_corpus's rule (the largest
#: changes first, count changes before them).
_JUDGED = 8


def _quartic_batteries() -> dict:
    """The quartic inputs of :func:`roots` and :func:`judge` together, each as
    (coefficients (N, 5) highest first, the solver's arguments, pair_tol or None)."""
    corp = _root_corpora(np.random.default_rng(29))
    bat = {}
    c = corp["corpus"]
    bat["corpus"] = np.column_stack([np.ones(len(c)), c]), None
    (t, tol) = corp["torus"]
    bat["torus"] = np.column_stack([np.ones(len(t)), t]), tol
    c = corp["clustered"]
    bat["clustered"] = np.column_stack([np.ones(len(c)), c]), None
    for k, v in _hunt_families(np.random.default_rng(31)).items():
        bat[k] = v, None
    return bat, corp["quadratic"]


def _solve_battery(mod, coeffs: np.ndarray, tol) -> np.ndarray:
    with np.errstate(all="ignore"):
        if tol is None:
            return np.asarray(mod.quartic(tuple(coeffs.T))).T
        return np.asarray(mod.quartic(tuple(coeffs[:, 1:].T), pair_tol=tol)).T


def _row_changes(g0: np.ndarray, g1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per row: changed at all (bitwise, after sorting), real-root count changed, the
    largest root change relative to the row's largest root (0 where the count changed)."""
    f0, f1 = np.isfinite(g0), np.isfinite(g1)
    cnt = f0.sum(1) != f1.sum(1)
    s0 = np.sort(np.where(f0, g0, np.inf), 1)
    s1 = np.sort(np.where(f1, g1, np.inf), 1)
    same = (s0 == s1) | (np.isnan(s0) & np.isnan(s1))
    scale = np.max(np.where(f0, np.abs(g0), 0.0), 1)
    with np.errstate(all="ignore"):
        rel = np.where(np.isfinite(s0) & np.isfinite(s1), np.abs(s1 - s0), 0.0).max(1) / \
            np.where(scale > 0, scale, 1.0)
    rel = np.where(cnt, 0.0, np.nan_to_num(rel, nan=np.inf))
    return ~same.all(1), cnt, rel


def triage_roots(ms: list, out=None) -> list[dict]:
    """Each roots.py mutant beside the original on every quartic battery (66,624 rows:
    the corpus's data, torus-ray quartics, clustered products, the six wide families)
    and 20,000 quadratics: rows changed, root counts changed, the largest relative root
    change; the changed rows with the largest changes (count changes first) judged by
    ``roots_quartic_corpus``'s rule against the mpmath clusters, for the mutant and, where
    it fails, for the original. Class: ``unchanged`` (no output differs on any row; not
    an argument of equivalence), ``accuracy`` (rows change, every judged one passes),
    ``live`` (a judged row fails that the original passes)."""
    import reference_tracer.roots as R
    from optics_checks.adapters.reference import ReferenceAdapter
    from optics_checks.protocol import Subject
    from optics_checks.stability.catalogue import Case
    from optics_checks.stability.checks import _poly_record

    bat, quad = _quartic_batteries()
    subject = Subject(ReferenceAdapter())
    base = {k: _solve_battery(R, c, t) for k, (c, t) in bat.items()}
    with np.errstate(all="ignore"):
        qbase = np.asarray(R.quadratic(*quad.T)).T
    res = []
    for m in ms:
        mod = _module(m, "reference_tracer.roots", "reference_tracer")
        row = {"id": m.id, "key": m.key(), "function": m.function, "line": m.line,
               "change": f"{m.before}->{m.after}", "batteries": {}}
        changed_any, fails = 0, []
        worst = 0.0
        for k, (coeffs, tol) in bat.items():
            try:
                got = _solve_battery(mod, coeffs, tol)
            except Exception as e:  # a mutant that raises: the checks would see it
                row["batteries"][k] = {"raises": type(e).__name__}
                fails.append(f"{k}: raises {type(e).__name__}")
                continue
            ch, cnt, rel = _row_changes(base[k], got)
            b = {"rows": len(coeffs), "changed": int(ch.sum()), "count_changed": int(cnt.sum()),
                 "max_rel": float(rel.max()) if ch.any() else 0.0}
            changed_any += b["changed"]
            worst = max(worst, b["max_rel"])
            idx = np.flatnonzero(ch)
            order = idx[np.lexsort((-rel[idx], ~cnt[idx]))][:_JUDGED]
            bad = 0
            for j in order:
                case = Case(f"{k}-{j}", "quartic", k, "triage", "", "", {})
                if _poly_record(case, subject, coeffs[j], got[j])["status"] == "failed" and \
                        _poly_record(case, subject, coeffs[j], base[k][j])["status"] != "failed":
                    bad += 1
                    if len(fails) < 3:
                        fails.append(f"{k} row {j}: coefficients {coeffs[j].tolist()}")
            b["judged"], b["fail"] = len(order), bad
            row["batteries"][k] = b
        try:
            with np.errstate(all="ignore"):
                qg = np.asarray(mod.quadratic(*quad.T)).T
            ch, cnt, rel = _row_changes(qbase, qg)
            idx = np.flatnonzero(ch)
            bad = 0
            for j in idx[np.lexsort((-rel[idx], ~cnt[idx]))][:_JUDGED]:
                case = Case(f"quadratic-{j}", "quadratic", "quadratic", "triage", "", "", {})
                if _poly_record(case, subject, quad[j], qg[j])["status"] == "failed" and \
                        _poly_record(case, subject, quad[j], qbase[j])["status"] != "failed":
                    bad += 1
                    if len(fails) < 3:
                        fails.append(f"quadratic row {j}: coefficients {quad[j].tolist()}")
            row["batteries"]["quadratic"] = {"rows": len(quad), "changed": int(ch.sum()),
                                             "count_changed": int(cnt.sum()),
                                             "max_rel": float(rel.max()) if ch.any() else 0.0,
                                             "judged": min(idx.size, _JUDGED), "fail": bad}
            changed_any += int(ch.sum())
            worst = max(worst, row["batteries"]["quadratic"]["max_rel"])
        except Exception as e:
            row["batteries"]["quadratic"] = {"raises": type(e).__name__}
            fails.append(f"quadratic: raises {type(e).__name__}")
        row["changed_rows"], row["max_rel"], row["fails"] = changed_any, worst, fails
        row["class"] = "live" if fails else ("accuracy" if changed_any else "unchanged")
        res.append(row)
        print(json.dumps(row), file=out or sys.stdout, flush=True)
    return res


def _segments(rng: np.random.Generator, n: int = 6000):
    """Shadow segments near one torus at three scales: from points around it (and on
    it) to points of a box three times its size, a sixth of them unbounded (t_max = inf,
    a light at infinity)."""
    import reference_tracer.shapes.torus as T
    sets = []
    for s in (1e-2, 1.0, 1e2):
        c = np.array([[0.1], [-0.2], [0.05]]) * s
        tor = T.Torus(c[:, 0], [0.3, 0.2, 0.9], s, 0.35 * s)
        a = c + 3 * s * rng.uniform(-1, 1, (3, n))
        b = c + 3 * s * rng.uniform(-1, 1, (3, n))
        k = n // 3  # starts on the surface (the spawned rays of shading points)
        with np.errstate(all="ignore"):
            a[:, :k] = tor.refine(a[:, :k])
        v = b - a
        tm = np.linalg.norm(v, axis=0)
        d = v / tm
        tm[-(n // 6):] = np.inf  # rays to a light at infinity
        sets.append((s, c[:, 0], a, d, tm))
    return sets


def triage_shadow(ms: list, out=None) -> list[dict]:
    """Each torus certificate mutant (``occludes``, ``clears``, ``_pieces_clear``, module
    constants) beside the original: the answer of the whole segment query
    (``object_tests.segment_hits``, certificates then roots) on 18,000 segments at three
    scales. Where the answers differ, the segment's distance (relative to R + r) from a
    zero-width event of the original's roots (a root at an end of the segment, or two
    roots together: a tangency) is its size. Class: ``unchanged``, ``accuracy`` (every
    differing answer lies within 1e-6 (R + r) of such an event: the certificates'
    own margin, inside shadow_segments' free band), ``live``."""
    import reference_tracer.shapes.torus as T
    from reference_tracer.object_tests import segment_hits

    sets = _segments(np.random.default_rng(11))

    def answers(mod):
        got, certs = [], []
        for s, c, a, d, tm in sets:
            tor = mod.Torus(c, [0.3, 0.2, 0.9], s, 0.35 * s)
            with np.errstate(all="ignore"):
                got.append(segment_hits(tor, True, a, d, tm))
                certs.append((tor.occludes(a, d, tm), tor.clears(a, d, tm)))
        return got, certs

    base, bcert = answers(T)
    res = []
    for m in ms:
        row = {"id": m.id, "key": m.key(), "function": m.function, "line": m.line,
               "change": f"{m.before}->{m.after}"}
        try:
            got, gcert = answers(_module(m, "reference_tracer.shapes.torus",
                                         "reference_tracer.shapes"))
        except Exception as e:
            row.update({"class": "live", "fails": [f"raises {type(e).__name__}"]})
            res.append(row)
            print(json.dumps(row), file=out or sys.stdout, flush=True)
            continue
        differ, worst, more, less = 0, 0.0, 0, 0
        for (s, c, a, d, tm), g0, g1 in zip(sets, base, got, strict=True):
            idx = np.flatnonzero(g0 != g1)
            differ += idx.size
            more += int((g1 & ~g0).sum())
            less += int((~g1 & g0).sum())
            if not idx.size:
                continue
            tor = T.Torus(c, [0.3, 0.2, 0.9], s, 0.35 * s)
            with np.errstate(all="ignore"):
                r = np.sort(tor.roots(a[:, idx], d[:, idx]), axis=0)  # (4, k)
                t = tm[idx]
                fin = np.isfinite(r)
                ends = np.where(fin, np.minimum(np.abs(r), np.abs(r - t)), np.inf).min(0)
                gaps = np.where(fin[1:] & fin[:-1], np.diff(r, axis=0), np.inf).min(0)
                # no real root at all: a tangency closer than the roots resolve, or wrong
                size = np.minimum(ends, gaps) / (1.35 * s)
            worst = max(worst, float(size.max()))
        cert = {f"{name}_{how}": int(sum(((g & ~b) if how == "more" else (b & ~g)).sum()
                                          for (b, g) in ((x[i], y[i]) for x, y in
                                                         zip(bcert, gcert, strict=True))))
                for i, name in enumerate(("occludes", "clears")) for how in ("more", "less")}
        row.update(cert)
        row.update({"segments": sum(len(x) for x in base), "differ": differ,
                    "blocked_more": more, "cleared_more": less, "max_size": worst})
        row["class"] = ("unchanged" if not differ and not any(cert.values()) else
                        "cautious" if not differ and not cert["occludes_more"] and
                        not cert["clears_more"] else "certifies-more" if not differ else
                        "accuracy" if worst <= 1e-6 else "live")
        res.append(row)
        print(json.dumps(row), file=out or sys.stdout, flush=True)
    return res


#: What ``triage-roots|triage-shadow CENSUS.jsonl`` measures: a file and its functions.
_CENSUS = {"triage-roots": ("roots.py", frozenset(
               ("quartic", "_ferrari", "_other_resolvent_roots", "_resolvent_newton",
                "_largest_resolvent_root", "_factor_error", "_near_root", "_newton_factor",
                "_companion_roots", "_horner4", "_factor_tol", "<module>", "quadratic",
                "quadratic_half_b", "quadratic_general_half_b", "_two_product",
                "difference_of_products"))),
           "triage-shadow": ("shapes/torus.py", frozenset(
               ("occludes", "clears", "_pieces_clear", "<module>", "_core_distance",
                "_axial"))),
           "triage-shapes": (None, frozenset(("roots", "_local", "_on_cap", "slab", "_face",
                                              "_pair_tol"))),
           "triage-surface": (None, frozenset(("normal", "refine", "contains", "supports",
                                               "bounding_sphere", "__init__", "<module>",
                                               "_tube")))}


def _shape_battery(rng: np.random.Generator, per: int = 200) -> list:
    """intersect_random_rays's shapes and ray generator (hits, misses, near-axis and
    generator-parallel rays) at its three scales, ``per`` times its 12 rays each, plus a
    half cylinder and a torus: (shape dict, scale, origins (N, 3), directions (N, 3))."""
    from optics_checks.checks import intersections as I

    out = []
    for s in I.SCALES:
        extra = [{"shape": "half_cylinder", "base": [0.0, 0.1 * s, -0.4 * s],
                  "top": [0.05 * s, 0.0, 0.5 * s], "radius": 0.35 * s,
                  "flat_normal": [0.0, 0.9, 0.1]},
                 {"shape": "torus", "center": [0.1 * s, -0.2 * s, 0.05 * s],
                  "axis": [0.3, 0.2, 0.9], "major_radius": 0.6 * s, "minor_radius": 0.2 * s}]
        for shape in I._shapes(s) + extra:
            o, d = zip(*(I._rays(shape, s, rng) for _ in range(per)), strict=True)
            out.append((shape, s, np.concatenate(o), np.concatenate(d)))
    return out


def triage_shapes(ms: list, out=None) -> list[dict]:
    """Each shape ``roots``-path mutant beside the original on :func:`_shape_battery`
    (the nearest t > 0 of every ray): rays whose hit or miss changes, and whose t moves
    by more than intersect_random_rays's bound ``16u·(t + |o|)·(1 + 1/|cos|)``; up to
    8 of those judged against the mpmath crossings (``optics_checks.shapes.nearest``)
    with the same bound. Class: ``unchanged``, ``accuracy`` (every change within the
    bound of the original, or judged within it of the exact crossing), ``live``."""
    from optics_checks import shapes as oracles
    from reference_tracer.shapes import SHAPES

    u = float(np.finfo(np.float64).eps) / 2
    battery = _shape_battery(np.random.default_rng(17))

    def nearest(cls, shape, o, d):
        sh = cls.from_params(shape)
        with np.errstate(all="ignore"):
            r = sh.roots(o.T, d.T)
            return np.where(r > 0, r, np.inf).min(0), sh

    res = []
    for m in ms:
        mod = _module(m, "reference_tracer.shapes." + Path(m.file).stem,
                      "reference_tracer.shapes")
        kind = next(v.kind for v in vars(mod).values()
                    if isinstance(v, type) and getattr(v, "__module__", "") == mod.__name__
                    and "fields" in vars(v))
        row = {"id": m.id, "key": m.key(), "function": m.function, "line": m.line,
               "change": f"{m.before}->{m.after}", "kind": kind}
        rays = changed = beyond = judged = bad = 0
        worst, fails = 0.0, []
        cls_m = next(v for v in vars(mod).values() if isinstance(v, type)
                     and getattr(v, "kind", None) == kind and "fields" in vars(v))
        for shape, s, o, d in battery:
            if shape["shape"] != kind:
                continue
            t0, sh = nearest(SHAPES[kind], shape, o, d)
            try:
                t1, _ = nearest(cls_m, shape, o, d)
            except Exception as e:
                fails.append(f"raises {type(e).__name__}")
                break
            rays += len(t0)
            hit = np.isfinite(t0)
            with np.errstate(all="ignore"):
                nrm = sh.normal((o + np.where(hit, t0, 0.0)[:, None] * d).T).T
                cos = np.abs(np.sum(nrm * d, axis=1))
                bound = 16 * u * (np.where(hit, t0, 0.0) + np.linalg.norm(o, axis=1)) * (
                    1 + 1 / np.maximum(cos, 1e-300))
                diff = np.where(hit & np.isfinite(t1), np.abs(t1 - t0), 0.0)
            flip = hit != np.isfinite(t1)
            ch = (t0 != t1) & ~(np.isnan(t0) & np.isnan(t1))
            changed += int(ch.sum())
            rel = np.where(flip, np.inf, diff / bound)
            worst = max(worst, float(np.nanmax(np.where(flip, 0.0, rel))) if len(rel) else 0.0)
            far = np.flatnonzero(ch & (rel > 1.0))
            beyond += far.size
            for j in far[np.argsort(-np.nan_to_num(rel[far], posinf=1e300))][:max(0, 8 - judged)]:
                judged += 1
                t_ex, c_ex = oracles.nearest([shape], o[j], d[j])
                b = 16 * u * ((t_ex if np.isfinite(t_ex) else 0.0) + float(
                    np.linalg.norm(o[j]))) * (1 + 1 / max(c_ex, 1e-300))
                ok = (not np.isfinite(t_ex) and not np.isfinite(t1[j])) or (
                    np.isfinite(t_ex) and np.isfinite(t1[j]) and abs(t1[j] - t_ex) <= b)
                if not ok:
                    bad += 1
                    if len(fails) < 3:
                        fails.append(f"scale {s}: o {o[j].tolist()}, d {d[j].tolist()}: "
                                     f"t {t1[j]!r}, exact {t_ex!r}")
        row.update({"rays": rays, "changed": changed, "beyond_bound": beyond,
                    "judged": judged, "fail": bad, "max_over_bound": worst, "fails": fails})
        row["class"] = ("live" if fails else "accuracy" if changed else "unchanged")
        res.append(row)
        print(json.dumps(row), file=out or sys.stdout, flush=True)
    return res


def triage_surface(ms: list, out=None) -> list[dict]:
    """Each shape mutant of ``normal``, ``refine``, ``contains``, ``bounding_sphere``,
    ``supports``, ``__init__`` or a module constant beside the original, at the hit points
    of :func:`_shape_battery`'s rays: the largest angle between the normals, the largest
    move of a refined point (relative to the scale), the points whose inside test or
    support flag changes (the hit points, on the surface up to rounding, apart from ten
    times as many in the cube around the bounding sphere), hit points outside the
    bounding sphere. Class: ``unchanged``, ``accuracy`` (normals within 1e-13 rad, refined
    points within 1e-12 of the scale, a bounding sphere that still holds every hit point,
    inside tests changed only at the hit points, nothing else changed), ``live``."""
    from reference_tracer.shapes import SHAPES

    battery = _shape_battery(np.random.default_rng(17), per=50)
    rng = np.random.default_rng(19)
    res = []
    for m in ms:
        mod = _module(m, "reference_tracer.shapes." + Path(m.file).stem,
                      "reference_tracer.shapes")
        cls_m = next(v for v in vars(mod).values() if isinstance(v, type)
                     and getattr(v, "__module__", "") == mod.__name__ and "fields" in vars(v))
        kind = cls_m.kind
        row = {"id": m.id, "key": m.key(), "function": m.function, "line": m.line,
               "change": f"{m.before}->{m.after}", "kind": kind}
        meas = {"points": 0, "normal_changed": 0, "max_angle": 0.0, "refine_changed": 0,
                "max_move": 0.0, "contains_changed": 0, "surface_contains_changed": 0,
                "supports_changed": 0,
                "outside_bound": 0, "bound_changed": 0, "roots_changed": 0}
        fails = []
        for shape, s, o, d in battery:
            if shape["shape"] != kind:
                continue
            sh0 = SHAPES[kind].from_params(shape)
            try:
                sh1 = cls_m.from_params(shape)
            except Exception as e:
                fails.append(f"raises {type(e).__name__}")
                break
            with np.errstate(all="ignore"):
                r0, r1 = sh0.roots(o.T, d.T), sh1.roots(o.T, d.T)
                meas["roots_changed"] += int((~((r0 == r1) | (np.isnan(r0) & np.isnan(r1))))
                                             .any(0).sum())
                t0 = np.where(r0 > 0, r0, np.inf).min(0)
                hit = np.isfinite(t0)
                p = (o[hit] + t0[hit, None] * d[hit]).T
                meas["points"] += p.shape[1]
                n0, n1 = sh0.normal(p), sh1.normal(p)
                ch = (n0 != n1).any(0)
                meas["normal_changed"] += int(ch.sum())
                if ch.any():
                    cos = np.clip(np.sum(n0 * n1, axis=0), -1, 1)
                    ang = np.where(np.isfinite(cos), np.arccos(cos), np.pi)
                    meas["max_angle"] = max(meas["max_angle"], float(ang.max()))
                q0, q1 = sh0.refine(p), sh1.refine(p)
                ch = (q0 != q1).any(0)
                meas["refine_changed"] += int(ch.sum())
                if ch.any():
                    mv = np.nan_to_num(np.linalg.norm(q1 - q0, axis=0), nan=np.inf) / s
                    meas["max_move"] = max(meas["max_move"], float(mv.max()))
                b0, b1 = sh0.bounding_sphere(), sh1.bounding_sphere()  # None: unbounded
                mid = np.zeros((3, 1)) if b0 is None else np.asarray(b0.centre).reshape(3, 1)
                half = 3 * s if b0 is None else 1.2 * b0.radius
                x = np.concatenate([p, mid + half * rng.uniform(-1, 1, (3, 10 * p.shape[1]))], 1)
                if sh0.closed:  # an open cone or tube has no inside
                    ch = sh0.contains(x) != sh1.contains(x)
                    # the hit points lie on the surface up to rounding, where inside or
                    # outside is a tie; the box's points do not
                    meas["surface_contains_changed"] += int(ch[:p.shape[1]].sum())
                    meas["contains_changed"] += int(ch[p.shape[1]:].sum())
                s0, s1 = sh0.supports(p), sh1.supports(p)
                if s0 is not None or s1 is not None:
                    meas["supports_changed"] += int(
                        (np.asarray(s0 if s0 is not None else False)
                         != np.asarray(s1 if s1 is not None else False)).sum())
                if (b0 is None) != (b1 is None):
                    meas["bound_changed"] += 1
                    meas["outside_bound"] += p.shape[1] if b1 is not None else 0
                elif b0 is not None and (np.any(np.asarray(b0.centre) != np.asarray(b1.centre))
                                         or b0.radius != b1.radius):
                    meas["bound_changed"] += 1
                    c1 = np.asarray(b1.centre, dtype=np.float64).reshape(3, 1)
                    meas["outside_bound"] += int((np.linalg.norm(p - c1, axis=0)
                                                  > b1.radius * (1 + 1e-12)).sum())
        row.update(meas)
        row["fails"] = fails
        other = (meas["contains_changed"] or meas["supports_changed"] or meas["outside_bound"]
                 or meas["roots_changed"])
        changed = (meas["normal_changed"] or meas["refine_changed"] or meas["bound_changed"]
                   or meas["surface_contains_changed"] or other)
        row["class"] = ("live" if fails or other or meas["max_angle"] > 1e-13
                        or meas["max_move"] > 1e-12 else
                        "accuracy" if changed else "unchanged")
        res.append(row)
        print(json.dumps(row), file=out or sys.stdout, flush=True)
    return res


def survivors(census: str, file: str | None) -> list:
    """The survivors of ``census`` in ``file`` (every file: None) without a verdict
    written by hand (mutation.ARGUED; the measured ones are what this re-measures), as
    today's mutants."""
    by_key = {m.key(): m for m in M.enumerate_mutants()}
    rows = M.load_rows(census)
    return [by_key[r["key"]] for r in rows if M.survived(r) and file in (None, r["file"])
            and r["key"] not in M.ARGUED and r["key"] in by_key]


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    kinds = {"roots": roots, "judge": judge, "torus": torus, "vec": vec,
             "triage-roots": triage_roots, "triage-shadow": triage_shadow,
             "triage-shapes": triage_shapes, "triage-surface": triage_surface}
    if len(argv) == 2 and argv[0] in _CENSUS and argv[1].endswith(".jsonl"):
        file, functions = _CENSUS[argv[0]]  # every live survivor of a census there
        kinds[argv[0]]([m for m in survivors(argv[1], file) if m.function in functions
                        and (file or m.file.startswith("shapes/"))
                        # the torus's module constants are the certificates' (triage-shadow)
                        and not (file is None and argv[0] == "triage-surface"
                                 and (m.file, m.function) == ("shapes/torus.py", "<module>"))])
        return 0
    if len(argv) < 2 or argv[0] not in kinds or not all(a.isdigit() for a in argv[1:]):
        triage = "|".join(k for k in kinds if k.startswith("triage-"))
        print(f"usage: mutation_sizes.py {'|'.join(kinds)} ID [ID ...] | {triage} "
              "CENSUS.jsonl", file=sys.stderr)
        return 2
    by_id = {m.id: m for m in M.enumerate_mutants()}
    unknown = [a for a in argv[1:] if int(a) not in by_id]
    if unknown:
        print(f"mutation_sizes.py: no mutant {unknown[0]}", file=sys.stderr)
        return 2
    kinds[argv[0]]([by_id[int(a)] for a in argv[1:]])
    return 0


if __name__ == "__main__":
    sys.exit(main())
