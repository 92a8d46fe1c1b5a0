"""Multi-point sources: N points averaged converge on the light's area integral.

The chapter's sphere, tube and window lights are N point lights, each with the full colour
and its own attenuation, averaged (docs/chapter-formulas.md §10): at a floor point p with
normal z,

    E(p) = kd·P·C·(1/N) Σ_i A(|q_i − p|)·max(0, ẑ·(q_i − p)/|q_i − p|),

an estimate of the mean ``Ē(p)`` of the same integrand over the light's surface (uniform
in area: a sphere in (z, φ), Archimedes; a segment; a parallelogram). The points are the
renderer's (seeded), so the check predicts the mean, by Gauss–Legendre quadrature in
each stratum, and bounds the estimate's error statistically: 4 standard deviations of the
documented ``stratified`` estimator (one uniform point in each cell of the a × b grid of
the unit square, a·b = N, a the largest divisor ≤ √N; σ = √(Σ_cells Var_cell)/N, the
larger of the grid's two orientations), plus the pixel tolerance. A light's N, strategy,
colour, attenuation, size or place read wrong, points not area-uniform (the chapter's
θ-uniform sphere recipe, ``seed-naive``) or summed instead of averaged fail it.

Each light is shadowless and an opaque ball hangs between it and the floor: it casts no
shadow (its pixels, seen from above, are left out). A fourth scene has POV-Ray's area light
(strategy ``grid``, a tube of the default 16 × 1 grid) casting the ball's shadows: shading
and attenuation from its centre times the share of grid points each floor point sees, exact,
at the pixels whose 8×8 sub-samples, and their neighbours', all see the same points, within the
distance between the centre value and the box average (computed in closed form); the same
tube with ``grid = [2, 1]`` (its two ends, weighted ½ each) half-shadows the floor. The other
floors vary slowly over a pixel, so centre sampling and area averaging differ by far less
than their statistical bound.

Three more scenes hold a window, a sphere and a tube light of :data:`FIB_N` ``fibonacci``
points close above the floor (a tube takes the lattice's first coordinate only, so a
``samples`` read one too many leaves no shift that fits). The documented set is the
lattice ((i + ½)/n, frac(i/φ)) of the unit square under one seeded toroidal shift c
(docs/scene-format.md, "Multi-point sources"), mapped as ``random`` maps the square. The
image fixes c: the check fits it (a grid over the torus, then
:func:`scipy.optimize.least_squares`), and requires every pixel at the fitted shift within
the pixel tolerance plus the centre-to-box distance (8 × 8, 4 × 4 and 2 × 2 sub-samples,
extrapolated). A mirror image of the window's or sphere's lattice, which no shift gives,
fails it (a tube's mirror image is a shift of it).

A last scene holds twelve lights of one point each, every sampling strategy on every shape
it applies to (:data:`ONE_STRATEGIES`: ``samples = 1``, ``grid = [1, 1]``), each
:data:`ONE_SIZE` across: wherever its point lies, the floor sees a point light at its
centre within the largest change a point of its surface can make (the render protocol
asks for an image of every legal scene; a reader refusing one of these fails the check,
naming the scene: :func:`._imaging.render_all`).

Three scenes exercise the shadow culling of sampled lights (docs/render-checks.md, eleventh
round). A light of :data:`PANE_LIGHT` (17 points, :data:`ONE_SIZE` across, casting shadows)
shines past a clear coloured pane (filter ``S = kt·colour``, docs/chapter-formulas.md §2)
outside the camera's view: a floor point whose segment to the light's centre crosses the
pane is the point-light value times ``S``, every other one the point-light value, judged
where a pixel's sub-samples and its neighbours' all agree on the side; the same scene at
2 × 1 pixels has one pixel in the umbra and one far from the pane's cone, so one record
traces exactly one shadow ray, through the coloured filter. A camera inside an opaque ball
lit from outside sees black: every lit sample's shadow ray goes back through the ball.

A last scene holds four opaque flats outside the view (a disc facing down above the floor,
a disc and a rectangle facing ±y, a wall facing +x) and POV-Ray's grid tube of 4 points
(:data:`FLAT_LIGHT`) casting their shadows: centre shading times the share of grid points
whose segment crosses no flat (:func:`flat_blocked`, closed form), judged as the grid
scene is. A flat culled for a hit whose shadow segments can cross it (a light across its
plane, an origin under or behind it: docs/architecture.md, "Flat shapes behind their
plane") loses its shadow there.
Skips where the adapter declares ``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from .. import render_scenes, scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from . import _closed_form as cf
from ._imaging import REL_TOL, View, pixel_tolerance, render_all, save_failure
from ._subpixel import K_SIGMA
from .render_highlight import require_chapter_shading

W, H = 48, 36
VIEW = View((0.0, 0.0, 6.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0)
KD, P = 0.9, (0.9, 0.8, 0.7)
FLOOR = scenes.material(list(P), kd=KD)
BALL_CENTER, BALL_RADIUS = (-1.2, 1.0, 0.5), 0.3
#: Gauss–Legendre nodes per axis in each stratum.
G = 2

LIGHTS = {
    "sphere": {"type": "sphere", "center": [0.3, 0.2, 1.0], "radius": 0.5, "samples": 256,
               "color": [1.0, 0.9, 0.6], "attenuation": [0.5, 0.0, 0.5], "shadows": False},
    "tube": {"type": "tube", "start": [-1.0, -0.5, 0.8], "end": [1.0, 0.5, 1.1],
             "samples": 64, "color": [0.6, 0.9, 1.0], "attenuation": [0.5, 0.4, 0.0],
             "shadows": False},
    "window": {"type": "window", "center": [0.0, 0.0, 1.2], "axis1": [1.5, 0.0, 0.0],
               "axis2": [0.0, 1.0, 0.3], "samples": 256, "shadows": False},  # white: default
}

#: POV-Ray's area light (strategy ``grid``) as a tube casting shadows of the ball, its
#: ``grid`` left out so the documented default (16 × 1) applies: shaded from its centre,
#: times the grid's weighted visibility (uniform weights for a power of two,
#: docs/scene-format.md ``[[lights]]``), points spanning the full segment.
GRID_LIGHT = {"type": "tube", "start": [-4.5, 0.7, 1.0], "end": [1.5, 1.3, 1.0],
              "strategy": "grid", "color": [1.0, 1.0, 1.0]}
#: The same tube with ``grid = [2, 1]``: its two ends, weighted ½ each (a power of two),
#: the ball's shadow from the start in view and from the end beyond it, so half the light
#: is seen there (function-level mutant 761 weights a two-point axis 1, 0).
GRID_TWO_LIGHT = {**GRID_LIGHT, "grid": [2, 1]}
#: Sub-samples per pixel axis that must agree on each grid point's visibility.
EDGE_SUB = 8
#: Grid points whose shadow rays :func:`grid_visibility` traces at once (its memory: 4
#: of EDGE_SUB² × W × H rays of 3 doubles are 10.6 MB an array).
GRID_BATCH = 4


#: Fibonacci lights of few points close above the floor, shadowless, A = 1/(0.2 + d²).
FIB_N = 5
FIB_LIGHTS = {
    "window": {"type": "window", "center": [0.3, -0.2, 0.6], "axis1": [2.6, 0.0, 0.0],
               "axis2": [0.0, 1.9, 0.3], "samples": FIB_N, "strategy": "fibonacci",
               "seed": 7, "attenuation": [0.2, 0.0, 1.0], "shadows": False},
    "sphere": {"type": "sphere", "center": [-0.2, 0.3, 1.1], "radius": 0.8,
               "samples": FIB_N, "strategy": "fibonacci", "seed": 7,
               "attenuation": [0.2, 0.0, 1.0], "color": [0.8, 1.0, 0.9], "shadows": False},
    # a tube takes the lattice's first coordinate only: N points 1/N apart, one shift
    "tube": {"type": "tube", "start": [-2.0, -0.6, 0.5], "end": [2.0, 0.9, 0.7],
             "samples": FIB_N, "strategy": "fibonacci", "seed": 7,
             "attenuation": [0.2, 0.0, 1.0], "color": [1.0, 0.85, 0.7], "shadows": False},
}
GOLDEN = (1.0 + 5.0 ** 0.5) / 2.0

#: Every sampling strategy on every shape it applies to, at the lower end of the light's
#: range: ``samples = 1`` (``grid = [1, 1]`` for POV-Ray's grid), ``seed-naive`` on the
#: sphere only (docs/scene-format.md ``[[lights]]``, docs/hostile-input.md). Each light is
#: :data:`ONE_SIZE` across, so wherever its one point lies the floor sees a point light
#: at its centre within :func:`one_point_spread`; the render protocol asks for an image
#: of every legal scene (held-out mutants 514, 521).
ONE_SIZE = 1e-4
ONE_STRATEGIES = {"sphere": ("random", "stratified", "fibonacci", "seed-naive"),
                  "tube": ("random", "stratified", "fibonacci", "grid"),
                  "window": ("random", "stratified", "fibonacci", "grid")}
#: Surface points per axis of (u, v) over which a light's one point is bounded, and the
#: margin on their largest change: the change is linear in the point to ~ONE_SIZE/d, and
#: the midpoint nodes reach (ONE_NODES − 1)/ONE_NODES of a window's or tube's extreme
#: (cos 17° of a sphere's), so 1/0.91 would do.
ONE_NODES, ONE_MARGIN = 12, 1.25


#: The culling scenes' light: a sampled sphere light of 17 points (records of 16 and 1,
#: lights/base.py), ONE_SIZE across, low beside the view, casting shadows; a constant
#: attenuation only, A = 1/2 (docs/chapter-formulas.md §6; held-out mutant 618 reads 1/c as c).
PANE_LIGHT = {"type": "sphere", "center": [6.0, 0.0, 1.5], "radius": ONE_SIZE / 2,
              "samples": 17, "strategy": "stratified", "seed": 5, "color": [0.5, 0.5, 0.5],
              "attenuation": [2.0, 0.0, 0.0], "shadows": True}
#: A clear coloured pane {z = z_p, x0 ≤ x ≤ x1, y0 ≤ y ≤ y1}, outside the camera's view,
#: between the light and the floor: its shadow filter S = kt·colour (docs/chapter-formulas.md
#: §2; a flat pane is crossed once, so once per object and once per crossing agree).
PANE_Z, PANE_X, PANE_Y = 1.0, (4.0, 5.0), (-0.5, 0.5)
PANE_KT, PANE_COLOR = 0.8, (1.0, 0.5, 0.25)
#: The pane scene at 2 × 1 pixels: pixel centres on the floor at x = 1.5 (the umbra) and
#: 5.5 (far from the pane's cone: no shadow ray needed), so the light's last record (its
#: 17th point) traces one shadow ray, through the coloured filter (held-out mutant 296).
#: The camera is below the pane (z = 0.9) looking down, so no ray of any pixel meets it.
PANE_TWO = (View((3.5, 0.0, 0.9), (3.5, 0.0, 0.0), (0.0, 1.0, 0.0),
                 2.0 * math.degrees(math.atan(2.0 / 0.45))), 2, 1)
#: Sub-samples per pixel axis of :func:`pane_judged` for the 2 × 1 scene (pixels 4 wide on
#: the floor: 64 per axis are 0.06 apart, and the pane's shadow, a quadrilateral over a
#: unit wide, cannot pass between them), in place of its neighbours' agreement (each
#: pixel's one neighbour is the other).
PANE_TWO_SUB = 64
#: A camera at the centre of an opaque ball (matte: kd = 0.9, no ambient) lit by a
#: 4-point sampled light (held-out mutant 216: the inner side of a hit read as the outer)
#: and POV-Ray's grid window of the default 8 × 8 points, more than one record's worth
#: (held-out mutant 637: the no-ray fast path's test on a grid's lazily built targets),
#: both ONE_SIZE across, outside it. (Their fields written out, ``shadows`` too: the
#: defaults are render_light_defaults' to judge.)
INSIDE = (View((0.0, 0.0, 2.0), (0.0, 0.3, 0.0), (0.0, 1.0, 0.0), 120.0), 12, 9)
INSIDE_BALL = ((0.0, 0.0, 2.0), 1.0)
INSIDE_LIGHTS = ({"type": "sphere", "center": [3.0, 0.5, 4.0], "radius": ONE_SIZE / 2,
                  "samples": 4, "strategy": "stratified", "seed": 5, "shadows": True},
                 {**scenes.window_grid_light([-2.0, 1.0, 3.5], [ONE_SIZE, 0.0, 0.0],
                                             [0.0, ONE_SIZE, 0.0], None, [0.8, 0.8, 0.8]),
                  "shadows": True})


#: Flat occluders behind and beside their plane (Shape.separated, docs/architecture.md
#: "Flat shapes behind their plane"): POV-Ray's grid tube of 4 points (a power of two:
#: uniform weights; few points, so the shadows' edges lie far apart and most pixels are
#: judged), long along y, beside the view, casting shadows of four opaque flats outside
#: the camera's view onto the floor. Its bounding sphere lies wholly above the floor
#: (every floor hit leaves on the light's side) and, seen from a floor point, wholly
#: beyond the planes parallel to the horizontal disc (normal −z) and to the x-facing
#: rectangle, but across the planes parallel to the y-facing disc and rectangle
#: (y = ±0.3) wherever |y| < 3: a certificate that culls a flat there, or culls the disc
#: or the wall for a point under or behind it, loses that flat's shadow (function-level
#: mutants 1988–2011).
FLAT = (View((-2.5, 0.0, 6.0), (-2.5, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0), 48, 36)
FLAT_LIGHT = {"type": "tube", "start": [6.0, -3.0, 3.5], "end": [6.0, 3.0, 3.5],
              "strategy": "grid", "grid": [4, 1], "color": [1.0, 1.0, 1.0]}
#: Discs (centre, normal, radius): one facing down above the floor, one facing +y.
FLAT_DISKS = (((1.4, 1.2, 0.9), (0.0, 0.0, -1.0), 0.5),
              ((2.0, 0.3, 1.5), (0.0, 1.0, 0.0), 0.6))
#: Rectangles (corner, edge1, edge2; normal edge1 × edge2): one facing +y, one facing +x
#: (a wall at x = 1, between the light and floor points at x < −1).
FLAT_RECTANGLES = (((3.0, -0.3, 1.6), (0.0, 0.0, 0.9), (0.8, 0.0, 0.0)),
                   ((1.0, -0.4, 0.5), (0.0, 0.8, 0.0), (0.0, 0.0, 0.8)))


@functools.cache
def floor_points(view: View, width: int, height: int) -> np.ndarray:
    """``view.floor_points(width, height)`` (H, W, 3), computed once per view and size and
    read-only: the check asks for the same sub-sample grids many times (every
    :func:`box_allowance`, :func:`grid_prediction`, :func:`pane_judged`)."""
    out = view.floor_points(width, height)
    out.flags.writeable = False
    return out


def inside_judged() -> np.ndarray:
    """Pixels (H, W) of the inside scene whose hit on the ball (the camera at its centre:
    centre + R·d) has every light wholly on one side of its tangent plane (farther than
    ONE_SIZE from it): there every lit sample's shadow ray goes back through the ball
    (black), and every other sample is unlit."""
    view, w, h = INSIDE
    d = view.rays(w, h)
    p = np.asarray(INSIDE_BALL[0]) + INSIDE_BALL[1] * d
    far = np.ones((h, w), dtype=bool)
    for t in INSIDE_LIGHTS:
        far &= np.abs(np.sum(d * (np.asarray(t["center"]) - p), axis=-1)) > ONE_SIZE
    return far


def pane_crossing(q: np.ndarray) -> np.ndarray:
    """Signed distance (…,) of the point where the segment from floor points ``q`` (…, 3)
    to the pane light's centre meets the pane's plane from the pane's border: > 0 inside
    the pane (the segment crosses it), < 0 outside."""
    c = np.asarray(PANE_LIGHT["center"], dtype=np.float64)
    t = (PANE_Z - q[..., 2]) / (c[2] - q[..., 2])
    x = q[..., 0] + t * (c[0] - q[..., 0])
    y = q[..., 1] + t * (c[1] - q[..., 1])
    return np.minimum.reduce([x - PANE_X[0], PANE_X[1] - x, y - PANE_Y[0], PANE_Y[1] - y])


def pane_floor(q: np.ndarray) -> np.ndarray:
    """Floor values (M, 3) at points ``q`` (M, 3) of the pane scene: the light as a point at
    its centre (docs/chapter-formulas.md §10, N = 1), times S = kt·colour where the
    segment crosses the pane (§2)."""
    s = np.where((pane_crossing(q) > 0.0)[:, None], PANE_KT * np.asarray(PANE_COLOR), 1.0)
    return one_point_floor([PANE_LIGHT], q) * s


def pane_scene(view: View, width: int, height: int) -> dict:
    """The floor, the pane (outside the view) and :data:`PANE_LIGHT`."""
    x0, x1 = PANE_X
    y0, y1 = PANE_Y
    pane = scenes.rectangle([x0, y0, PANE_Z], [x1 - x0, 0.0, 0.0], [0.0, y1 - y0, 0.0], "pane")
    return render_scenes.lit_plane_scene(
        view.table(), width, height, FLOOR, [PANE_LIGHT],
        extra_materials={"pane": scenes.material(list(PANE_COLOR), kt=PANE_KT)},
        extra_objects=[pane])


def pane_judged(view: View, width: int, height: int, k: int = EDGE_SUB,
                neighbours: bool = True) -> np.ndarray:
    """Pixels (H, W) whose k × k sub-samples (and, with ``neighbours``, their neighbours')
    are all on the side of the pane's shadow the centre is, and whose centre's segment
    passes the pane's border farther than the light's size (its points may lie anywhere
    on it)."""
    inside = pane_crossing(floor_points(view, width, height))
    sub = pane_crossing(floor_points(view, width * k, height * k)) > 0.0
    same = np.all(sub.reshape(height, k, width, k) == (inside > 0.0)[:, None, :, None],
                  axis=(1, 3))
    for axis in (0, 1) if neighbours else ():
        same &= np.roll(same, 1, axis) & np.roll(same, -1, axis)
    return same & (np.abs(inside) > ONE_SIZE)


def one_point_lights() -> list[dict]:
    """The :data:`ONE_STRATEGIES` lights, spread over the floor, shadowless, dim (their sum
    stays below 1), A = 1/(0.3 + 0.7 d²)."""
    out = []
    for k, (kind, strategy) in enumerate((kind, st) for kind, sts in ONE_STRATEGIES.items()
                                         for st in sts):
        c = [-2.25 + 1.5 * (k % 4), -1.5 + 1.5 * (k // 4), 1.0 + 0.05 * k]
        t: dict = {"type": kind, "strategy": strategy, "seed": 3 + k,
                   "color": [0.07, 0.06 + 0.002 * k, 0.05], "attenuation": [0.3, 0.0, 0.7],
                   "shadows": False}
        t.update({"grid": [1, 1]} if strategy == "grid" else {"samples": 1})
        if kind == "sphere":
            t.update(center=c, radius=ONE_SIZE / 2)
        elif kind == "tube":
            t.update(start=[c[0] - ONE_SIZE / 2, c[1], c[2]],
                     end=[c[0] + ONE_SIZE / 2, c[1], c[2]])
        else:
            t.update(center=c, axis1=[ONE_SIZE, 0.0, 0.0], axis2=[0.0, ONE_SIZE, 0.0])
        out.append(t)
    return out


def _centre(light: dict) -> np.ndarray:
    if light["type"] == "tube":
        return 0.5 * (np.asarray(light["start"]) + np.asarray(light["end"]))
    return np.asarray(light["center"], dtype=np.float64)


def one_point_floor(lights: list[dict], p: np.ndarray) -> np.ndarray:
    """Floor values (M, 3) at points ``p`` (M, 3) with each light a point at its centre
    (docs/chapter-formulas.md §10 with N = 1)."""
    return sum(light_scale(t) * fibonacci_floor(t, _centre(t)[None, None], p)[0][:, None]
               for t in lights)


def one_point_spread(lights: list[dict], p: np.ndarray) -> np.ndarray:
    """The largest change (M, 3) of :func:`one_point_floor` at ``p`` that the lights' one
    points can make anywhere on their surfaces: over :data:`ONE_NODES`² surface points
    each, × :data:`ONE_MARGIN`."""
    g = (np.arange(ONE_NODES) + 0.5) / ONE_NODES
    uu, vv = np.meshgrid(g, g, indexing="ij")
    out = np.zeros((len(p), 3))
    for t in lights:
        at_c = fibonacci_floor(t, _centre(t)[None, None], p)[0]
        at_q = fibonacci_floor(t, surface_point(t, uu.ravel(), vv.ravel())[:, None], p)
        out += ONE_MARGIN * light_scale(t) * np.abs(at_q - at_c[None]).max(axis=0)[:, None]
    return out


#: Shifts per torus axis of the fit's first, grid stage, and its pixel stride.
FIB_GRID, FIB_EVERY = 40, 17


def light_scenes(s: Subject) -> dict[str, dict]:
    """One scene per light: the floor, the ball, the light; and the Fibonacci lights over
    the bare floor."""
    ball = scenes.shape("sphere", list(BALL_CENTER), BALL_RADIUS, mat="floor")
    out = {f"area_{k}": render_scenes.lit_plane_scene(VIEW.table(), W, H, FLOOR, [light],
                                                      extra_objects=[ball])
           for k, light in {**LIGHTS, "grid": GRID_LIGHT, "grid_two": GRID_TWO_LIGHT}.items()}
    out.update({f"area_fib_{k}": render_scenes.lit_plane_scene(VIEW.table(), W, H, FLOOR,
                                                               [light])
                for k, light in FIB_LIGHTS.items()})
    out["area_one"] = render_scenes.lit_plane_scene(VIEW.table(), W, H, FLOOR,
                                                    one_point_lights())
    out["area_pane"] = pane_scene(VIEW, W, H)
    out["area_pane_two"] = pane_scene(*PANE_TWO)
    out["area_flat"] = flat_scene()
    view, w, h = INSIDE
    out["area_inside"] = render_scenes.lit_plane_scene(
        view.table(), w, h, FLOOR, list(INSIDE_LIGHTS),
        extra_objects=[scenes.shape("sphere", list(INSIDE_BALL[0]), INSIDE_BALL[1], mat="floor")])
    return out


def fibonacci_points(light: dict, shift: np.ndarray) -> np.ndarray:
    """Light points (S, N, 3) of the Fibonacci lattice under shifts (S, 2): the square's
    ((i + ½)/n, frac(i/φ)) + c mod 1, mapped by :func:`surface_point` as
    docs/scene-format.md "Multi-point sources" maps it."""
    n = int(light["samples"])
    i = np.arange(n)
    base = np.stack(((i + 0.5) / n, i / GOLDEN), axis=1)
    uv = np.mod(base[None] + np.asarray(shift)[:, None, :], 1.0)
    return surface_point(light, uv[..., 0], uv[..., 1])


def light_scale(light: dict) -> np.ndarray:
    """kd·P·light colour (3,): the factor from a floor's mean over the light's points to
    pixel values (L = (1/N) Σ L_i, each point a point light, docs/chapter-formulas.md §10)."""
    return KD * np.asarray(P) * np.asarray(light.get("color", [1.0, 1.0, 1.0]))


def _distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean distances (A, B) between points ``a`` (A, 3) and ``b`` (B, 3):
    :func:`scipy.spatial.distance.cdist`, imported here (scipy.optimize, which the fit
    imports, loads it too; module import stays free of scipy), its inner loop over the
    longer set (the distance is symmetric, bit for bit)."""
    from scipy.spatial.distance import cdist

    return cdist(b, a).T if len(a) > len(b) else cdist(a, b)


def fibonacci_floor(light: dict, pts: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(1/N) Σ_i A(|q_i − p|) max(0, ẑ·(q_i − p)/|q_i − p|) (S, M) for light points
    ``pts`` (S, N, 3) and floor points ``p`` (M, 3), docs/chapter-formulas.md §10."""
    # the distances (S, N, M) as one cdist over the S·N points, not norm over an
    # (S, M, N, 3) broadcast (numpy's reduce over a length-3 axis is slow): the same
    # sqrt(Σ_k (q_k − p_k)²), bit for bit, as is the mean over N = 1 or FIB_N points
    s, n = pts.shape[:2]
    d = _distances(pts.reshape(s * n, 3), p).reshape(s, n, len(p))
    vz = pts[:, :, 2, None] - p[None, None, :, 2]
    c0, c1, c2 = light["attenuation"]
    a = 1.0 / (c0 + c1 * d + c2 * d * d)  # docs/chapter-formulas.md §6
    return (a * np.maximum(0.0, vz / d)).mean(axis=1)


def fibonacci_fit(light: dict, img: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The shift c that best explains the floor image ``img`` (H, W, 3) and the
    prediction there (H, W, 3): a :data:`FIB_GRID`² grid over the torus (every
    :data:`FIB_EVERY`-th pixel), then least squares over every pixel from the best grid
    point, of each pixel's distance from its centre-to-box interval."""
    scale = light_scale(light)
    p = floor_points(VIEW, W, H).reshape(-1, 3)
    target = img.reshape(-1, 3) / scale

    def cost(c: np.ndarray, every: int = 1) -> np.ndarray:
        pred = fibonacci_floor(light, fibonacci_points(light, c), p[::every])
        return np.sum((target[None, ::every] - pred[..., None]) ** 2, axis=(1, 2))

    g = (np.arange(FIB_GRID) + 0.5) / FIB_GRID
    grid = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    start = grid[int(np.argmin(cost(grid, FIB_EVERY)))]
    # the estimator rule in the fit too: a pixel anywhere between its centre value C and
    # the extrapolated 2 × 2 box average C + E₂ costs nothing, so a centre sampler and a
    # box-averaging renderer fit the same shift (half the pixel tolerance: the fit stays
    # inside the judged bound)
    sub = floor_points(VIEW, W * 2, H * 2).reshape(H, 2, W, 2, 3).transpose(0, 2, 1, 3, 4)
    sub = sub.reshape(-1, 3)
    tol = 0.5 * REL_TOL * np.maximum(np.abs(target), 1e-3)

    both = np.concatenate([p, sub])  # the centres and their 2 × 2 sub-samples, one call

    def residual(c: np.ndarray) -> np.ndarray:
        at = fibonacci_floor(light, fibonacci_points(light, c[None]), both)[0]
        centre = at[:len(p), None]
        e2 = 4.0 / 3.0 * (at[len(p):].reshape(-1, 4).mean(axis=1)[:, None] - centre)
        mid, half = centre + 0.5 * e2, 0.5 * np.abs(e2) + tol
        return np.maximum(np.abs(target - mid) - half, 0.0).ravel()

    # imported here: scipy.optimize costs ~1 CPU-s to import, and every process that
    # discovers the checks imports this module (render_lobe does the same)
    from scipy.optimize import least_squares

    c = np.mod(least_squares(residual, start, xtol=1e-12).x, 1.0)
    pred = fibonacci_floor(light, fibonacci_points(light, c[None]), p)[0]
    return c, scale * pred.reshape(H, W)[..., None]


def box_allowance(floor: Callable[[np.ndarray], np.ndarray], pred: np.ndarray,
                  view: View = VIEW) -> np.ndarray:
    """The centre values' ``pred`` (H, W, 3) distance from the box average of ``floor``
    (floor points (M, 3) → values (M, 3)) over ``view``'s pixels, extrapolated to a
    continuous box from the EDGE_SUB × EDGE_SUB, 4 × 4 and 2 × 2 midpoints (the largest),
    +1 %."""
    out = np.zeros_like(pred)
    h, w = pred.shape[:2]
    for k in (EDGE_SUB, 4, 2):
        sub = floor(floor_points(view, w * k, h * k).reshape(-1, 3))
        box = sub.reshape(h, k, w, k, -1).mean(axis=(1, 3))
        out = np.maximum(out, np.abs(box - pred) / (1.0 - 1.0 / k**2))
    return 1.01 * out


def fibonacci_allowance(light: dict, c: np.ndarray, pred: np.ndarray) -> np.ndarray:
    """:func:`box_allowance` of the Fibonacci light at shift ``c`` (the fit's interval
    uses the 2 × 2)."""
    scale = light_scale(light)
    pts = fibonacci_points(light, c[None])
    return box_allowance(lambda q: fibonacci_floor(light, pts, q)[0][:, None] * scale, pred)


def grid_visibility(light: dict, p: np.ndarray) -> np.ndarray:
    """Weighted visibility (…,) of the grid's points from floor points ``p`` (…, 3): the
    share of uniform-weight points whose segment misses the ball."""
    a, b = np.asarray(light["start"]), np.asarray(light["end"])
    n = int(light.get("grid", scenes.GRID_DEFAULTS["tube"])[0])
    q = np.stack([a + (k / (n - 1)) * (b - a) for k in range(n)])
    vis = np.zeros(p.shape[:-1])
    # GRID_BATCH points at a time: sphere_distance's p − centre and |p − centre|² are the
    # same for every point, taken once per batch (elementwise: the same values as one by one)
    for k0 in range(0, n, GRID_BATCH):
        qk = q[k0:k0 + GRID_BATCH].reshape(-1, *(1,) * (p.ndim - 1), 3)
        v = qk - p
        dist = _distances(qk.reshape(-1, 3), p.reshape(-1, 3)).reshape(v.shape[:-1])
        t = cf.sphere_distance(p, v / dist[..., None], BALL_CENTER, BALL_RADIUS)
        for blocked in np.isfinite(t) & (t < dist):
            vis += np.where(blocked, 0.0, 1.0 / n)
    return vis


def _grid_image(light: dict, p: np.ndarray,
                visibility: Callable[[dict, np.ndarray], np.ndarray] = grid_visibility
                ) -> tuple[np.ndarray, np.ndarray]:
    """Floor values (…, 3) of the grid light at points ``p`` (…, 3), and the visibility."""
    c = 0.5 * (np.asarray(light["start"]) + np.asarray(light["end"]))
    v = c - p
    d = _distances(p.reshape(-1, 3), c[None]).reshape(p.shape[:-1])  # = norm(v, axis=-1)
    # shading and attenuation from the centre, POV-Ray's area_light (docs/scene-format.md)
    shade = KD * np.asarray(P) * np.asarray(light["color"]) * (v[..., 2] / d)[..., None]
    vis = visibility(light, p)
    return shade * vis[..., None], vis


def grid_prediction(light: dict, view: View = VIEW, width: int = W, height: int = H,
                    visibility: Callable[[dict, np.ndarray], np.ndarray] = grid_visibility
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The grid light's floor image at pixel centres (H, W, 3), the allowance for area
    sampling (the centre value's distance from the EDGE_SUB × EDGE_SUB box average,
    extrapolated to a continuous box, +1 %), the pixels (H, W) whose sub-samples all see
    the same grid points (point and area sampling agree there but for the shading's
    curvature), and the visibility (H, W); the occluders are ``visibility``'s."""
    H, W = height, width  # noqa: N806 - the module's names for the image's size
    pred, vis = _grid_image(light, floor_points(view, W, H), visibility)
    sub, sub_vis = _grid_image(light, floor_points(view, W * EDGE_SUB, H * EDGE_SUB),
                               visibility)
    box = sub.reshape(H, EDGE_SUB, W, EDGE_SUB, 3).mean(axis=(1, 3))
    same = np.all(sub_vis.reshape(H, EDGE_SUB, W, EDGE_SUB) == vis[:, None, :, None],
                  axis=(1, 3))
    for axis in (0, 1):  # and the neighbours' (an edge thinner than a sub-sample)
        same &= np.roll(same, 1, axis) & np.roll(same, -1, axis)
    allowance = 1.01 * np.abs(box - pred) / (1.0 - 1.0 / EDGE_SUB**2)
    return pred, allowance, same, vis


def grid_part(s: Subject, img: np.ndarray, key: str, what: str, pred: np.ndarray,
              allowance: np.ndarray, keep: np.ndarray) -> Outcome:
    """A grid-light scene's part: |pixel − centre shading × grid visibility| at the ``keep``
    pixels, within the pixel tolerance plus the area-sampling ``allowance``
    (:func:`grid_prediction`); the image saved as ``render_area_light_{key}`` on failure."""
    part = worst_case(np.abs(img - pred)[keep].ravel(),
                      (pixel_tolerance(s, pred) + allowance)[keep].ravel(),
                      {"value": img[keep].ravel(), "predicted": pred[keep].ravel()},
                      f"|pixel − centre shading × grid visibility| ({what})")
    if not part.passed:
        part.message += "; " + save_failure(s, f"render_area_light_{key}", img)
    return part


def flat_blocked(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether the segments (…,) from ``a`` to ``b`` (…, 3) cross one of the flat scene's
    discs or rectangles: the ends strictly on opposite sides of its plane, the crossing
    point within the disc's radius or the rectangle's (u, v) ∈ [0, 1]²."""
    out = np.zeros(np.broadcast_shapes(a.shape, b.shape)[:-1], dtype=bool)
    flats = [("disk", np.asarray(c), np.asarray(n), r) for c, n, r in FLAT_DISKS]
    flats += [("rectangle", np.asarray(c), np.asarray(e1), np.asarray(e2))
              for c, e1, e2 in FLAT_RECTANGLES]
    for kind, c, x, y in flats:
        n = x if kind == "disk" else np.cross(x, y)
        n = n / np.linalg.norm(n)
        sa, sb = (a - c) @ n, (b - c) @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            s = sa / (sa - sb)
        q = a + s[..., None] * (b - a) - c
        if kind == "disk":
            inside = np.sum(q * q, axis=-1) <= y * y
        else:
            area = np.linalg.norm(np.cross(x, y))
            u, v = q @ (np.cross(y, n) / area), q @ (np.cross(n, x) / area)
            inside = (u >= 0.0) & (u <= 1.0) & (v >= 0.0) & (v <= 1.0)
        out |= (sa * sb < 0.0) & inside
    return out


def flat_visibility(light: dict, p: np.ndarray) -> np.ndarray:
    """Weighted visibility (…,) of the flat scene's grid tube from floor points ``p``
    (…, 3): the share of its uniform-weight points whose segment crosses no flat."""
    a, b = np.asarray(light["start"]), np.asarray(light["end"])
    n = int(light.get("grid", scenes.GRID_DEFAULTS["tube"])[0])
    vis = np.zeros(p.shape[:-1])
    for k in range(n):
        vis += np.where(flat_blocked(p, a + (k / (n - 1)) * (b - a)), 0.0, 1.0 / n)
    return vis


def flat_scene() -> dict:
    """The floor, the four flats (outside the view) and :data:`FLAT_LIGHT`."""
    view, w, h = FLAT
    flats = [scenes.shape("disk", list(c), list(n), r, mat="floor") for c, n, r in FLAT_DISKS]
    flats += [scenes.rectangle(list(c), list(e1), list(e2), "floor")
              for c, e1, e2 in FLAT_RECTANGLES]
    return render_scenes.lit_plane_scene(view.table(), w, h, FLOOR, [FLAT_LIGHT],
                                         extra_objects=flats)


def flat_judged(same: np.ndarray) -> np.ndarray:
    """Pixels (H, W) of the flat scene judged: ``same`` (their sub-samples' and
    neighbours' visibility agree), and their camera ray, and every neighbour's, meets the
    floor before any flat (the flats are outside the view: all of them, in fact)."""
    view, w, h = FLAT
    q = floor_points(view, w, h)
    seen = ~flat_blocked(np.broadcast_to(np.asarray(view.position, dtype=np.float64), q.shape), q)
    for axis in (0, 1):
        seen &= np.roll(seen, 1, axis) & np.roll(seen, -1, axis)
    return same & seen


def _cell_nodes(cells: int, g: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes (cells, g) in each of ``cells`` equal parts of [0, 1] and
    their weights, summing to 1 within each part."""
    x, w = np.polynomial.legendre.leggauss(g)
    lo = np.arange(cells)[:, None] / cells
    return lo + (0.5 * x + 0.5)[None, :] / cells, np.broadcast_to(0.5 * w, (cells, g))


def surface_point(light: dict, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The light point (…, 3) of unit-square coordinates (u, v), area-uniform
    (docs/scene-format.md ``[[lights]]``: sphere z = R(1 − 2u), φ = 2πv; tube
    ``start + u·(end − start)``; window ``center + (u − ½)·axis1 + (v − ½)·axis2``)."""
    if light["type"] == "sphere":
        c, r = np.asarray(light["center"]), float(light["radius"])
        z = 1.0 - 2.0 * u
        s = np.sqrt(np.maximum(0.0, (1.0 - z) * (1.0 + z)))
        phi = 2.0 * np.pi * v
        return c + r * np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=-1)
    if light["type"] == "tube":
        a, b = np.asarray(light["start"]), np.asarray(light["end"])
        return a + u[..., None] * (b - a)
    c = np.asarray(light["center"])
    a1, a2 = np.asarray(light["axis1"]), np.asarray(light["axis2"])
    return c + (u - 0.5)[..., None] * a1 + (v - 0.5)[..., None] * a2


def grid_shape(n: int) -> tuple[int, int]:
    """The stratified grid ``a × b = n``, ``a`` the largest divisor of n not above √n
    (docs/scene-format.md, strategy ``stratified``)."""
    a = int(n ** 0.5)
    while n % a:
        a -= 1
    return a, n // a


def mean_and_error(light: dict, p: np.ndarray, rows: int, cols: int, g: int = G
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Area mean of ``A(d)·cos θ`` over the light at floor points ``p`` (M, 3), and the
    standard deviation of its stratified estimate with one uniform point in each cell of
    a ``rows × cols`` grid of (u, v): ``√(Σ_cells Var_cell)/N`` (docs/chapter-formulas.md
    §6, §10)."""
    (u, wu), (v, wv) = _cell_nodes(rows, g), _cell_nodes(cols, g)
    uu = np.broadcast_to(u[:, None, :, None], (rows, cols, g, g))
    vv = np.broadcast_to(v[None, :, None, :], (rows, cols, g, g))
    w = (wu[:, None, :, None] * wv[None, :, None, :]).reshape(rows * cols, g * g)
    q = surface_point(light, uu, vv).reshape(rows * cols, g * g, 3)
    c0, c1, c2 = light.get("attenuation", [1.0, 0.0, 0.0])
    n = rows * cols
    mean, err = np.empty(len(p)), np.empty(len(p))
    for a in range(0, len(p), 64):
        pa = p[a:a + 64]
        # |q − p| (chunk, cells, nodes) by cdist, bit for bit norm(q − p) (fibonacci_floor)
        d = _distances(pa, q.reshape(-1, 3)).reshape(len(pa), n, g * g)
        vz = q[None, :, :, 2] - pa[:, None, None, 2]
        f = np.maximum(vz / d, 0.0) / (c0 + c1 * d + c2 * d * d)
        m_cell = np.sum(f * w, axis=-1)
        var_cell = np.maximum(np.sum(f * f * w, axis=-1) - m_cell**2, 0.0)
        mean[a:a + 64] = m_cell.mean(axis=-1)
        err[a:a + 64] = np.sqrt(var_cell.sum(axis=-1)) / n
    return mean, err


def floor_mask() -> np.ndarray:
    """Floor pixels (H, W) whose ray, and every neighbour's, misses the ball."""
    d = VIEW.rays(W, H)
    o = np.broadcast_to(np.asarray(VIEW.position), d.shape)
    ball = np.isfinite(cf.sphere_distance(o, d, BALL_CENTER, BALL_RADIUS))
    near = ball.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            near |= np.roll(np.roll(ball, dr, 0), dc, 1)
    return ~near


@check("render_area_light", ("render", "shading"), {"render"},
       "sphere, tube and window lights of N points render the light's area mean of "
       "A(d)·cos θ on a floor, within 4σ/√N of the closed-form quadrature")
def render_area_light(s: Subject) -> Outcome:
    require_chapter_shading(s)
    imgs = render_all(s, light_scenes(s))
    use = floor_mask()
    p = floor_points(VIEW, W, H)[use]
    parts, notes = [], []
    for kind, light in LIGHTS.items():
        img = imgs[f"area_{kind}"][use]
        a, b = grid_shape(light["samples"])
        # either orientation of the a × b grid: the larger error (a tube uses u only)
        shapes = [(a, b), (b, a)] if a != b else [(a, b)]
        runs = [mean_and_error(light, p, r, c) for r, c in shapes]
        mean, spread = runs[0][0], np.max([e for _, e in runs], axis=0)
        # L = (1/N) Σ L_i, each point a point light, docs/chapter-formulas.md §10
        scale = light_scale(light)
        pred = scale * mean[:, None]
        bound = (K_SIGMA * scale * spread[:, None]
                 + pixel_tolerance(s, pred))
        err = np.abs(img - pred)
        part = worst_case(err.ravel(), bound.ravel(),
                          {"value": img.ravel(), "predicted": pred.ravel(),
                           "channel": np.tile(np.arange(3), len(img))},
                          f"|pixel − area mean| ({kind} light, N = {light['samples']})")
        if not part.passed:
            part.message += "; " + save_failure(s, f"render_area_light_{kind}",
                                                imgs[f"area_{kind}"])
        parts.append(part)
        rel = float(np.median(np.abs(img - pred).max(axis=1) / pred.max(axis=1)))
        notes.append(f"{kind}: median relative error {rel:.2g}, median bound "
                     f"{float(np.median(bound.max(axis=1) / pred.max(axis=1))):.2g}")
    for key, light, what in (("grid", GRID_LIGHT, "16-point default-grid tube"),
                             ("grid_two", GRID_TWO_LIGHT, "2-point grid tube")):
        pred, allowance, same, vis = grid_prediction(light)
        keep = use & same
        parts.append(grid_part(s, imgs[f"area_{key}"], key, what, pred, allowance, keep))
        shadowed = int(np.sum(keep & (vis < 1.0)))
        notes.append(f"{what}: {int(keep.sum())} px, of which {shadowed} partly shadowed")
    for kind, light in FIB_LIGHTS.items():
        img = imgs[f"area_fib_{kind}"]
        c, pred = fibonacci_fit(light, img)
        bound = pixel_tolerance(s, pred) + fibonacci_allowance(light, c, pred)
        part = worst_case(np.abs(img - pred).ravel(), bound.ravel(),
                          {"value": img.ravel(), "predicted": pred.ravel()},
                          f"|pixel − Fibonacci {kind} light at the fitted shift|")
        if not part.passed:
            part.message += "; " + save_failure(s, f"render_area_light_fib_{kind}", img)
        parts.append(part)
        notes.append(f"Fibonacci {kind}: fitted shift ({c[0]:.6f}, {c[1]:.6f})")
    lights = one_point_lights()
    img = imgs["area_one"]
    p = floor_points(VIEW, W, H).reshape(-1, 3)
    pred = one_point_floor(lights, p).reshape(H, W, 3)
    bound = (pixel_tolerance(s, pred) + one_point_spread(lights, p).reshape(H, W, 3)
             + box_allowance(lambda q: one_point_floor(lights, q), pred))
    part = worst_case(np.abs(img - pred).ravel(), bound.ravel(),
                      {"value": img.ravel(), "predicted": pred.ravel()},
                      f"|pixel − {len(lights)} one-point lights at their centres| (every "
                      "strategy on every shape, samples = 1)")
    if not part.passed:
        part.message += "; " + save_failure(s, "render_area_light_one", img)
    parts.append(part)
    notes.append(f"one-point lights: median bound / value "
                 f"{float(np.median(bound / np.maximum(pred, 1e-12))):.2g}")
    for name, (view, w, h) in {"area_pane": (VIEW, W, H), "area_pane_two": PANE_TWO}.items():
        img = imgs[name]
        q = floor_points(view, w, h).reshape(-1, 3)
        pred = pane_floor(q).reshape(h, w, 3)
        keep = (pane_judged(view, w, h) if name == "area_pane"
                else pane_judged(view, w, h, PANE_TWO_SUB, neighbours=False))
        bound = (pixel_tolerance(s, pred) + one_point_spread([PANE_LIGHT], q).reshape(h, w, 3)
                 + box_allowance(pane_floor, pred, view))
        part = worst_case(np.abs(img - pred)[keep].ravel(), bound[keep].ravel(),
                          {"value": img[keep].ravel(), "predicted": pred[keep].ravel()},
                          f"|pixel − point light × pane filter S = kt·colour| ({name}, "
                          f"{w} × {h})")
        if not part.passed:
            part.message += "; " + save_failure(s, f"render_area_light_{name}", img)
        parts.append(part)
        umbra = int(np.sum(keep & (pane_crossing(q).reshape(h, w) > 0.0)))
        notes.append(f"{name}: {int(keep.sum())} px judged, {umbra} of them behind the pane")
    view, w, h = FLAT
    pred, allowance, same, vis = grid_prediction(FLAT_LIGHT, view, w, h, flat_visibility)
    keep = flat_judged(same)
    parts.append(grid_part(s, imgs["area_flat"], "flat",
                           "four flat occluders, 4-point grid tube", pred, allowance, keep))
    notes.append(f"area_flat: {int(keep.sum())} px judged, "
                 f"{int(np.sum(keep & (vis < 1.0)))} of them partly shadowed")
    keep = inside_judged()
    img = imgs["area_inside"][keep]
    parts.append(worst_case(np.abs(img).ravel(), pixel_tolerance(s, np.zeros_like(img)).ravel(),
                            {"value": img.ravel()},
                            "|pixel| inside an opaque ball lit from outside (black)"))
    notes.append(f"area_inside: {int(keep.sum())} of {keep.size} px judged")
    return combine(*parts, notes=notes)
