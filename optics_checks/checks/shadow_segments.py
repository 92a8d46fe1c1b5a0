"""Shadow queries: is the segment from a point to a spherical light's sample blocked?

Renderers answer a shadow ray with shortcuts before any root: a cull of the shapes whose
bounds or half-space cannot reach the light (the reference's ``Plane.may_shadow`` and
bounding cones), and certificates that decide a segment without the roots (the torus's
``occludes``/``clears``). None of them shows in a nearest-hit query, so this check asks
the protocol's ``occluded`` directly and judges every answer against the exact segment:

* plane: the light's ball wholly on one side, points on both sides at distances 1e-6..10
  of the scene's scale (a cull that trusts the wrong side, or a fixed distance, fails);
* torus: points in the hole (in and out of the tube's slab), above it, around it and
  inside the tube, toward balls in the hole, in the tube, beside and above it, so that
  every certificate branch (outside the slab, the hole's tangent line, the pieces) runs;
* torus, grazing: segments passing the tube within 1e-7 and 3e-7 of r outside or
  inside its rims, and mid-plane chords just inside the outer equator (below the
  certificates' 1e-6 margins and the cull's 1e-6 slack);
* torus, pieces: steep segments ending 0.97r from the core high on the outer side, and
  chords at 0.995r whose ρ crosses R twice, and segments wholly inside the tube across
  the mid-plane (clear), about the checked axis and about −z exactly (what the pieces
  certificate, the mid-plane certificate and the in-plane frame must get right);
* parallelograms (rectangles with an obtuse and with an acute corner): segments near the
  far corners of the long diagonal, past a bound built from the short one;
* capped cone, capped cylinder, half-cylinder: points inside and around them toward a
  light beyond their bounds (a ray leaving a convex solid crosses it once: decided by
  ``contains`` in the reference); and points just outside each face of the
  half-cylinder, inside its bounding sphere, toward a ball on that face's side (clear:
  an inside test reaching past a face blocks them);
* a disk and a plane with normal +z, segments exactly along ±z (``d·n = ±1`` exactly);
  planes 3 units from the origin with the light between origin and plane (the
  half-space test's offset sign);
* sphere and box: the bounding-cone cull, with balls beside, behind and around them;

at scales 0.01, 1 and 100 (docs/function-checks.md §6). Oracle: the mpmath crossings
(docs/verification-methods.md), for the torus the quartic's mp coefficients solved by
``numpy.roots`` (LAPACK's companion eigenvalues) and polished by Newton in mp. A segment
is judged only where every crossing is farther than ``4096·u·P`` from both ends and from
any other crossing, and no complex pair of the torus quartic lies that near the real axis
(a near tangency): there the answer is free.
"""

from __future__ import annotations

import functools

import mpmath
import numpy as np
from mpmath import mp, mpf

from .. import shapes as oracles
from ..exact import vadd, vdot, vec, vmul, vnorm, vsub, vunit
from ..protocol import Subject, round_to
from ..registry import SkipCheck, check
from ..results import Outcome

