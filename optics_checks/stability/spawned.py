"""Self-intersection cases: exact surface points, directions and answers (mpmath).

For each shape kind with an oracle (:data:`optics_checks.shapes.ORACLES`, which draws the
instances and samples their exact surface points) a unit-size shape is scaled by
``s = 10^k`` (k = −8, −6, …, 8) and
translated by ``s·10^U(−1, 3)`` in a random direction (pbrt-v4 ``TestReintersectConvex``
draws scales and translations the same way; docs/verification-methods.md §2.4). Its
parameters are rounded to the implementation's dtype, exact surface points are computed
on the *rounded* shape in 50 digits, and the implementation receives their rounding. The
answer is that of the exact point: the next crossing ``t > 0`` along each direction.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from mpmath import mp, mpf

from .. import shapes as oracles
from ..protocol import round_to
from ..shapes.base import unit_np as _unit_np
from ..shapes.half_cylinder import _frame as _half_cylinder_frame
from . import oracle as O

#: Scale exponents of the sweep.
SCALES = tuple(range(-8, 9, 2))
#: Grazing elevations above the tangent plane (radians).
GRAZING = (1e-3, 1e-6)
#: Thickness of the thin shells, relative to the object size.
SHELL = 1e-5
#: The protocol's neighbour distance, in units of ``u·P`` (``P`` = the larger of the
#: point's largest coordinate and the shape's): a surface farther than ``C_NEIGHBOUR·u·P``
#: along the normal must be hit (the spawn offsets of pbrt, Wächter–Binder and the
#: reference are 256–2048 u·P). ``checks.C_SPAWN`` is the same number.
C_NEIGHBOUR = 2048.0
#: Gaps of the promise sweep, relative to ``P``: ``10^-k`` (k = 8; the 1e-5 shells are
#: cases of their own) where at least twice the promise (a ray within 60° of the normal
#: sees the gap at most twice as far), and ``2·C_NEIGHBOUR·u`` itself (float64: 4.5e-13,
#: float32: 2.4e-4). Each gap costs ~0.3 s of oracle time, hence two.
PROMISE_EXPONENTS = (8,)
#: Scale exponents of the promise shells (the oracle costs ~5 ms a ray): both ends and 1.
PROMISE_SCALES = (-8, 0, 8)


def promise_gaps(dt: np.dtype) -> list[float]:
    """Relative gaps of the ``*-promise`` shells for ``dt`` (see :data:`PROMISE_EXPONENTS`)."""
    floor = 2 * C_NEIGHBOUR * float(np.finfo(dt).eps) / 2
    return [g for g in (10.0 ** -k for k in PROMISE_EXPONENTS) if g >= floor] + [floor]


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
    """Largest coordinate or size among a shape's parameters (directions and flags excluded)."""
    kinds = oracles.oracle(shape["shape"]).fields
    vals = [np.max(np.abs(np.asarray(v, dtype=np.float64))) for k, v in shape.items()
            if kinds.get(k) in oracles.SIZED]
    return float(max(vals))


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


def _rays(dt: np.dtype, group: list[dict], surface: int, pts: list, dirs: list) -> dict:
    """Rounded inputs and exact answers for rays from exact points ``pts`` (mp) on
    ``group[surface]``."""
    P, D, T, COS, NDOT, SCALE = [], [], [], [], [], []
    size = _magnitude(group[surface])
    frames = oracles.frames(group)  # each shape's own part of the crossings, once
    for (p, n), ds in zip(pts, dirs, strict=True):
        pf = _rnd(dt, O.to_float(p))
        pmax = max(float(np.max(np.abs(pf))), size)
        with mp.workdps(O.DIGITS):  # the point's own scale: the same for each direction
            scale = max(abs(x) for x in p) + 1e-300
            t_min = mpf(10) ** -30 * mpf(scale)
        for d in ds:
            d = _rnd(dt, d)
            with mp.workdps(O.DIGITS):
                t, cos = oracles.nearest(group, p, d, t_min=t_min, frames=frames)
                ndot = abs(float(O.vdot(n, O.vunit(O.vec(d)))))
            P.append(pf)
            D.append(d)
            T.append(t)
            COS.append(cos)
            NDOT.append(ndot)
            SCALE.append(pmax)
    return {"points": np.array(P), "directions": np.array(D), "t": np.array(T),
            "cos_hit": np.array(COS), "ndot": np.array(NDOT), "pmax": np.array(SCALE)}


def _batch(dt: np.dtype, group: list[dict], surface: int, pts: list, dirs: list) -> dict:
    return {"shapes": group, "surface": surface, **_rays(dt, group, surface, pts, dirs)}


