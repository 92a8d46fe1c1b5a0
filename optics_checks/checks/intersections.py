"""Ray–shape distances on random rays at three scales, against the mpmath crossings.

The stability catalogue aims single rays at the famous hard spots of each shape; this
check fires seeded random rays (mostly hits, some misses, steep and axis-near rays for the
cylinder and the cone, and for the capped cone lines through its apex that miss it) at a
generic instance of every shape the oracle knows except the
torus (whose quartic has ``roots_quartic_corpus`` and ``stability_torus``), the cylinder
and the cone both capped and open, with sizes
that are not 1 and at scales 0.01, 1 and 100, so that constants, radii and squared radii
of a formula are not interchangeable. Forward bound per ray: ``C·u·(t* + X)·κ``, ``C = 16``,
``X`` the scale of the origin, ``κ = 1 + 1/|cos|`` at the hit (the catalogue's bound).
A random ray passes within ``C·u·X`` of an edge or a tangency with probability ~1e-13, so
no ambiguity band is needed (the apex rays pass the apex behind their origin).
Two promises get rays of their own (:func:`_promised`): a plane given without ``point``
(the default, the origin) and rays exactly along ±n of a rectangle, a disc and a plane
whose normal is a coordinate axis (d·n = ±1 exactly). A third set (:func:`_aligned`) holds
directions with an exact zero that random rays never give: rays exactly perpendicular to a
cylinder's axis (above a cap and through it), exactly parallel to a half-cylinder's flat face
(in the solid half and in the removed one), and exactly parallel to a generator of a cone
(``A = 0`` to the bit: the one-root branch); none aimed at an edge or a tangency. A fourth
(:func:`_axial`) runs rays exactly along an open tube's axis, inside and outside it: misses.
Three more (twelfth stop): rays meeting axis-aligned shapes exactly at a boundary, exact in
every dtype (:func:`_edges`: in a box face's, a cap's or a cut plane, down a wall line,
tangent to a wall, through a cone's apex; the solids are closed, a touch is a hit), rays
perpendicular to a cone's axis up to rounding beyond its apex (:func:`_over_apex`: misses),
and the shapes the scene format refuses, which must raise ``ValueError``
(:func:`_refused_shapes`, beside two it accepts).

Bare § numbers in this module refer to docs/function-checks.md.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .. import shapes as oracles
from ..protocol import Subject, round_to
from ..registry import SkipCheck, check
from ..results import Outcome
from ._common import tagged, worst_case

C_HIT = 16.0
SCALES = (0.01, 1.0, 100.0)
RAYS = 12


def _shapes(s: float) -> list[dict]:
    return [
        {"shape": "sphere", "center": [0.3 * s, -0.2 * s, 0.1 * s], "radius": 0.7 * s},
        {"shape": "plane", "point": [0.0, 0.0, 0.2 * s], "normal": [0.1, 0.3, 0.9]},
        {"shape": "disk", "center": [0.1 * s, 0.2 * s, 0.0], "normal": [0.2, -0.1, 0.95],
         "radius": 0.6 * s},
        {"shape": "rectangle", "corner": [-0.4 * s, -0.3 * s, 0.1 * s],
         "edge1": [0.9 * s, 0.1 * s, 0.0], "edge2": [0.0, 0.7 * s, 0.2 * s]},
        {"shape": "box", "center": [0.1 * s, 0.0, -0.1 * s], "size": [0.8 * s, 0.5 * s, 0.6 * s]},
        {"shape": "cylinder", "base": [0.0, 0.0, -0.4 * s], "top": [0.1 * s, 0.05 * s, 0.5 * s],
         "radius": 0.35 * s},
        {"shape": "cone", "base": [0.0, 0.0, -0.5 * s], "apex": [0.05 * s, 0.0, 0.6 * s],
         "radius": 0.45 * s},
        # open tube and open cone: the uncapped branches (wall roots kept within the height)
        {"shape": "cylinder", "base": [0.1 * s, 0.0, -0.3 * s], "top": [0.0, 0.1 * s, 0.45 * s],
         "radius": 0.3 * s, "capped": False},
        {"shape": "cone", "base": [0.0, 0.05 * s, -0.4 * s], "apex": [0.0, 0.0, 0.5 * s],
         "radius": 0.4 * s, "capped": False},
    ]


def _promised(s: float) -> list[tuple[dict, np.ndarray]]:
    """Shapes and ray directions of two promises the random rays miss: a plane given
    without its ``point`` lies through the origin (the format's default), and a flat
    shape whose normal is a coordinate axis is hit by rays exactly along ±n (d·n = ±1,
    the rows a test of ``d·n`` against any constant but 0 loses)."""
    z = np.array([0.0, 0.0, 1.0])
    return [
        ({"shape": "plane", "normal": [0.3, -0.2, 0.9]}, None),
        ({"shape": "rectangle", "corner": [-0.4 * s, -0.3 * s, 0.1 * s],
          "edge1": [0.9 * s, 0.0, 0.0], "edge2": [0.0, 0.7 * s, 0.0]}, z),
        ({"shape": "disk", "center": [0.1 * s, 0.2 * s, -0.1 * s], "normal": [0.0, 0.0, 1.0],
          "radius": 0.6 * s}, z),
        ({"shape": "plane", "point": [0.0, 0.0, 0.2 * s], "normal": [0.0, 0.0, 1.0]}, z),
    ]


#: Rays per shape of :func:`_aligned`.
ALIGNED_RAYS = 24


def _aligned(s: float, rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """Shapes whose axis or face is a coordinate direction, with rays having the exact zero
    of :func:`_promised`'s kind: ``d·â = 0`` for a z-axis cylinder (half of them passing
    above its top cap, a miss, half through its wall), ``d·f̂ = 0`` for a half-cylinder
    with flat normal ŷ (half in the solid half ``y < 0``, half in the removed one), and,
    for a cone with ``k = 1``, directions ``(±c, 0, ±c)``, ``(0, ±c, ±c)`` (``c = 1/√2``):
    ``|d⊥| = k|d·û|`` exactly. The cylinder's rays keep ≥ 0.1 s from its caps' planes and
    ≥ 0.06 s inside its wall's tangency, the half-cylinder's ≥ 0.05 s from the cut plane;
    an edge is met only by chance, as by the random rays (written after the census's
    "unchanged" survivors 1218, 1392–1407 and 1116/1121, which only such rays see;
    docs/function-checks.md §4)."""
    n = ALIGNED_RAYS
    half = np.arange(n) < n // 2
    ph = rng.uniform(0.0, 2 * math.pi, n)
    out = []
    # cylinder of axis ẑ through (0.1 s, 0, ·): d_z = 0 exactly
    cyl = {"shape": "cylinder", "base": [0.1 * s, 0.0, -0.4 * s], "top": [0.1 * s, 0.0, 0.5 * s],
           "radius": 0.35 * s}
    d = np.stack([np.cos(ph), np.sin(ph), np.zeros(n)], 1)
    z = np.where(half, rng.uniform(0.6, 0.9, n), rng.uniform(-0.3, 0.4, n)) * s
    aim = np.stack([0.1 * s + rng.uniform(-0.2, 0.2, n) * s, rng.uniform(-0.2, 0.2, n) * s, z], 1)
    out.append((cyl, aim - 3.0 * s * d, d))
    # half-cylinder of axis ẑ, flat normal ŷ (cut plane y = 0): d_y = 0 exactly
    hcyl = {"shape": "half_cylinder", "base": [0.0, 0.0, -0.4 * s], "top": [0.0, 0.0, 0.5 * s],
            "radius": 0.35 * s, "flat_normal": [0.0, 1.0, 0.0]}
    d = np.stack([np.cos(ph), np.zeros(n), np.sin(ph) * 0.3], 1)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    y = np.where(half, -1.0, 1.0) * rng.uniform(0.05, 0.28, n) * s
    aim = np.stack([rng.uniform(-0.2, 0.2, n) * s, y, rng.uniform(-0.3, 0.35, n) * s], 1)
    out.append((hcyl, aim - 3.0 * s * d, d))
    # cone with k = r/h = 1 about ẑ: generator-parallel directions, A = 0 exactly
    cone = {"shape": "cone", "base": [0.0, 0.0, -0.5 * s], "apex": [0.0, 0.0, 0.5 * s],
            "radius": 1.0 * s}
    c = math.sqrt(0.5)
    gen = np.array([[c, 0, c], [-c, 0, c], [0, c, c], [0, -c, c],
                    [c, 0, -c], [-c, 0, -c], [0, c, -c], [0, -c, -c]])
    d = gen[rng.integers(0, len(gen), n)]
    aim = rng.uniform(-0.4, 0.4, (n, 3)) * s
    out.append((cone, aim - 2.0 * s * d, d))
    return out


#: Rays per scale of :func:`_axial`.
AXIAL_RAYS = 16


def _axial(s: float, rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """An open tube of axis ẑ and rays exactly along ±ẑ (``|d × â| = 0`` to the bit):
    half inside the tube (≥ 0.05 s from the wall), half outside it (≥ 0.05 s beyond),
    starting 1–3 s below the base going up or as far above the top going down. Every one
    is a miss (the wall is parallel to them and an open tube has no caps); a quadratic
    whose placeholder root for ``q = 0`` is taken where ``A = 0`` reports the point
    nearest the tube's midpoint, which passes the height test (mutant 128 of the census,
    docs/function-checks.md §4)."""
    n = AXIAL_RAYS
    tube = {"shape": "cylinder", "base": [0.1 * s, 0.0, -0.4 * s],
            "top": [0.1 * s, 0.0, 0.5 * s], "radius": 0.35 * s, "capped": False}
    rho = np.where(np.arange(n) % 2 == 0, rng.uniform(0.0, 0.3, n), rng.uniform(0.4, 0.8, n)) * s
    ph = rng.uniform(0.0, 2 * math.pi, n)
    up = np.arange(n) < n // 2
    z = np.where(up, -0.4 - rng.uniform(1.0, 3.0, n), 0.5 + rng.uniform(1.0, 3.0, n)) * s
    o = np.stack([0.1 * s + rho * np.cos(ph), rho * np.sin(ph), z], 1)
    d = np.zeros((n, 3))
    d[:, 2] = np.where(up, 1.0, -1.0)
    return [(tube, o, d)]


def _along(shape: dict, s: float, n: np.ndarray, rng: np.random.Generator
           ) -> tuple[np.ndarray, np.ndarray]:
    """Rays along +n and −n (half each) from 1–3 s on either side, aimed inside the
    shape's outline (the disc's or the rectangle's, a patch of the plane's)."""
    k = RAYS // 2
    if shape["shape"] == "rectangle":
        c, e1, e2 = (np.asarray(shape[f]) for f in ("corner", "edge1", "edge2"))
        uv = rng.uniform(0.05, 0.95, (RAYS, 2))
        foot = c + uv[:, :1] * e1 + uv[:, 1:] * e2
    else:
        c = np.asarray(shape.get("center", shape.get("point")))
        r = 0.9 * shape.get("radius", 0.6 * s) * np.sqrt(rng.uniform(0, 1, RAYS))
        ph = rng.uniform(0, 2 * math.pi, RAYS)
        foot = c + np.stack([r * np.cos(ph), r * np.sin(ph), np.zeros(RAYS)], 1)
    sign = np.where(np.arange(RAYS) < k, 1.0, -1.0)[:, None]
    d = sign * n
    return foot - rng.uniform(1.0, 3.0, (RAYS, 1)) * s * d, d


def _perpendicular(a: np.ndarray) -> np.ndarray:
    p = np.cross(a, [0.0, 1.0, 0.0] if abs(a[1]) < 0.9 else [1.0, 0.0, 0.0])
    return p / np.linalg.norm(p)


def _rays(shape: dict, s: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Origins ~3 s away aimed at points near the shape; for cylinder and cone a third of
    the rays run within a few degrees of the axis from the base side (A ≈ 0 or the line
    crossing both nappes), for the cone another third from beyond the apex, two
    parallel to a generator (A = 0 up to rounding) and two back up a generator from
    beyond the base."""
    o = rng.standard_normal((RAYS, 3))
    o *= 3.0 * s / np.linalg.norm(o, axis=1, keepdims=True)
    target = rng.uniform(-0.6 * s, 0.6 * s, (RAYS, 3))
    d = target - o
    if shape["shape"] in ("cylinder", "cone"):
        a = np.asarray(shape.get("top", shape.get("apex"))) - np.asarray(shape["base"])
        a /= np.linalg.norm(a)
        k = RAYS // 3
        tilt = rng.standard_normal((k, 3)) * math.radians(4)
        d[:k] = a + tilt
        jitter = rng.uniform(-0.1, 0.1, (k, 3)) * s
        o[:k] = np.asarray(shape["base"]) - 2.0 * s * (a + tilt) + jitter
        if shape["shape"] == "cone":
            # from beyond the apex, down the axis: the line crosses the other nappe first
            top = np.asarray(shape["apex"]) + 2.0 * s * a
            d[k:2 * k] = -(a + tilt)
            o[k:2 * k] = top + jitter
            # parallel to a generator (A = 0 up to rounding), offset inside the cone
            rim = np.asarray(shape["base"]) + shape["radius"] * _perpendicular(a)
            g = rim - np.asarray(shape["apex"])
            for j in range(2 * k, min(RAYS, 2 * k + 2)):
                d[j] = g
                o[j] = np.asarray(shape["apex"]) - (0.5 + 0.2 * j / RAYS) * g + \
                    0.05 * s * _perpendicular(a)
            # and back up it from beyond the base (A = 0, ζ falling): in through the base
            for j in range(2 * k + 2, min(RAYS, 2 * k + 4)):
                d[j] = -g
                o[j] = np.asarray(shape["apex"]) + (1.3 + 0.2 * j / RAYS) * g - \
                    (0.05 + 0.05 * (j % 2)) * s * _perpendicular(a)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return o, d