SCALES = (0.01, 1.0, 100.0)
#: Free band around the ends and tangencies, in units of ``u·P``.
FREE_ULPS = 4096.0
#: Working digits of the oracle (coefficients, polishing).
DPS = 30


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _in_ball(rng: np.random.Generator, n: int, centre, radius: float) -> np.ndarray:
    """``n`` points uniform in the ball (radius shrunk by 1e-3: strictly inside)."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.asarray(centre) + d * (0.999 * radius * rng.random((n, 1)) ** (1 / 3))


def _plane_cases(s: float, rng) -> list[tuple]:
    n = _unit([0.2, -0.3, 0.9])
    c = np.array([0.1, 0.2, -0.1]) * s
    shape = {"shape": "plane", "point": c.tolist(), "normal": n.tolist()}
    t1 = _unit(np.cross(n, [1.0, 0.0, 0.0]))
    t2 = np.cross(n, t1)
    radius = 0.3 * s
    out = []
    for side in (1.0, -1.0):
        centre = c + side * (radius + 0.5 * s) * n + 0.4 * s * t1
        pts = []
        for k in (1e-6, 1e-3, 0.1, 0.5, 0.9, 2.0, 10.0):
            for sign in (1.0, -1.0):
                for _ in range(3):
                    a, b = rng.uniform(-2, 2, 2) * s
                    pts.append(c + sign * k * s * n + a * t1 + b * t2)
        pts = np.array(pts)
        out.append((shape, pts, _in_ball(rng, len(pts), centre, radius), centre, radius))
    return out


def _torus(s: float, axis=(0.3, 0.2, 0.9)):
    """The checked torus at scale ``s`` (about ``axis``): its dict, centre, axis, an
    in-plane frame (e1, e2), R and r."""
    ax = _unit(list(axis))
    c = np.array([0.2, -0.1, 0.3]) * s
    big, small = 1.0 * s, 0.35 * s
    shape = {"shape": "torus", "center": c.tolist(), "axis": ax.tolist(),
             "major_radius": big, "minor_radius": small}
    e1 = _unit(np.cross(ax, [1.0, 0.0, 0.0]))
    return shape, c, ax, e1, np.cross(ax, e1), big, small


def _torus_cases(s: float, rng) -> list[tuple]:
    shape, c, ax, e1, e2, big, small = _torus(s)

    def at(rho, z, phi):
        return c + rho * (np.cos(phi) * e1 + np.sin(phi) * e2) + z * ax

    def points(n):
        out = []
        while len(out) < n:
            kind = rng.integers(5)
            phi = rng.uniform(0, 2 * np.pi)
            if kind == 0:  # in the hole, in the slab
                rho, z = rng.uniform(0, big - small) , rng.uniform(-small, small)
            elif kind == 1:  # above or below the tube
                rho, z = rng.uniform(0, 1.6 * big), rng.choice((-1, 1)) * rng.uniform(
                    small, 2 * small)
            elif kind == 2:  # around it
                rho, z = rng.uniform(big + small, 2 * big), rng.uniform(-2 * small, 2 * small)
            elif kind == 3:  # inside the tube
                rho, z = big + rng.uniform(-0.9, 0.9) * small, rng.uniform(-0.4, 0.4) * small
            else:  # anywhere near
                rho, z = rng.uniform(0, 2 * big), rng.uniform(-2 * small, 2 * small)
            core = np.hypot(rho - big, z)
            if abs(core - small) > 1e-3 * small:  # on no surface
                out.append(at(rho, z, phi))
        return np.array(out)

    balls = [(at(0.2 * big, 0.5 * small, 0.3), 0.1 * s),           # in the hole
             (at(big - small - 0.05 * s, -0.3 * small, 1.0), 0.04 * s),  # by the inner wall
             (at(big, 0.0, 2.0), 0.1 * s),                          # in the tube
             (at(2.5 * big, 0.2 * small, 4.0), 0.3 * s),            # beside it
             (at(0.5 * big, 3 * small, 5.0), 0.2 * s)]              # above it
    return [(shape, points(16), _in_ball(rng, 16, centre, radius), centre, radius)
            for centre, radius in balls]


#: Relative gaps of the torus's grazing segments: far above the free band (4096·u·P),
#: below the certificates' own margins (1e-6 of r) and the cull's slack (1e-6).
GRAZE = (1e-7, 3e-7)


def _torus_grazing_cases(s: float) -> list[tuple]:
    """Segments that pass the tube within ``GRAZE`` of its surface: along the axis just
    outside and just inside the inner and outer rims (clear and blocked), and in the
    mid-plane just inside the outer equator (a short chord: blocked), where a
    certificate or a cull trusting a slack of 1e-6 goes wrong."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for g in GRAZE:
        for k, phi in enumerate((0.4, 1.9, 3.3, 5.0)):
            radial = np.cos(phi) * e1 + np.sin(phi) * e2
            for rho in (big + small * (1 + g), big - small * (1 + g),   # miss by g·r
                        big + small * (1 - g), big - small * (1 - g)):  # clip the rim
                sign = 1.0 if k % 2 else -1.0
                p.append(c + rho * radial - sign * 2 * small * ax)
                q.append(c + rho * radial + sign * 2 * small * ax)
            # mid-plane chord just inside the outer equator: from far to far
            t = np.cross(ax, radial)
            d_perp = (big + small) * (1 - g)
            p.append(c + d_perp * radial - 3 * big * t)
            q.append(c + d_perp * radial + 3 * big * t)
    # one ball holding every end (the culls then pass them all to the certificates)
    return [(shape, np.array(p), np.array(q), c, 4.0 * big)]


def _torus_pieces_cases(s: float) -> list[tuple]:
    """Segments the pieces certificate must not clear: vertical ones between 2r above
    the mid-plane and a point 0.97r from the core at 45° up the outer side (both ways;
    a piece's height offset is its *lowest* point's), and chords at height 0.995r whose
    ρ runs R + 0.2r → R − 0.2r → R + 0.2r over four equal pieces (a piece whose ρ range
    holds R is 0 from it in ρ); these cross the tube, never the mid-plane. And vertical
    segments wholly inside the tube across the mid-plane (no crossing: clear; the
    "crosses the mid-plane inside, ends outside" certificate must see the end inside),
    and wholly inside it on one side, moving away from the mid-plane (clear).
    Twice: about the checked axis, and about −z exactly (a frame built for n_z > 0, or
    one choosing its sign from another component, divides by 1 + n_z = 0 there)."""
    return [_torus_pieces(s, (0.3, 0.2, 0.9)), _torus_pieces(s, (0.0, 0.0, -1.0)),
            _torus_long_chords(s), _torus_tilted_chords(s), _torus_bottom_entries(s),
            _torus_leak_chords(s), _torus_top_chords(s)]