def _shell_sphere(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator,
                  gap: float | None = None) -> list:
    """Two concentric spheres ``SHELL·s`` (or ``gap``) apart, spawned across the gap from
    each side."""
    inner = _round_shape(dt, {"shape": "sphere", "center": c.tolist(), "radius": s})
    outer = dict(inner, radius=float(_rnd(dt, s + (SHELL * s if gap is None else gap))))
    group, out = [inner, outer], []
    for surface, sign in ((0, 1), (1, -1)):
        pts = [_surface_point(group[surface], rng) for _ in range(2)]
        dirs = [[_cone_dir(n, sign, rng) for _ in range(2)] for _, n in pts]
        out.append(_batch(dt, group, surface, pts, dirs))
    return out


def _shell_plane(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator,
                 gap: float | None = None) -> list:
    """Two parallel planes ``SHELL·s`` (or ``gap``) apart, spawned across the gap from each
    side."""
    n = _unit_np(rng.normal(size=3))
    a = _round_shape(dt, {"shape": "plane", "point": c.tolist(), "normal": n.tolist()})
    g = SHELL * s if gap is None else gap
    b = _round_shape(dt, {"shape": "plane", "point": (c + g * n).tolist(),
                          "normal": a["normal"]})
    group, out = [a, b], []
    for surface, sign in ((0, 1), (1, -1)):
        pts = [_surface_point(group[surface], rng) for _ in range(2)]
        dirs = [[_cone_dir(O.vunit(O.vec(a["normal"])), sign, rng) for _ in range(2)]
                for _ in pts]
        out.append(_batch(dt, group, surface, pts, dirs))
    return out


def _acne_plane(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator) -> list:
    """Shadow rays leaving a plane at 1e-2, 1e-4 and 1e-6 rad elevation."""
    shape = _round_shape(dt, oracles.oracle("plane").draw(s, c, rng))
    pts = [_surface_point(shape, rng) for _ in range(2)]
    dirs = []
    for _, n in pts:
        e1, _e2 = O.basis(n)
        dirs.append([O.to_float(O.vadd(O.vmul(mp.sin(mpf(el)), n), O.vmul(mp.cos(mpf(el)), e1)))
                     for el in (1e-2, 1e-4, 1e-6)])
    return [_batch(dt, [shape], 0, pts, dirs)]


def _edge_half_cylinder(dt: np.dtype, s: float, c: np.ndarray,
                        rng: np.random.Generator) -> list:
    """Rays leaving a half-cylinder's flat face from its two rim lines x = ±r (shared with
    the curved face), outward between the two faces, to a plane beyond the rim with normal
    ê.

    Rounded, many such points fall just outside the flat rectangle (|x| > r) while still
    nearest the flat face: points a refinement must keep on their own rim. A refine that
    moves them along ê passes every ray that misses everything, so the plane makes the
    ray's length depend on where along ê it starts. (The base and top edges do not serve:
    the oracle's axis is a coordinate axis, so their rounded points stay inside.)"""
    shape = _round_shape(dt, oracles.oracle("half_cylinder").draw(s, c, rng))
    base, ax, hgt, r, f, e = _half_cylinder_frame(shape)
    out = []
    for side in (-1, 1):
        out_e = O.vmul(side, e)
        plane = _round_shape(dt, {"shape": "plane",
                                  "point": O.to_float(O.vadd(base, O.vmul(2 * r, out_e))),
                                  "normal": O.to_float(out_e)})
        pts, dirs = [], []
        for _ in range(8):
            z = mpf(rng.uniform(0.1, 0.9)) * hgt
            p = O.vadd(base, O.vadd(O.vmul(z, ax), O.vmul(r, out_e)))
            d = O.vadd(O.vadd(f, O.vmul(mpf(rng.uniform(0.6, 1.2)), out_e)),
                       O.vmul(mpf(rng.uniform(-0.3, 0.3)), ax))
            pts.append((p, f))
            dirs.append([O.to_float(O.vunit(d))])
        out.append(_batch(dt, [shape, plane], 0, pts, dirs))
    return out


#: Half-angle fraction of the apex directions: within ``APEX_CONE·α`` of ``±û`` (clear of
#: the generators, where a ray lies in the wall).
APEX_CONE = 0.9