#: Rays per scale of :func:`_apex_rays`: a few percent of them round into the branch they
#: probe, so they come many at a time.
APEX_RAYS = 96


def _apex_rays(shape: dict, s: float, rng: np.random.Generator
               ) -> tuple[np.ndarray, np.ndarray]:
    """Lines through a capped cone's apex at 50°–85° from the axis (farther from it than
    any generator: the half-angle is ~22°), the ray starting on the nappe's side
    0.3–1.5 s from the apex and going away from it toward the base plane: outside the
    solid all the way, a miss (the apex is behind the origin, so its tangency does not
    make the answer ambiguous).

    Rounded, such a line passes within rounding of the apex, and its two crossings of the
    double cone (A > 0) land on either side of it; a branch meant only for one-root lines
    (A = 0) that also takes these rows reads the mirror nappe's crossing as the entry into
    the solid and reports the base plane, far outside the base disc, as a hit."""
    apex, base = np.asarray(shape["apex"]), np.asarray(shape["base"])
    u = (base - apex) / np.linalg.norm(base - apex)
    e1 = _perpendicular(u)
    e2 = np.cross(u, e1)
    th = np.radians(rng.uniform(50.0, 85.0, APEX_RAYS))
    ph = rng.uniform(0.0, 2 * math.pi, APEX_RAYS)
    d = (np.cos(th)[:, None] * u + np.sin(th)[:, None]
         * (np.cos(ph)[:, None] * e1 + np.sin(ph)[:, None] * e2))
    return apex + rng.uniform(0.3, 1.5, (APEX_RAYS, 1)) * s * d, d