def _torus_top_chords(s: float) -> tuple:
    """Chords parallel to the mid-plane at height ±r(1 − g) over the core circle (g in
    :data:`GRAZE`): each crosses the tube twice, √(2g)·r and more apart (blocked), and the
    twins at ±r(1 + g) pass over it (clear). A slab test narrower than the tube by more
    than g·r (``r − margin`` where ``r + margin`` is meant) clears the first, wholly outside
    the narrowed slab (written after the census's survivor 1769; docs/function-checks.md
    §4)."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for g in GRAZE:
        for k, phi in enumerate((0.3, 1.8, 3.4, 4.9)):
            radial = np.cos(phi) * e1 + np.sin(phi) * e2
            t = np.cross(ax, radial)
            for z in (small * (1 - g), small * (1 + g)):
                z = z if k % 2 else -z
                p.append(c + big * radial + z * ax - 3 * big * t)
                q.append(c + big * radial + z * ax + 3 * big * t)
    return shape, np.array(p), np.array(q), c, 4.0 * big


def _torus_long_chords(s: float) -> tuple:
    """Chords 16R long in the slab (height 0.5r) through the hole, 6R off-centre, so that
    one of the four pieces spans the whole torus with both ends 2R from the axis: the
    piece's ρ is smallest inside it (near the axis, where the chord passes), not at an
    end, and the chord crosses the tube (blocked). A certificate that misplaces the
    nearest approach to the axis takes the ends' ρ for the piece's and clears it."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for phi in (0.7, 2.2, 3.9, 5.4):
        t = np.cos(phi) * e1 + np.sin(phi) * e2
        mid = c + 0.5 * small * ax + 0.1 * big * np.cross(ax, t)
        p.append(mid - 10 * big * t)
        q.append(mid + 6 * big * t)
    return (shape, np.array(p), np.array(q), c, 12.0 * big)


def _torus_tilted_chords(s: float) -> tuple:
    """Chords rising at slope 0.044 (dz² ≈ 0.0019, so ``|d⊥|² = 1 − dz²`` is not 1)
    through the hole 0.1R off the axis at height 0.25r, from 2000R away below the slab to
    10R beyond: the slab stretch is ~16R, the hole passage the middle of its third piece,
    whose ends are ~2R from the axis, and the chord crosses the tube at heights
    0.25r ± 0.13r on both sides (blocked; it crosses the mid-plane 2R out, outside the
    tube, so the mid-plane certificate stays silent). The nearest approach to the axis
    must be −op·d⊥/|d⊥|²: without the division it lands 2000R·dz² ≈ 3.9R early, outside
    the piece, and the piece's ρ is taken from its ends (clear: a light leak)."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for phi in (0.4, 1.9, 3.5, 5.0):
        t = np.cos(phi) * e1 + np.sin(phi) * e2
        d = _unit(t + 0.044 * ax)
        mid = c + 0.25 * small * ax + 0.1 * big * np.cross(ax, t)
        p.append(mid - 2000 * big * d)
        q.append(mid + 10 * big * d)
    return (shape, np.array(p), np.array(q), c, 12.0 * big)


#: (φ, slope, sideways, entry offset /r, start before the entry /R, end after it /r) of
#: :func:`_torus_bottom_entries`: found by a search of 20,000 such segments for those whose
#: first piece's start, read as op + lo/d⊥ instead of op + lo·d⊥, lands in the hole (the
#: answers are the oracle's).
BOTTOM_ENTRIES = ((2.404, 0.278, 0.295, -0.022, 0.174, 3.918),
                  (5.44, 0.207, -0.135, -0.076, 0.188, 3.462),
                  (2.267, 0.249, -0.094, -0.025, 0.214, 3.211),
                  (5.485, 0.247, 0.136, 0.003, 0.153, 3.755))


def _torus_bottom_entries(s: float) -> tuple:
    """Segments entering the slab |z| ≤ r just under the core circle (ρ = R + offset·r,
    z = −r), rising inward at slope 0.2–0.3 through the tube's bottom into the hole
    (blocked), from 0.15–0.21R before the entry: the first piece starts at the slab
    entry, inside the tube's ρ range, and ends in the hole, so its box is near the core
    point only through its start's ρ. A start's ρ from op + lo/d⊥ (componentwise) lands
    in the hole for these directions, and the piece is cleared (a light leak)."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for phi, slope, side, off, before, after in BOTTOM_ENTRIES:
        radial = np.cos(phi) * e1 + np.sin(phi) * e2
        d = _unit(-radial + side * np.cross(ax, radial) + slope * ax)
        entry = c + (big + off * small) * radial - small * ax
        p.append(entry - before * big * d)
        q.append(entry + after * small * d)
    return (shape, np.array(p), np.array(q), c, 12.0 * big)