def _apex_cone(capped: bool):
    """Rays from a cone's exact apex (the rounded shape's own apex: a float, so the point is
    exact): outward within ``APEX_CONE·α`` of ``−û`` (outward for every supporting plane at
    the apex: a miss) and into the solid within ``APEX_CONE·α`` of ``û`` (capped: the base
    plane at ``t = H/(d̂·û)``; open: out through the base opening, a miss); ``û`` itself
    and ``−û`` among them. Half-angles ``α = atan(r/H)`` from ``r/H = 2^U(−4, 2)``.

    At the apex ``ρ = 0``: a refinement dividing by ``ρ`` there gives NaN, a normal taken
    from the wall formula has no direction (docs/stability.md, ``apex-cone-*``)."""
    def build(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator) -> list:
        a = _unit_np(rng.normal(size=3))
        k = 2.0 ** rng.uniform(-4, 2)
        shape = _round_shape(dt, {"shape": "cone", "base": (c - s * a).tolist(),
                                  "apex": (c + s * a).tolist(), "radius": 2 * s * k,
                                  "capped": capped})
        apex = O.vec(shape["apex"])
        u = O.vunit(O.vsub(O.vec(shape["base"]), apex))  # apex to base: into the solid
        alpha = mp.atan(mpf(shape["radius"]) / O.vnorm(O.vsub(O.vec(shape["base"]), apex)))
        e1, e2 = O.basis(u)
        dirs = []
        for sign in (-1, 1):  # −1: outward, +1: into the solid
            dirs.append(O.to_float(O.vmul(sign, u)))
            for _ in range(2):
                theta = APEX_CONE * alpha * mpf(rng.uniform(0.05, 1))
                phi = mpf(rng.uniform(0, 2 * math.pi))
                tg = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
                dirs.append(O.to_float(O.vadd(O.vmul(sign * mp.cos(theta), u),
                                              O.vmul(mp.sin(theta), tg))))
        return [_batch(dt, [shape], 0, [(apex, O.vmul(-1, u))], [dirs])]
    return build


def _one_shape(kind: str):
    """Rays from points of one registered shape: outward, grazing and inward."""
    spec = oracles.oracle(kind)

    def build(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator) -> list:
        shape = _round_shape(dt, spec.draw(s, c, rng))
        pts = [spec.surface_point(shape, rng) for _ in range(spec.spawn_points)]
        return [_batch(dt, [shape], 0, pts, [_directions(n, rng) for _, n in pts])]
    return build


def _promise(shell):
    """Shells at every gap of :func:`promise_gaps`, relative to ``P ≈ |c| + s``."""
    def build(dt: np.dtype, s: float, c: np.ndarray, rng: np.random.Generator) -> list:
        p = float(np.max(np.abs(c))) + s
        return [b for g in promise_gaps(dt) for b in shell(dt, s, c, rng, gap=g * p)]
    return build


#: Cases of more than one surface (or of special points and directions), with translations
#: of ``s·10^U(−1, 1)`` (the apex cases: ``s·10^U(−1, 3)``, as a single shape's); every
#: registered shape kind is a case of its own too.
COMPOUND = {"shell-sphere": _shell_sphere, "shell-plane": _shell_plane,
            "shell-sphere-promise": _promise(_shell_sphere),
            "shell-plane-promise": _promise(_shell_plane), "acne-plane": _acne_plane,
            "edge-half-cylinder": _edge_half_cylinder,
            "apex-cone-capped": _apex_cone(True), "apex-cone-open": _apex_cone(False)}


@functools.lru_cache(maxsize=64)
def rays(kind: str, dtype_name: str) -> list[dict]:
    """Batches ``{"shapes", "surface", "points", "directions", "t", ...}`` for one case.

    ``kind`` is a registered shape kind (:data:`optics_checks.shapes.ORACLES`) or a
    :data:`COMPOUND` case.
    """
    dt = np.dtype(dtype_name)
    build = COMPOUND.get(kind) or _one_shape(kind)
    # single shapes (and the apex cases) translate by s·10^U(−1, 3), shells by s·10^U(−1, 1)
    log_shift = (-1, 1) if kind in COMPOUND and not kind.startswith("apex-") else (-1, 3)
    seed = sum(map(ord, kind)) * 7919  # fixed per case, independent of PYTHONHASHSEED
    rng = np.random.default_rng(seed)
    batches = []
    with mp.workdps(O.DIGITS):
        for k in (PROMISE_SCALES if kind.endswith("-promise") else SCALES):
            s = 10.0**k
            c = s * 10 ** rng.uniform(*log_shift) * _unit_np(rng.normal(size=3))
            batches += build(dt, s, c, rng)
    return batches


def _surface_point(shape: dict, rng: np.random.Generator) -> tuple[list, list]:
    """An exact (mp) point on the rounded shape and its outward unit normal (mp)."""
    return oracles.oracle(shape["shape"]).surface_point(shape, rng)


def _cone_dir(n: list, sign: int, rng: np.random.Generator) -> list[float]:
    """A direction within 60° of ``sign·n``."""
    e1, e2 = O.basis(n)
    theta, phi = mpf(rng.uniform(0, 1.05)), mpf(rng.uniform(0, 2 * math.pi))
    tg = O.vadd(O.vmul(mp.cos(phi), e1), O.vmul(mp.sin(phi), e2))
    return O.to_float(O.vadd(O.vmul(sign * mp.cos(theta), n), O.vmul(mp.sin(theta), tg)))