#: Offsets (in edge lengths) of :func:`_rectangle_edges`' feet off an edge: outside (a
#: miss) and inside (a hit), a power of two far above rounding in float32 and float64.
EDGE_OFFSET = 2.0 ** -12


def _rectangle_edges(s: float) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """A rectangle with normal x̂ whose corner and edges are short binary fractions of a
    power of two near ``s`` (2⁻⁷, 1, 2⁷), and rays exactly along ±x̂ from 2 of it on either
    side, through each edge's midpoint, each corner, and :data:`EDGE_OFFSET` outside and
    inside each edge's midpoint. Every coordinate, t and in-plane coordinate of the hits
    is exact in binary (float32 too), so the format's closed parallelogram (u, v ∈ [0, 1],
    docs/scene-format.md) decides each ray with no rounding to hide behind: the edges and
    corners are hits, the outside feet misses. A test ``u > 0`` or ``u < 1`` for ``≥``/``≤``
    (mutants 1577, 1579, 1583 of the census) misses an edge; one that also takes the
    outside feet is too loose."""
    p = 2.0 ** round(math.log2(s))
    shape = {"shape": "rectangle", "corner": [0.125 * p, -0.375 * p, -0.25 * p],
             "edge1": [0.0, 0.75 * p, 0.0], "edge2": [0.0, 0.0, 0.5 * p]}
    c, e1, e2 = (np.asarray(shape[f]) for f in ("corner", "edge1", "edge2"))
    h, lo, hi = 0.5, -EDGE_OFFSET, 1.0 + EDGE_OFFSET
    uv = [(0.0, h), (1.0, h), (h, 0.0), (h, 1.0), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0),
          (1.0, 1.0), (lo, h), (hi, h), (h, lo), (h, hi), (-lo, h), (1.0 + lo, h),
          (h, -lo), (h, 1.0 + lo)]
    foot = np.array([c + a * e1 + b * e2 for a, b in uv])
    x = np.array([1.0, 0.0, 0.0])  # x̂, not _promised's ẑ: these rays include misses
    d = np.concatenate([np.tile(x, (len(uv), 1)), np.tile(-x, (len(uv), 1))])
    return [(shape, np.concatenate([foot, foot]) - 2.0 * p * d, d)]