def _torus_pieces(s: float, axis) -> tuple:
    shape, c, ax, e1, e2, big, small = _torus(s, axis)
    p, q = [], []
    for phi in (0.7, 2.2, 3.9, 5.4):
        radial = np.cos(phi) * e1 + np.sin(phi) * e2
        w = 0.97 * small * np.sqrt(0.5)  # 0.97r from the core at 45°
        inside = c + (big + w) * radial + w * ax
        above = inside + (2 * small - w) * ax
        p += [inside, above]
        q += [above, inside]
        # wholly inside the tube across the mid-plane (ends 0.58r from the core): clear
        deep = c + (big + 0.3 * small) * radial
        p.append(deep + 0.5 * small * ax)
        q.append(deep - 0.5 * small * ax)
        # wholly inside the tube on one side of the mid-plane, moving away from it: clear
        # (a mid-plane crossing taken at t = +z0/dz lands inside the tube and blocks it)
        p.append(deep + 0.1 * small * ax)
        q.append(deep + 0.5 * small * ax)
        t = np.cross(ax, radial)
        rho_min, rho_quarter = big - 0.2 * small, big + 0.2 * small
        half = 2 * np.sqrt(rho_quarter ** 2 - rho_min ** 2)  # ρ(half/2) = R + 0.2r
        mid = c + rho_min * radial + 0.995 * small * ax
        p.append(mid - half * t)
        q.append(mid + half * t)
    return (shape, np.array(p), np.array(q), c, 4.0 * big)


#: Long chords across the checked torus's box (in units of s from its centre) that cross
#: the tube: their stretch in the slab |z| ≤ r spans several pieces, and a piece's far-end
#: height computed wrongly (z0 + b/dz for z0 + b·dz) clears them. Found by the ninth
#: stop's mutation triage (benchmarks/mutation_sizes.py triage-shadow, mutant 1870), as 73
#: of 40,000 random segments of the box; every one blocked by the exact segment.
LEAK_CHORDS = (((-2.433456, 2.453132, -0.823594), (0.613307, -2.154461, 2.179846)),
               ((-2.614421, 1.760623, 1.760242), (0.549901, -0.494079, -1.979908)),
               ((1.213472, 0.683321, -2.427794), (-0.333231, -0.990422, 1.098866)),
               ((2.913486, -2.511135, 0.542078), (-1.782083, -0.253316, -0.517731)),
               ((2.510704, 2.228506, 0.015084), (-0.67552, -1.090269, -1.362328)),
               ((1.439466, -2.900604, 1.656558), (-0.722682, 0.825475, -2.193141)))


def _torus_leak_chords(s: float) -> tuple:
    shape, c, *_, big, _small = _torus(s)
    p = np.array([c + s * np.array(a) for a, _ in LEAK_CHORDS])
    q = np.array([c + s * np.array(b) for _, b in LEAK_CHORDS])
    return (shape, p, q, c, 4.0 * big)


def _torus_margin_cases(s: float) -> list[tuple]:
    """The certificates' margins, aimed (twelfth stop, docs/function-checks.md §4): segments
    that end just inside the tube after crossing the mid-plane in it, that end just inside
    the hole's wall, that leave the hole toward the tube, and chords from 1e9R away that
    cross the tube just below its top."""
    return [_torus_tube_ends(s), _torus_wall_ends(s), _torus_hole_exits(s),
            _torus_far_chords(s)]


