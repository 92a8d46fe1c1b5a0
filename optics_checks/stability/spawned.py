"""Self-intersection cases: exact surface points, directions and answers (mpmath).

For each shape kind a unit-size shape is scaled by ``s = 10^k`` (k = −8, −6, …, 8) and
translated by ``s·10^U(−1, 3)`` in a random direction (pbrt-v4 ``TestReintersectConvex``
draws scales and translations the same way; verification-methods.md §2.4). Its
parameters are rounded to the implementation's dtype, exact surface points are computed
on the *rounded* shape in 50 digits, and the implementation receives their rounding. The
answer is that of the exact point: the next crossing ``t > 0`` along each direction.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from mpmath import mp, mpf

from ..protocol import round_to
from . import oracle as O

#: Scale exponents of the sweep.
SCALES = tuple(range(-8, 9, 2))
#: Grazing elevations above the tangent plane (radians).
GRAZING = (1e-3, 1e-6)
#: Thickness of the thin shells, relative to the object size.
SHELL = 1e-5


def _rnd(dt: np.dtype, x):
    return round_to(dt, x)


def _round_shape(dt: np.dtype, shape: dict) -> dict:
    out = {}
    for k, v in shape.items():
        if isinstance(v, bool | str):
            out[k] = v
        elif isinstance(v, list | tuple | np.ndarray):
            out[k] = _rnd(dt, v).tolist()
        else:
            out[k] = float(_rnd(dt, v))
    return out


def _magnitude(shape: dict) -> float:
    """Largest coordinate or size among a shape's parameters (directions excluded)."""
    vals = [np.max(np.abs(np.asarray(v, dtype=np.float64))) for k, v in shape.items()
            if k not in ("shape", "normal", "axis", "capped")]
    return float(max(vals))