# --- shapes24 (twelfth stop): rays exactly through edges, rims, tangencies and the apex ---

#: Scales of :func:`_edges`: the powers of two nearest :data:`SCALES` (2⁻⁷, 1, 2⁷), so
#: that every coordinate below is a short dyadic number, exact in float32 and float64.
EDGE_SCALES = (2.0 ** -7, 1.0, 2.0 ** 7)


def _edges(s: float) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """Axis-aligned shapes and rays along coordinate axes that meet them exactly at a
    boundary: a ray lying in a box face's plane (over the face, along an edge, and beside
    the face: a miss), in a capped cylinder's or a cone's cap plane and an open tube's end
    plane, along a cylinder's wall line (onto the cap's rim), tangent to a cylinder's wall
    (one touching point, entry = exit) and to a half-cylinder's curved half, lying in a
    half-cylinder's cut plane, and through a cone's apex perpendicular to its axis (a touch
    at the apex). Every value is a short dyadic number, so the shape and the ray are the
    same in every dtype and the exact answer is that of the closed solid (the oracles'
    boundaries are closed: a touch is a hit). Written after reading the census survivors
    976/988/989, 1220/1266/1283/1294/1296, 1397/1418 and 1099/1100/1108/1138
    (docs/function-checks.md §4, twelfth stop), which only such rays tell apart."""
    x, y, z = (np.array(v, dtype=float) for v in np.eye(3))
    out = []

    def rays(shape, rows):
        o = np.array([r[0] for r in rows], dtype=float) * s
        d = np.array([r[1] for r in rows], dtype=float)
        out.append((shape, o, d))

    # box [−0.125, 0.625] × [−0.375, 0.125] × [0, 1] (·s)
    box = {"shape": "box", "center": [0.25 * s, -0.125 * s, 0.5 * s],
           "size": [0.75 * s, 0.5 * s, 1.0 * s]}
    rays(box, [((-1.125, -0.375, 0.5), x), ((1.125, 0.125, 0.25), -x),   # in y-face planes
               ((0.25, -1.125, 0.0), y), ((0.625, 0.0, 3.0), -z),        # z- and x-face planes
               ((-1.125, -0.375, 0.0), x), ((0.625, 0.125, -2.0), z),    # along edges
               ((-1.125, -0.375, 1.5), x), ((0.625, 1.0, 1.5), -y)])     # beside a face: misses
    # capped cylinder of axis ẑ, radius 0.375, z ∈ [−0.5, 0.5], axis through x = 0.25
    cyl = {"shape": "cylinder", "base": [0.25 * s, 0.0, -0.5 * s],
           "top": [0.25 * s, 0.0, 0.5 * s], "radius": 0.375 * s}
    # (in the top cap's plane, up the wall onto the base rim and tangent at the top rim
    # Mitsuba 3.9 misses: its capped cylinder, a transformed unit tube and two discs, breaks
    # those ties by its own rounding, so they are not asked)
    rays(cyl, [((0.375, 1.5, -0.5), -y),                                 # in the base's plane
               ((0.25, -0.375, 1.25), -z),                               # down the wall line
               ((-1.75, 0.375, 0.125), x)])                              # tangent to the wall
    tube = dict(cyl, capped=False)
    rays(tube, [((-1.5, 0.125, 0.5), x), ((0.375, 1.5, -0.5), -y),      # in the end planes
                ((-1.75, 0.375, -0.25), x)])                             # tangent
    # cone of axis −ẑ: apex (0.125, 0, 0.5), base disc z = −0.5 of radius 0.5 (k = 1/2)
    cone = {"shape": "cone", "base": [0.125 * s, 0.0, -0.5 * s], "apex": [0.125 * s, 0.0, 0.5 * s],
            "radius": 0.5 * s}
    rays(cone, [((-0.875, 0.0, 0.5), x), ((0.125, 1.5, 0.5), -y),       # through the apex, ⊥ axis
                ((-1.5, 0.125, -0.5), x), ((0.25, -1.5, -0.5), y)])      # in the base plane
    # half-cylinder of axis ẑ, radius 0.375, flat normal ŷ (the solid is y ≤ 0)
    half = {"shape": "half_cylinder", "base": [0.0, 0.0, -0.5 * s], "top": [0.0, 0.0, 0.5 * s],
            "radius": 0.375 * s, "flat_normal": [0.0, 1.0, 0.0]}
    rays(half, [((-1.5, 0.0, 0.125), x), ((0.125, 0.0, -1.5), z),       # in the cut plane
                ((-1.5, -0.375, 0.25), x)])                              # tangent to the curve
    return out