def _torus_tube_ends(s: float) -> tuple:
    """Segments along the axis wholly inside the tube, from 0.5r on one side of the
    mid-plane to r(1 − g) from the core on the other (g in :data:`GRAZE`, below the
    mid-plane certificate's 1e-6·r margin): no crossing (clear). A certificate that asks
    the end to be only ``r − margin`` from the core instead of ``r + margin`` takes the
    end for outside and blocks them."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for g in GRAZE:
        for k, phi in enumerate((0.5, 2.0, 3.6, 5.1)):
            radial = np.cos(phi) * e1 + np.sin(phi) * e2
            x = (0.3 if k % 2 else -0.3) * small
            top = np.sqrt((small * (1 - g)) ** 2 - x * x)
            sign = 1.0 if k < 2 else -1.0
            p.append(c + (big + x) * radial - sign * 0.5 * small * ax)
            q.append(c + (big + x) * radial + sign * top * ax)
    return (shape, np.array(p), np.array(q), c, 4.0 * big)


def _torus_wall_ends(s: float) -> tuple:
    """Segments from 0.3R off the axis at height z0 (0.4r, −0.7r) outward across the hole,
    parallel to the mid-plane, ending g·r beyond the inner wall ρ = R − √(r² − z0²) (in the
    tube: blocked) or g·r before it (clear), g in :data:`GRAZE`: the hole's-side tangent
    test must take its margins off the wall, not add them (a light leak)."""
    shape, c, ax, e1, e2, big, small = _torus(s)
    p, q = [], []
    for g in GRAZE:
        for k, phi in enumerate((0.6, 2.1, 3.7, 5.2)):
            radial = np.cos(phi) * e1 + np.sin(phi) * e2
            z0 = (0.4 if k % 2 else -0.7) * small
            wall = big - np.sqrt(small * small - z0 * z0)
            for rho in (wall + g * small, wall - g * small):
                p.append(c + 0.3 * big * radial + z0 * ax)
                q.append(c + rho * radial + z0 * ax)
    return (shape, np.array(p), np.array(q), c, 4.0 * big)


#: Segments (start, end in units of s from the checked torus's centre) from the hole, in
#: the slab, into the tube (blocked): found by a search of 100,000 such segments for those
#: a hole's-side tangent test with a wrong rise (z0/w0·dz/hi, z0·w0·dz·hi) or a wrong end
#: (op + hi/dp) clears, kept where every crossing is far (0.02–0.44 of R + r) from the ends
#: and from each other (the answers are the oracle's).
HOLE_EXITS = (((0.351, 0.288, -0.42), (1.178374, 0.088222, -0.895569)),
              ((0.611, 0.269, -0.072), (0.603812, 1.289744, 0.04096)),
              ((-0.337, -0.469, 0.566), (-0.808038, 0.189725, 0.148717)),
              ((-0.212, -0.483, -0.198), (0.758891, -0.964751, 0.805402)),
              ((0.614, -0.153, -0.462), (0.598289, -0.224913, -0.317689)),
              ((0.368, -0.587, 0.275), (0.435356, -0.570839, 0.18572)))


def _torus_hole_exits(s: float) -> tuple:
    shape, c, *_, big, _small = _torus(s)
    p = np.array([c + s * np.array(a) for a, _ in HOLE_EXITS])
    q = np.array([c + s * np.array(b) for _, b in HOLE_EXITS])
    return (shape, p, q, c, 4.0 * big)


#: How far the far chords start, in R: where 64ε of the start's coordinates (the
#: certificates' rounding allowance, 1.4e-5·R) outgrows their 1e-6·r certainty margin.
FAR = 1e9
#: Depths below the tube's top of the far chords, in r.
FAR_DEPTHS = (2e-6, 5e-6, 1e-5)


def _torus_far_chords(s: float) -> tuple:
    """Chords from ``FAR``·R away (every coordinate of the start negative: the torus's axis
    is (1, 1, −2)/√6, the chords run along (1, 1, 1)/√3, parallel to the mid-plane) through
    the hole 0.1R off the axis at height ±r(1 − g), g in :data:`FAR_DEPTHS`: each crosses
    the tube on both sides of the hole, its crossings √(2g)·2r apart (blocked), far above
    the free band there (4096u·P, P ≈ 1e9R: 4.5e-4·R). A slab test or a pieces margin
    that loses the rounding allowance of the start's coordinates (64ε·|o|, 14 times the
    certainty margin 1e-6·r here; its sign, its abs, its term of the stretch length)
    clears them: a light leak."""
    ax = _unit([1.0, 1.0, -2.0])
    shape, c, *_, big, small = _torus(s, ax)
    along = _unit([1.0, 1.0, 1.0])
    side = np.cross(ax, along)
    p, q = [], []
    for g in FAR_DEPTHS:
        for sign in (1.0, -1.0):
            mid = c + sign * small * (1 - g) * ax + 0.1 * big * side
            p.append(mid - FAR * big * along)
            q.append(mid + 3 * big * along)
    return (shape, np.array(p), np.array(q), c, 4.0 * big)


def _bounded_cases(s: float, rng) -> list[tuple]:
    shapes = [{"shape": "sphere", "center": [0.1 * s, -0.2 * s, 0.05 * s], "radius": 0.6 * s},
              {"shape": "box", "center": [-0.1 * s, 0.1 * s, 0.0], "size": [0.9 * s, 0.5 * s,
                                                                           0.7 * s]}]
    out = []
    for shape in shapes:
        for centre, radius in (([2.0 * s, 0.3 * s, 0.1 * s], 0.4 * s),
                               ([0.0, 0.0, 0.0], 0.1 * s),   # inside the solid
                               ([-0.5 * s, 1.5 * s, 1.2 * s], 0.8 * s)):
            pts = rng.uniform(-2.5, 2.5, size=(12, 3)) * s
            out.append((shape, pts, _in_ball(rng, 12, centre, radius), np.array(centre),
                        radius))
    return out


def _parallelogram_cases(s: float, acute: bool = False) -> list[tuple]:
    """A rectangle shape with an obtuse angle between its edges (a parallelogram, whose
    long diagonal is ``e1 − e2``), or with ``acute`` an acute one (``e2`` reversed: the
    long diagonal is ``e1 + e2``): segments through it near the far corners of that
    diagonal and at random points, each to a small ball at its end. A bound built from
    the short diagonal alone culls the corner segments (either way round: both sides of
    the right angle). Each set has its own seeded draws (the other case sets are
    unchanged by it)."""
    rng = np.random.default_rng(int(20261224 + 1000 * np.log10(s) + (7 if acute else 0)))
    corner, e1, e2 = np.array([-0.4, -0.3, 0.1]) * s, np.array([0.9, 0.1, 0.0]) * s, \
        np.array([-0.6, 0.5, 0.2]) * s * (-1.0 if acute else 1.0)
    shape = {"shape": "rectangle", "corner": corner.tolist(), "edge1": e1.tolist(),
             "edge2": e2.tolist()}
    n = _unit(np.cross(e1, e2))
    far = ([(0.97, 0.97), (0.03, 0.03), (0.99, 0.99), (0.01, 0.01)] if acute else
           [(0.97, 0.03), (0.03, 0.97), (0.99, 0.01), (0.01, 0.99)])
    ab = [*far, *rng.uniform(0.0, 1.0, size=(8, 2))]
    out = []
    for k, (a, b) in enumerate(ab):
        x = corner + a * e1 + b * e2
        side = 1.0 if k % 2 else -1.0
        lateral = rng.normal(size=3) * 0.2 * s
        p0, q0 = x + side * 0.7 * s * n + lateral, x - side * 0.7 * s * n - lateral
        out.append((shape, p0[None], q0[None], q0 + 0.01 * s * n, 0.05 * s))
    return out


def _solid_cases(s: float) -> list[tuple]:
    """Capped cone, capped cylinder and half-cylinder, points inside and around them, to
    a ball beyond their bounds: a shadow ray leaving a convex solid crosses it once,
    which a renderer may decide by ``contains`` instead of the roots (the reference
    does). Its own seeded draws."""
    rng = np.random.default_rng(int(20261225 + 1000 * np.log10(s)))
    shapes = [{"shape": "cone", "base": [0.0, 0.0, -0.5 * s], "apex": [0.05 * s, 0.0, 0.6 * s],
               "radius": 0.45 * s},
              {"shape": "cylinder", "base": [0.0, 0.0, -0.4 * s],
               "top": [0.1 * s, 0.05 * s, 0.5 * s], "radius": 0.35 * s},
              {"shape": "half_cylinder", "base": [0.0, 0.0, -0.4 * s],
               "top": [0.0, 0.0, 0.5 * s], "radius": 0.4 * s, "flat_normal": [0.0, 1.0, 0.0]}]
    centre, radius = np.array([2.5 * s, 0.4 * s, 0.3 * s]), 0.3 * s
    out = []
    for shape in shapes:
        pts = rng.uniform(-0.6, 0.6, size=(16, 3)) * s
        out.append((shape, pts, _in_ball(rng, 16, centre, radius), centre, radius))
    # points inside the cone near its apex (82–96 % of the height, within 0.6 of the
    # radius there): the part of the solid farthest from its bounding sphere's centre, so
    # a sphere that does not hold the whole cone lets the cull drop their shadow rays
    cone = shapes[0]
    base, apex = np.array(cone["base"]), np.array(cone["apex"])
    axis = apex - base
    e1 = _unit(np.cross(axis, [0.0, 1.0, 0.0]))
    e2 = _unit(np.cross(axis, e1))
    f = rng.uniform(0.82, 0.96, 12)
    w = 0.6 * cone["radius"] * (1 - f) * np.sqrt(rng.uniform(0, 1, 12))
    ph = rng.uniform(0, 2 * np.pi, 12)
    tip = (base + f[:, None] * axis + w[:, None] * (np.cos(ph)[:, None] * e1
                                                   + np.sin(ph)[:, None] * e2))
    out.append((cone, tip, _in_ball(rng, 12, centre, radius), centre, radius))
    return out


def _half_cylinder_face_cases(s: float) -> list[tuple]:
    """Points just outside each face of a half-cylinder (gaps 1e-4..5e-2 of the scale,
    geometric) and inside its bounding sphere, each face toward a ball on its own side:
    the segments leave the convex solid's neighbourhood and cross nothing. An inside
    test that reaches past a face marks them crossed (blocked). Written after the ninth
    stop's triage (docs/function-checks.md §4). Its own seeded draws."""
    rng = np.random.default_rng(int(20261226 + 1000 * np.log10(s)))
    shape = {"shape": "half_cylinder", "base": [0.0, 0.0, -0.4 * s], "top": [0.0, 0.0, 0.5 * s],
             "radius": 0.4 * s, "flat_normal": [0.0, 1.0, 0.0]}
    mid, half, r, n = 0.05 * s, 0.45 * s, 0.4 * s, 12
    gap = s * 10.0 ** rng.uniform(-4.0, np.log10(5e-2), size=(4, n))
    out = []
    for side in (1.0, -1.0):  # beyond the top cap, beyond the base cap
        rho = 0.3 * s * np.sqrt(rng.uniform(0, 1, n))
        ph = rng.uniform(-np.pi, 0.0, n)  # the solid's side of the cut (y < 0)
        z = mid + side * (half + gap[int(side < 0)])
        pts = np.stack((rho * np.cos(ph), rho * np.sin(ph), z), axis=1)
        centre = np.array([0.0, -0.1 * s, mid + side * 3.0 * s])
        out.append((shape, pts, _in_ball(rng, n, centre, 0.3 * s), centre, 0.3 * s))
    # beyond the flat face (y > 0), toward +y
    pts = np.stack((rng.uniform(-0.35, 0.35, n) * s, gap[2],
                    mid + rng.uniform(-0.4, 0.4, n) * s), axis=1)
    centre = np.array([0.0, 3.0 * s, mid])
    out.append((shape, pts, _in_ball(rng, n, centre, 0.3 * s), centre, 0.3 * s))
    # beyond the curved face, toward −y
    ph = rng.uniform(-np.pi + 0.5, -0.5, n)
    pts = np.stack(((r + gap[3]) * np.cos(ph), (r + gap[3]) * np.sin(ph),
                    mid + rng.uniform(-0.3, 0.3, n) * s), axis=1)
    centre = np.array([0.0, -3.0 * s, mid])
    out.append((shape, pts, _in_ball(rng, n, centre, 0.3 * s), centre, 0.3 * s))
    return out