def _unit_np(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _shape_at(kind: str, s: float, c: np.ndarray, rng: np.random.Generator) -> dict:
    """A shape of size ~s centred near c (float64 parameters, before rounding)."""
    if kind == "sphere":
        return {"shape": "sphere", "center": c.tolist(), "radius": s}
    if kind == "plane":
        return {"shape": "plane", "point": c.tolist(),
                "normal": _unit_np(rng.normal(size=3)).tolist()}
    if kind == "disk":
        return {"shape": "disk", "center": c.tolist(),
                "normal": _unit_np(rng.normal(size=3)).tolist(), "radius": s}
    if kind == "rectangle":
        e1 = _unit_np(rng.normal(size=3))
        w = rng.normal(size=3)
        e2 = _unit_np(w - w.dot(e1) * e1)
        return {"shape": "rectangle", "corner": (c - s * (e1 + e2)).tolist(),
                "edge1": (2 * s * e1).tolist(), "edge2": (2 * s * e2).tolist()}
    if kind == "box":
        return {"shape": "box", "center": c.tolist(), "size": (s * rng.uniform(1, 3, 3)).tolist()}
    if kind == "cylinder":
        a = _unit_np(rng.normal(size=3))
        return {"shape": "cylinder", "base": (c - s * a).tolist(), "top": (c + s * a).tolist(),
                "radius": 0.6 * s}
    if kind == "cone":
        a = _unit_np(rng.normal(size=3))
        return {"shape": "cone", "base": (c - s * a).tolist(), "apex": (c + s * a).tolist(),
                "radius": s}
    if kind == "torus":
        return {"shape": "torus", "center": c.tolist(),
                "axis": _unit_np(rng.normal(size=3)).tolist(), "major_radius": s,
                "minor_radius": 0.3 * s}
    raise ValueError(kind)


def _surface_point(shape: dict, rng: np.random.Generator) -> tuple[list, list]:
    """An exact (mp) point on the rounded shape and its outward unit normal (mp)."""
    kind = shape["shape"]
    v = O.vec
    if kind == "sphere":
        c, r = v(shape["center"]), mpf(shape["radius"])
        n = O.vunit(v(rng.normal(size=3)))
        return O.vadd(c, O.vmul(r, n)), n
    if kind in ("plane", "disk"):
        c = v(shape["point"] if kind == "plane" else shape["center"])
        n = O.vunit(v(shape["normal"]))
        e1, e2 = O.basis(n)
        size = mpf(shape.get("radius", 1.0)) if kind == "disk" else mpf(10) ** rng.uniform(-3, 0)
        if kind == "plane":  # within the scale of the (translated) plane's point
            size *= O.vnorm(c)
        a, b = rng.uniform(-0.6, 0.6, 2)
        return O.vadd(c, O.vadd(O.vmul(size * a, e1), O.vmul(size * b, e2))), n
    if kind == "rectangle":
        k, e1, e2 = v(shape["corner"]), v(shape["edge1"]), v(shape["edge2"])
        a, b = rng.uniform(0.05, 0.95, 2)
        return O.vadd(k, O.vadd(O.vmul(mpf(a), e1), O.vmul(mpf(b), e2))), O.vunit(O.vcross(e1, e2))
    if kind == "box":
        c, size = v(shape["center"]), [mpf(x) / 2 for x in shape["size"]]
        i, sgn = int(rng.integers(3)), float(rng.choice([-1.0, 1.0]))
        p = [c[j] + mpf(rng.uniform(-0.9, 0.9)) * size[j] for j in range(3)]
        p[i] = c[i] + sgn * size[i]
        n = [mpf(0)] * 3
        n[i] = mpf(sgn)
        return p, n
    if kind in ("cylinder", "cone"):
        b = v(shape["base"])
        tip = v(shape["top"] if kind == "cylinder" else shape["apex"])
        ax = O.vsub(tip, b)
        h = O.vnorm(ax)
        ax = O.vmul(1 / h, ax)
        e1, e2 = O.basis(ax)
        phi = mpf(rng.uniform(0, 2 * math.pi))
        radial = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
        r = mpf(shape["radius"])
        if rng.uniform() < 0.3:  # a cap (the base for the cone)
            rho = r * mpf(rng.uniform(0, 0.9))
            top = kind == "cylinder" and rng.uniform() < 0.5
            centre = tip if top else b
            return O.vadd(centre, O.vmul(rho, radial)), (ax if top else O.vmul(-1, ax))
        z = mpf(rng.uniform(0.1, 0.9))
        if kind == "cylinder":
            return O.vadd(b, O.vadd(O.vmul(z * h, ax), O.vmul(r, radial))), radial
        k = r / h  # depth ζ below the apex: radius k ζ
        zeta = z * h
        p = O.vadd(tip, O.vadd(O.vmul(-zeta, ax), O.vmul(k * zeta, radial)))
        return p, O.vunit(O.vadd(radial, O.vmul(k, ax)))
    if kind == "torus":
        c, ax = v(shape["center"]), O.vunit(v(shape["axis"]))
        big, small = mpf(shape["major_radius"]), mpf(shape["minor_radius"])
        e1, e2 = O.basis(ax)
        phi, psi = (mpf(x) for x in rng.uniform(0, 2 * math.pi, 2))
        radial = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
        n = O.vadd(O.vmul(mp.cos(psi), radial), O.vmul(mp.sin(psi), ax))
        return O.vadd(c, O.vadd(O.vmul(big, radial), O.vmul(small, n))), n
    raise ValueError(kind)


def _directions(n: list, rng: np.random.Generator, inward: bool = True) -> list[list[float]]:
    """Outward (up to 80° from n), grazing outward (GRAZING), and inward (≤ 60° from −n)."""
    e1, e2 = O.basis(n)
    out = []

    def at(theta, sign):
        phi = mpf(rng.uniform(0, 2 * math.pi))
        tg = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
        return O.to_float(O.vadd(O.vmul(sign * mp.cos(theta), n), O.vmul(mp.sin(theta), tg)))

    out.append(at(mpf(rng.uniform(0, 1.4)), 1))
    for g in GRAZING:
        out.append(at(mp.pi / 2 - mpf(g), 1))
    if inward:
        out.append(at(mpf(rng.uniform(0, 1.05)), -1))
    return out


def _rays(dt: np.dtype, shapes: list[dict], surface: int, pts: list, dirs: list) -> dict:
    """Rounded inputs and exact answers for rays from exact points ``pts`` (mp)."""
    P, D, T, COS, NDOT, SCALE = [], [], [], [], [], []
    for (p, n), ds in zip(pts, dirs, strict=True):
        pf = _rnd(dt, O.to_float(p))
        for d in ds:
            d = _rnd(dt, d)
            with mp.workdps(O.DIGITS):
                scale = max(abs(x) for x in p) + 1e-300
                t, cos = O.nearest(shapes, p, d, t_min=mpf(10) ** -30 * mpf(scale))
                ndot = abs(float(O.vdot(n, O.vunit(O.vec(d)))))
            P.append(pf)
            D.append(d)
            T.append(t)
            COS.append(cos)
            NDOT.append(ndot)
            SCALE.append(max(float(np.max(np.abs(pf))), _magnitude(shapes[surface])))
    return {"points": np.array(P), "directions": np.array(D), "t": np.array(T),
            "cos_hit": np.array(COS), "ndot": np.array(NDOT), "pmax": np.array(SCALE)}


@functools.lru_cache(maxsize=64)
def rays(kind: str, dtype_name: str) -> list[dict]:
    """Batches ``{"shapes", "surface", "points", "directions", "t", ...}`` for one case."""
    dt = np.dtype(dtype_name)
    seed = sum(map(ord, kind)) * 7919  # fixed per case, independent of PYTHONHASHSEED
    rng = np.random.default_rng(seed)
    batches = []
    with mp.workdps(O.DIGITS):
        for k in SCALES:
            s = 10.0**k
            if kind.startswith("shell") or kind.startswith("acne"):
                c = s * 10 ** rng.uniform(-1, 1) * _unit_np(rng.normal(size=3))
            else:
                c = s * 10 ** rng.uniform(-1, 3) * _unit_np(rng.normal(size=3))
            if kind == "shell-sphere":
                inner = _round_shape(dt, {"shape": "sphere", "center": c.tolist(), "radius": s})
                outer = dict(inner, radius=float(_rnd(dt, s * (1 + SHELL))))
                shapes = [inner, outer]
                for surface, sign in ((0, 1), (1, -1)):
                    pts = [_surface_point(shapes[surface], rng) for _ in range(2)]
                    dirs = [[_cone_dir(n, sign, rng) for _ in range(2)] for _, n in pts]
                    batches.append({"shapes": shapes, "surface": surface,
                                    **_rays(dt, shapes, surface, pts, dirs)})
                continue
            if kind == "shell-plane":
                n = _unit_np(rng.normal(size=3))
                a = _round_shape(dt, {"shape": "plane", "point": c.tolist(), "normal": n.tolist()})
                b = _round_shape(dt, {"shape": "plane", "point": (c + SHELL * s * n).tolist(),
                                      "normal": a["normal"]})
                shapes = [a, b]
                for surface, sign in ((0, 1), (1, -1)):
                    pts = [_surface_point(shapes[surface], rng) for _ in range(2)]
                    dirs = [[_cone_dir(O.vunit(O.vec(a["normal"])), sign, rng)
                             for _ in range(2)] for _ in pts]
                    batches.append({"shapes": shapes, "surface": surface,
                                    **_rays(dt, shapes, surface, pts, dirs)})
                continue
            if kind == "acne-plane":
                shape = _round_shape(dt, _shape_at("plane", s, c, rng))
                pts = [_surface_point(shape, rng) for _ in range(2)]
                dirs = []
                for _, n in pts:
                    e1, _e2 = O.basis(n)
                    dirs.append([O.to_float(O.vadd(O.vmul(mp.sin(mpf(el)), n),
                                                   O.vmul(mp.cos(mpf(el)), e1)))
                                 for el in (1e-2, 1e-4, 1e-6)])
                batches.append({"shapes": [shape], "surface": 0,
                                **_rays(dt, [shape], 0, pts, dirs)})
                continue
            shape = _round_shape(dt, _shape_at(kind, s, c, rng))
            npts = 1 if kind == "torus" else 2
            pts = [_surface_point(shape, rng) for _ in range(npts)]
            dirs = [_directions(n, rng) for _, n in pts]
            batches.append({"shapes": [shape], "surface": 0, **_rays(dt, [shape], 0, pts, dirs)})
    return batches


def _cone_dir(n: list, sign: int, rng: np.random.Generator) -> list[float]:
    """A direction within 60° of ``sign·n``."""
    e1, e2 = O.basis(n)
    theta, phi = mpf(rng.uniform(0, 1.05)), mpf(rng.uniform(0, 2 * math.pi))
    tg = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
    return O.to_float(O.vadd(O.vmul(sign * mp.cos(theta), n), O.vmul(mp.sin(theta), tg)))