#: Rays per cone and scale of :func:`_over_apex`.
OVER_APEX_RAYS = 20


def _over_apex(s: float, rng: np.random.Generator) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    """Rays perpendicular to a cone's axis up to rounding (``d·û`` of rounding size, either
    sign), 0.1–0.5 s beyond the apex and inside the mirror nappe there (within 0.9 of its
    radius): the line crosses the other nappe twice and misses the solid. Its reduced
    ``B = −(1 + k²) ζ₀ (d·û)`` (``ζ₀`` the depth of the point nearest the apex) is then of
    rounding size, of either sign, so a branch meant for one-root lines that reads the
    sign of ``B`` on these two-root rows reports the mirror nappe's chord as a hit (mutant
    1118 of the census, docs/function-checks.md §4, twelfth stop). The check's two cones
    (capped and open), generic orientations."""
    out = []
    for cone in (c for c in _shapes(s) if c["shape"] == "cone"):
        apex, base = np.asarray(cone["apex"]), np.asarray(cone["base"])
        u = (base - apex) / np.linalg.norm(base - apex)
        k = cone["radius"] / np.linalg.norm(base - apex)
        e1 = _perpendicular(u)
        e2 = np.cross(u, e1)
        n = OVER_APEX_RAYS
        up = rng.uniform(0.1, 0.5, n) * s
        rr, ph = rng.uniform(0.0, 0.9, n) * k * up, rng.uniform(0.0, 2 * math.pi, n)
        foot = apex - up[:, None] * u + (rr * np.cos(ph))[:, None] * e1 + \
            (rr * np.sin(ph))[:, None] * e2
        ps = rng.uniform(0.0, 2 * math.pi, n)
        d = np.cos(ps)[:, None] * e1 + np.sin(ps)[:, None] * e2
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        out.append((cone, foot - rng.uniform(1.0, 3.0, (n, 1)) * s * d, d))
    return out