def _along_normal_cases(s: float) -> list[tuple]:
    """A disk and a plane with normal +z, segments exactly along ±z through them (the
    direction's cosine with the normal is exactly ±1, the ``d·n == 1`` row a guard
    placeholder can hide), and a few oblique ones."""
    disk = {"shape": "disk", "center": [0.1 * s, 0.2 * s, 0.0], "normal": [0.0, 0.0, 1.0],
            "radius": 0.6 * s}
    plane = {"shape": "plane", "point": [0.0, 0.0, 0.2 * s], "normal": [0.0, 0.0, 1.0]}
    out = []
    for shape, z in ((disk, 0.0), (plane, 0.2 * s)):
        xy = np.array([[0.1, 0.2], [0.3, 0.1], [-0.2, 0.4], [0.05, -0.3]]) * s
        p = np.column_stack([xy, np.full(4, z - 0.5 * s)])
        q = np.column_stack([xy, np.full(4, z + 0.5 * s)])
        p, q = np.vstack([p, q + [0.0, 0.0, 0.25 * s]]), np.vstack([q, p - [0.2 * s, 0, 0]])
        centre = np.array([0.0, 0.0, z])
        out.append((shape, p, q, centre, 1.2 * s))
    return out


def _offset_plane_cases(s: float) -> list[tuple]:
    """Planes far from the origin (offset ±3 scale units, normal +z), the light's ball
    between the origin and the plane, points beyond the plane: a half-space test that
    mixes up the offset's sign puts the light on the wrong side."""
    out = []
    for sign in (1.0, -1.0):
        plane = {"shape": "plane", "point": [0.1 * s, 0.2 * s, sign * 3.0 * s],
                 "normal": [0.0, 0.0, 1.0]}
        centre = np.array([0.3 * s, 0.0, sign * 2.0 * s])
        h = np.array([1e-3, 0.1, 0.5, 2.0]) * s
        xy = np.array([[0.2, -0.1], [-0.4, 0.3], [0.1, 0.5], [0.6, 0.0]]) * s
        p = np.column_stack([xy, sign * (3.0 * s + h)])
        rng = np.random.default_rng(int(20261226 + 1000 * np.log10(s) + sign))
        out.append((plane, p, _in_ball(rng, 4, centre, 0.3 * s), centre, 0.3 * s))
    return out