def _refused_shapes() -> list[tuple[dict, bool]]:
    """Shapes the scene format refuses (``True``: ``intersect`` must raise ``ValueError``)
    and two it accepts beside them (``False``): a cylinder and a cone of zero height (``top``
    or ``apex`` equal to ``base``; POV-Ray refuses them too, "degenerate cylinder/cone"),
    capped and open, and a half-cylinder of zero height, with a zero ``flat_normal``, and
    with one at ``cos = ±0.5`` and ``−1e-6`` to its axis (the format accepts ``|cos| ≤
    1e-9``, as at ``cos = 1e-10``, the second accepted row beside a perpendicular one).
    Written after the census survivors 1032, 1236, 1374, 1381 and 1386 (docs/
    function-checks.md §4, twelfth stop)."""
    p, q = [0.3, -0.2, 0.1], [0.3, -0.2, 0.9]
    out = []
    for capped in (True, False):
        out += [({"shape": "cylinder", "base": p, "top": p, "radius": 0.4, "capped": capped},
                 True),
                ({"shape": "cone", "base": p, "apex": p, "radius": 0.4, "capped": capped}, True)]
    half = {"shape": "half_cylinder", "base": p, "top": q, "radius": 0.4}
    out += [(dict(half, top=p, flat_normal=[0.0, 1.0, 0.0]), True),
            (dict(half, flat_normal=[0.0, 0.0, 0.0]), True)]
    out += [(dict(half, flat_normal=[math.sqrt(0.75), 0.0, c]), True) for c in (0.5, -0.5)]
    out += [(dict(half, flat_normal=[1.0, 0.0, c]), ok)
            for c, ok in ((-1e-6, True), (1e-10, False), (0.0, False))]
    return out


def _refusals(s: Subject) -> tuple[int, dict | None]:
    """The rows of :func:`_refused_shapes` the implementation has, and the first it answers
    wrongly (``None`` if none): a refused shape answered, or refused with another error
    than ``ValueError``, or an accepted one refused."""
    o, d = np.array([[0.3, -0.2, -2.0]]), np.array([[0.0, 0.0, 1.0]])
    n = 0
    for shape, refuse in _refused_shapes():
        try:
            with np.errstate(all="ignore"):
                t = s.intersect(shape, o, d)
            got = f"answered t = {np.asarray(t).tolist()}"
        except SkipCheck:  # a shape kind the implementation lacks
            continue
        except ValueError as exc:
            got = f"ValueError: {exc}"
            n += 1
            if refuse:
                continue
        except Exception as exc:  # noqa: BLE001 - any other error is a wrong refusal
            got = f"{type(exc).__name__}: {exc}"
        else:
            n += 1
            if not refuse:
                continue
        return n, {"shape": shape, "expected": "ValueError" if refuse else "an answer",
                   "got": got}
    return n, None


@functools.lru_cache(maxsize=2)
def _table(dtype_name: str) -> list[dict]:
    dt = np.dtype(dtype_name)
    rng = np.random.default_rng(20261215)
    out = []
    for s in SCALES:
        for shape in _shapes(s):
            shape = {k: (round_to(dt, v).tolist() if isinstance(v, list) else
                         float(round_to(dt, v)) if isinstance(v, float) else v)
                     for k, v in shape.items()}
            batches = [_rays(shape, s, rng)]
            if shape["shape"] == "cone" and shape.get("capped", True):
                # their own stream: the other rays stay as they were drawn
                batches.append(_apex_rays(shape, s, np.random.default_rng(
                    (20261224, SCALES.index(s)))))
            for o, d in batches:
                o, d = round_to(dt, o), round_to(dt, d)
                fr = oracles.frames([shape])  # (the shape's own arithmetic once per batch)
                exact = [oracles.nearest([shape], o[i], d[i], frames=fr)
                         for i in range(len(o))]
                out.append({"shape": shape, "scale": s, "o": o, "d": d,
                            "t": np.array([e[0] for e in exact]),
                            "cos": np.array([e[1] for e in exact])})
        # their own stream, so the rays above stay as they were drawn
        prng = np.random.default_rng((20261224, 24, SCALES.index(s)))
        for shape, n in _promised(s):
            shape = {k: (round_to(dt, v).tolist() if isinstance(v, list) else v)
                     for k, v in shape.items()}
            o, d = _rays(shape, s, prng) if n is None else _along(shape, s, n, prng)
            o, d = round_to(dt, o), round_to(dt, d)
            fr = oracles.frames([shape])  # (the shape's own arithmetic once per batch)
            exact = [oracles.nearest([shape], o[i], d[i], frames=fr) for i in range(len(o))]
            out.append({"shape": shape, "scale": s, "o": o, "d": d,
                        "t": np.array([e[0] for e in exact]),
                        "cos": np.array([e[1] for e in exact])})
        # their own stream too: exact zeros of d along an axis or a face (:func:`_aligned`)
        aligned = _aligned(s, np.random.default_rng((20261224, 25, SCALES.index(s))))
        aligned += _axial(s, np.random.default_rng((20261225, 26, SCALES.index(s))))
        aligned += _rectangle_edges(s)
        for shape, o, d in aligned:
            shape = {k: (round_to(dt, v).tolist() if isinstance(v, list) else v)
                     for k, v in shape.items()}
            o, d = round_to(dt, o), round_to(dt, d)
            fr = oracles.frames([shape])  # (the shape's own arithmetic once per batch)
            exact = [oracles.nearest([shape], o[i], d[i], frames=fr) for i in range(len(o))]
            out.append({"shape": shape, "scale": s, "o": o, "d": d,
                        "t": np.array([e[0] for e in exact]),
                        "cos": np.array([e[1] for e in exact])})
    # shapes24: the exact-boundary rays of :func:`_edges` (exact in every dtype) and the
    # rays over a cone's apex of :func:`_over_apex` (their own stream)
    rows = [(s, shape, o, d) for s in EDGE_SCALES for shape, o, d in _edges(s)]
    over = [(s, {k: (round_to(dt, v).tolist() if isinstance(v, list) else v)
                 for k, v in shape.items()}, o, d)
            for s in SCALES for shape, o, d in _over_apex(
                s, np.random.default_rng((20261225, 27, SCALES.index(s))))]
    rows += over
    for n, (s, shape, o, d) in enumerate(rows):
        o, d = round_to(dt, o), round_to(dt, d)
        fr = oracles.frames([shape])  # (the shape's own arithmetic once per batch)
        exact = [oracles.nearest([shape], o[i], d[i], frames=fr) for i in range(len(o))]
        out.append({"shape": shape, "scale": s, "o": o, "d": d,
                    "set": "edges" if n < len(rows) - len(over) else "over_apex",
                    "t": np.array([e[0] for e in exact]),
                    "cos": np.array([e[1] for e in exact])})
    return out


def _verdict(errs: list, bounds: list, rows: dict[str, list], unsupported: set[str],
             what: str) -> Outcome:
    """The worst ray over every shape the implementation has (skipped if it has none)."""
    if not errs:
        raise SkipCheck(f"the implementation intersects none of {sorted(unsupported)}")
    out = worst_case(np.concatenate(errs), np.concatenate(bounds),
                     {k: np.array(v, dtype=object if k == "shape" else None)
                      for k, v in rows.items()}, what)
    if unsupported:
        out.message += f" (shapes it lacks, skipped: {', '.join(sorted(unsupported))})"
    return tagged(out, "forward")


@check("intersect_random_rays", "intersections", {"intersect"},
       "nearest t of seeded random rays (hits, misses, near-axis) with every shape but the "
       "torus at scales 0.01, 1, 100, against mpmath crossings within C·u·(t* + X)·κ; "
       "rays exactly through edges, rims, tangencies and a cone's apex; the shapes the "
       "format refuses raise ValueError")
def intersect_random_rays(s: Subject) -> Outcome:
    errs, bounds, rows = [], [], {"shape": [], "scale": [], "o": [], "d": [], "t": [],
                                  "t_exact": []}
    unsupported = set()
    for b in _table(s.dtype.name):
        try:
            with np.errstate(all="ignore"):
                t = s.intersect(b["shape"], b["o"], b["d"])
        except SkipCheck:  # an adapter without this kind of shape (e.g. Mitsuba's box)
            unsupported.add(b["shape"]["shape"])
            continue
        t_ex = b["t"]
        x = np.linalg.norm(b["o"], axis=1)
        hit = np.isfinite(t_ex)
        with np.errstate(invalid="ignore"):
            err = np.where(hit, np.abs(t - t_ex), np.where(np.isfinite(t), np.inf, 0.0))
        err = np.where(np.isnan(err), np.inf, err)
        bound = C_HIT * s.u * (np.where(hit, t_ex, 0.0) + x) * (1 + 1 / np.maximum(b["cos"],
                                                                                  1e-300))
        errs.append(err)
        bounds.append(bound)
        n = len(t)
        rows["shape"] += [b["shape"]["shape"]] * n
        rows["scale"] += [b["scale"]] * n
        rows["o"] += list(b["o"])
        rows["d"] += list(b["d"])
        rows["t"] += list(t)
        rows["t_exact"] += list(t_ex)
    out = _verdict(errs, bounds, rows, unsupported, "|t − t*|")
    n, wrong = _refusals(s)
    if wrong is not None:
        said = "refuses" if wrong["expected"] == "ValueError" else "accepts"
        return Outcome(False, counterexample=wrong, cases=out.cases + n,
                       message=f"a shape the scene format {said} was answered otherwise "
                               f"({wrong['got']}); the rays: {out.message}")
    out.message += f"; {n} shapes the format refuses or accepts beside them answered as it says"
    out.cases += n
    return out


#: Scene scales of :func:`intersect_scale`: powers of two from 2⁻⁴⁰ ≈ 9e-13 to 2⁴⁰ ≈ 1.1e12,
#: so that scaling the rounded inputs is exact and the exact answer scales exactly (t·s).
SCALE_EXPONENTS = tuple(range(-40, 41, 10))
#: Distances to the hit, relative to the object's size: 1e-12 .. 1e8.
HIT_DISTANCES = tuple(10.0 ** k for k in range(-12, 9, 2))
#: Largest position error (the bound, relative to the object's size) at which a hit is
#: still tested: farther, the dtype cannot say where on the object the ray lands (float32
#: from 1e8 away: ±6 sizes), so only distances with C·u·(t + 1) ≤ 1e-3 are drawn.
RESOLVED = 1e-3


def _scaled(shape: dict, s: float) -> dict:
    fields = oracles.oracle(shape["shape"]).fields
    return {k: ((np.asarray(v) * s).tolist() if fields.get(k) in oracles.SIZED else v)
            for k, v in shape.items()}