def _torus_crossings(shape: dict, o, d, band: float, size: float, frame: tuple | None = None):
    """Real crossings of the line (mp), and whether a complex pair lies near the real
    axis: a line missing the tube by ``g`` has a pair ``±i·√(g·r)`` roughly, so a pair
    within ``4√(band·size)`` may be a miss by less than ``band`` (a near tangency: free).
    The quartic is taken about the line's point nearest the centre (t shifted back
    after): from an origin 2000R away its float roots are too poor for the polish.
    ``frame``: the torus oracle's :meth:`~optics_checks.shapes.torus.TorusOracle.frame`
    of ``shape`` at :data:`DPS`, shared by the segments of one case set."""
    torus = oracles.oracle("torus")
    if frame is None:
        frame = torus.frame(shape)
    t0 = vdot(vsub(frame[0], o), d)
    o = vadd(o, vmul(t0, d))
    coeffs, _ = torus.quartic(shape, o, d, frame)
    guess = np.roots([float(c) for c in coeffs])
    ascending = coeffs[::-1]
    near = 4.0 * (band * size) ** 0.5
    real, tangent = [], False
    for z in guess:
        if abs(z.imag) > near:
            continue  # far from the real axis: no crossing, no tangency
        t, tiny = mpf(float(z.real)), mpf(10) ** (-DPS + 6)
        converged = False
        for _ in range(4):  # Newton polish in mp on the exact quartic (from ~1e-15)
            f, df = mpmath.polyval(ascending, t, derivative=True, asc=True)
            if df == 0:
                break
            step = f / df
            t -= step
            if abs(step) <= tiny * (1 + abs(t)):
                converged = True
                break
        if not converged:
            tangent = True  # Newton did not settle: a (near) double root
            continue
        real.append(t + t0)
    return real, tangent