@functools.lru_cache(maxsize=2)
def _scale_table(dtype_name: str) -> list[dict]:
    """Per shape at scale 1: rays ``o = p − t·d`` toward exact surface points ``p`` at
    every distance of :data:`HIT_DISTANCES`, rounded, with the exact nearest crossing and,
    where that crossing is within the bound of ``t = 0`` (float32 at 1e-12), the next one
    (either is right: the rounding of ``o`` decides the side); ``near`` marks the rows whose
    origin is within the bound of the surface, where a crossing at ``t ≈ 0`` is right too."""
    from mpmath import mpf

    from ..stability.spawned import _cone_dir, _magnitude

    dt = np.dtype(dtype_name)
    u = float(np.finfo(dt).eps) / 2
    rng = np.random.default_rng(20261223)
    out = []
    for shape in _shapes(1.0):
        shape = {k: (round_to(dt, v).tolist() if isinstance(v, list) else
                     float(round_to(dt, v)) if isinstance(v, float) else v)
                 for k, v in shape.items()}
        size = _magnitude(shape)
        spec = oracles.oracle(shape["shape"])
        o, d, rel = [], [], []
        for _ in range(2):
            p, n = spec.surface_point(shape, rng)
            dv = np.asarray(_cone_dir(n, -1, rng))
            pf = np.array([float(x) for x in p])
            for t in HIT_DISTANCES:
                if C_HIT * u * (t + 1) > RESOLVED:  # float32 beyond 1e2: hit or miss is luck
                    continue
                o.append(pf - t * size * dv)
                d.append(dv)
                rel.append(t)
        o, d = round_to(dt, np.array(o)), round_to(dt, np.array(d))
        t_ex, cos, alt = [], [], []
        fr = oracles.frames([shape])  # (the shape's own arithmetic once per batch)
        for i in range(len(o)):
            t, c = oracles.nearest([shape], o[i], d[i], frames=fr)
            x = max(float(np.max(np.abs(o[i]))), size)
            bound = C_HIT * u * (t + x) * (1 + 1 / max(c, 1e-300)) if np.isfinite(t) else 0.0
            t_ex.append(t)
            cos.append(c)
            alt.append(oracles.nearest([shape], o[i], d[i], t_min=mpf(bound), frames=fr)[0]
                       if np.isfinite(t) and t <= bound else t)
        # an origin within the bound of the surface may see it at t ≈ 0 whatever t* is
        near = np.array(rel) * size <= C_HIT * u * np.maximum(np.max(np.abs(o), axis=1), size) * (
            1 + 1 / np.maximum(np.array(cos), 1e-300))
        out.append({"shape": shape, "size": size, "o": o, "d": d, "t_rel": np.array(rel),
                    "t": np.array(t_ex), "cos": np.array(cos), "t_alt": np.array(alt),
                    "near": near})
    return out


@check("intersect_scale", "intersections", {"intersect"},
       "scale covariance: every shape but the torus scaled by s = 2^-40..2^40 (1e-12..1e12) "
       "gives s·t, for hits at 1e-12..1e8 times the object's size (any fixed epsilon "
       "fails at some scale), within C·u·(t* + X)·κ")
def intersect_scale(s: Subject) -> Outcome:
    errs, bounds = [], []
    rows: dict[str, list] = {"shape": [], "scale": [], "t_relative": [], "o": [], "d": [],
                             "t": [], "t_exact": []}
    unsupported = set()
    for b in _scale_table(s.dtype.name):
        for e in SCALE_EXPONENTS:
            sc = 2.0 ** e
            try:
                with np.errstate(all="ignore"):
                    t = s.intersect(_scaled(b["shape"], sc), b["o"] * sc, b["d"])
            except SkipCheck:
                unsupported.add(b["shape"]["shape"])
                break
            t_ex, t_alt = b["t"] * sc, b["t_alt"] * sc
            x = np.maximum(np.max(np.abs(b["o"]), axis=1), b["size"]) * sc
            hit = np.isfinite(t_ex)
            with np.errstate(invalid="ignore"):
                err = np.where(hit, np.minimum(np.abs(t - t_ex), np.abs(t - t_alt)),
                               np.where(np.isfinite(t), np.inf, 0.0))
                err = np.where(hit & (t_alt == np.inf) & (t == np.inf), 0.0, err)
            err = np.where(np.isnan(err), np.inf, err)
            bound = C_HIT * s.u * (np.where(hit, t_ex, 0.0) + x) * (
                1 + 1 / np.maximum(b["cos"], 1e-300))
            err = np.where(b["near"] & (t >= 0) & (t <= bound), 0.0, err)
            errs.append(err)
            bounds.append(bound)
            k = len(t)
            rows["shape"] += [b["shape"]["shape"]] * k
            rows["scale"] += [sc] * k
            rows["t_relative"] += list(b["t_rel"])
            rows["o"] += list(b["o"] * sc)
            rows["d"] += list(b["d"])
            rows["t"] += list(t)
            rows["t_exact"] += list(t_ex)
    return _verdict(errs, bounds, rows, unsupported, "|t − s·t*|")