@functools.lru_cache(maxsize=2)
def _table(dtype_name: str) -> list[dict]:
    """Every case set, rounded to the dtype, with the oracle's verdict per segment
    (True blocked, False clear, None free)."""
    dt = np.dtype(dtype_name)
    u = float(np.finfo(dt).eps) / 2
    rng = np.random.default_rng(20261223)
    out = []
    for s in SCALES:
        for shape, p, q, centre, radius in (_plane_cases(s, rng) + _torus_cases(s, rng)
                                            + _torus_grazing_cases(s)
                                            + _torus_pieces_cases(s)
                                            + _torus_margin_cases(s)
                                            + _bounded_cases(s, rng)
                                            + _parallelogram_cases(s)
                                            + _parallelogram_cases(s, acute=True)
                                            + _solid_cases(s)
                                            + _half_cylinder_face_cases(s)
                                            + _along_normal_cases(s)
                                            + _offset_plane_cases(s)):
            shape = {k: (round_to(dt, v).tolist() if isinstance(v, list) else
                         float(round_to(dt, v)) if isinstance(v, float) else v)
                     for k, v in shape.items()}
            p, q = round_to(dt, p), round_to(dt, q)
            centre = round_to(dt, centre)
            radius = float(round_to(dt, radius))
            # P: the scene's largest coordinate or parameter
            size = max(float(np.max(np.abs(p))), float(np.max(np.abs(q))),
                       *(float(np.max(np.abs(v))) for v in shape.values()
                         if isinstance(v, list | float)))
            band = FREE_ULPS * u * size
            with mp.workdps(DPS):  # the shape's own part of the crossings, once per set
                frame = oracles.oracle(shape["shape"]).frame(shape)
            verdicts = [_exact(shape, p[i], q[i], band, size, frame) for i in range(len(p))]
            out.append({"shape": shape, "p": p, "q": q, "light": (centre, radius),
                        "scale": s, "verdict": verdicts})
    return out


def _exact(shape: dict, p, q, band: float, size: float, frame: tuple | None = None
           ) -> bool | None:
    """Whether the open segment p→q crosses the surface (mp), None where it is free
    (``frame``: the shape oracle's ``frame(shape)`` at :data:`DPS`, or None)."""
    with mp.workdps(DPS):
        o = vec(p)
        v = vsub(vec(q), o)
        length = vnorm(v)
        d = vunit(v)
        if shape["shape"] == "torus":
            ts, tangent = _torus_crossings(shape, o, d, band, size, frame)
            if tangent:
                return None
        else:
            ts = [t for t, _ in oracles.crossings(shape, o, d, frame)]
        ts = sorted(ts)
        band = mpf(band)  # (exact: the comparisons below are those with the float)
        if any(abs(t) <= band or abs(t - length) <= band for t in ts):
            return None
        if any(b - a <= band for a, b in zip(ts, ts[1:], strict=False)):
            return None
        return any(0 < t < length for t in ts)


@check("shadow_segments", "shadows", {"occluded"},
       "occluded(shapes, p, q, light): plane, torus, sphere and box segments toward a "
       "spherical light at scales 0.01, 1, 100, every cull and certificate branch, against "
       "the exact segment (mpmath; torus: numpy.roots polished in mp)")
def shadow_segments(s: Subject) -> Outcome:
    wrong, judged, first = 0, 0, None
    for b in _table(s.dtype.name):
        try:
            got = s.occluded([b["shape"]], b["p"], b["q"], b["light"])
        except SkipCheck:
            continue
        want = np.array([v is True for v in b["verdict"]])
        free = np.array([v is None for v in b["verdict"]])
        bad = np.flatnonzero((got != want) & ~free)
        judged += int((~free).sum())
        wrong += bad.size
        if bad.size and first is None:
            i = int(bad[0])
            first = {"shape": b["shape"], "scale": b["scale"], "p": b["p"][i].tolist(),
                     "q": b["q"][i].tolist(), "light": [b["light"][0].tolist(),
                                                        b["light"][1]],
                     "occluded": bool(got[i]), "exact": bool(want[i])}
    if not judged:
        raise SkipCheck("no segment judged")
    msg = (f"{wrong} of {judged} segments answered wrongly; first: {first['shape']['shape']} "
           f"at scale {first['scale']} says {'blocked' if first['occluded'] else 'clear'}, "
           f"the exact segment is {'blocked' if first['exact'] else 'clear'}"
           if wrong else f"{judged} segments, every answer exact")
    return Outcome(passed=wrong == 0, worst_error=float(wrong), bound=0.5,
                   counterexample=first, cases=judged, message=msg)
