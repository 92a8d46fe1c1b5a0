"""Caustics measured on rendered images: the ball lens and the nephroid (docs/caustics.md §7).

**Scenes.** Parallel light travelling along +z meets a glass ball (R = 1, n = 1.5, kr = 1,
kt = 1, white, Fresnel declared) at the origin; a matte white screen (kd = 1) faces it at
``z = z_s``. The camera sits between ball and screen on the axis, looking at the screen,
so a pixel sees one screen point and the screen is parallel to the image plane (a
pixel covers ``px²`` of it). A second scene without the ball gives the pixel value ``P0`` of
the unobstructed irradiance E0, so every measurement is a ratio ``E/E0 = P/P0`` and works
for any renderer's units.

**Direct path only.** The closed forms (:mod:`._ball_lens`) are for the direct path: two
refractions, two unpolarised Fresnel transmissions. Paths with internal reflections
also reach the screen; their share within each radius is bounded by the oracle (≤ 2e-4
of the flux entering the ball, :func:`._ball_lens.internal_flux_within`) and allowed on
the high side only.

* ``render_caustic_encircled_flux``: the flux within ρ = 0.01, 0.1, 0.3 on the screen at
  z = 1.5, as a fraction of the flux entering the ball, ``Σ (P/P0)·px²·c / (πR²)`` with
  c the pixel's area fraction inside the disc. Tolerance: 4σ of the photon count
  (σ = √(f/N), N photons entering the ball), plus the flux within
  ``δ = r_gather + px/√2`` of the circle (which a kernel of radius r_gather or the pixel
  grid can move across it; from the oracle), plus the internal-path bound above.
* ``render_caustic_ball_focus``: the mean E/E0 in a disc of radius 0.005 on screens at
  z = 1.6, 1.7, 1.8 (beyond the focus, where the central irradiance is finite:
  paraxially ``E/E0 = T₀²·f²/(z − f)²``), a straight line fitted to ``(E/E0)^(-1/2)``
  against z (weights from the photon counts, :func:`scipy.optimize.curve_fit`), and
  its zero: the paraxial focus f = nR/(2(n − 1)) = 1.5 within 1 %.
* ``render_caustic_nephroid``: a mirror ring (open cylinder, R = 1, height 0.15) on a
  matte floor, parallel light sloping down at 0.2 in x; the brightest pixel along the
  axis row lies at the nephroid's cusp R/2 from the centre within one pixel.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from . import _ball_lens as lens
from ._imaging import PREDICTED, View, circle_mask, render_all, save_failure

N_GLASS = 1.5
RADIUS = 1.0
CAMERA_GAP = 0.45  # camera this far in front of the screen, on the axis
SUPERSAMPLE = 8  # pixel coverage of a disc from 8 × 8 points per pixel
Z_SIGMA = 4.0

#: radius -> (image half-width, pixels, gather radius, photons)
ENCIRCLED = {0.01: (0.012, 240, 2.0e-4, 500_000),
             0.1: (0.12, 240, 2.0e-3, 500_000),
             0.3: (0.33, 220, 6.0e-3, 500_000)}
FOCUS_SCREENS = (1.6, 1.7, 1.8)
FOCUS_RHO = 0.005
FOCUS_VIEW = (0.0075, 90, 2.5e-4, 800_000)


def glass(n: float = N_GLASS) -> dict:
    return {**scenes.material([1.0, 1.0, 1.0], kr=1.0, kt=1.0, ior=n)}


def view(z_screen: float, half: float) -> View:
    fov = 2.0 * math.degrees(math.atan(half / CAMERA_GAP))
    return View((0.0, 0.0, z_screen - CAMERA_GAP), (0.0, 0.0, z_screen), (0.0, 1.0, 0.0), fov)


def ball_scene(z_screen: float, half: float, pixels: int, radius: float, count: int,
               n: float = N_GLASS) -> dict:
    """The ball lens in front of a screen at ``z_screen``."""
    objects = [scenes.shape("sphere", [0.0, 0.0, 0.0], RADIUS, mat="glass"),
               scenes.plane([0.0, 0.0, z_screen], [0.0, 0.0, -1.0], "screen")]
    mats = {"glass": glass(n), "screen": scenes.material([1.0, 1.0, 1.0], kd=1.0)}
    sc = scenes.scene(view(z_screen, half).table(), scenes.image(pixels, pixels), mats,
                      objects, [scenes.directional_light([0.0, 0.0, 1.0], [1.0, 1.0, 1.0])],
                      filter_convention="surface")
    # min_weight 0.01 drops internal paths after their second reflection (≤ 1e-4 of the
    # flux near the axis, inside the allowance for internal paths)
    sc["photons"] = {"count": count, "targets": [0], "radius": radius, "fresnel": True,
                     "min_weight": 0.01}
    return sc


def coverage(half: float, pixels: int, rho: float) -> np.ndarray:
    """Area fraction (H, W) of each pixel inside the disc of radius ``rho`` on the axis
    (the screen is parallel to the image plane: pixel (i, j) is a square of side px)."""
    px = 2.0 * half / pixels
    sub = (np.arange(pixels * SUPERSAMPLE) + 0.5) / SUPERSAMPLE * px - half
    inside = (sub[:, None] ** 2 + sub[None, :] ** 2) < rho * rho
    return inside.reshape(pixels, SUPERSAMPLE, pixels, SUPERSAMPLE).mean(axis=(1, 3))


def _p0(s: Subject) -> float:
    """Pixel value of the unobstructed screen: the ball moved behind the screen, out of the
    light and out of sight (the scene keeps its [photons] table, so a renderer treats
    both scenes alike)."""
    sc = ball_scene(1.5, 0.4, 16, 1e-3, 1000)
    sc["objects"][0] = scenes.shape("sphere", [0.0, 0.0, 4.0], RADIUS, mat="glass")
    return float(render_all(s, {"caustic_screen_alone": sc})["caustic_screen_alone"].mean())


def encircled(img: np.ndarray, p0: float, half: float, rho: float) -> float:
    """Measured fraction of the ball's flux within ``rho``."""
    px = 2.0 * half / img.shape[1]
    e = img.mean(axis=2) / p0
    return float(np.sum(e * coverage(half, img.shape[1], rho)) * px * px / (math.pi * RADIUS**2))


def _edge_width(setting: tuple[float, int, float, int]) -> float:
    """δ = r_gather + px/√2 of an :data:`ENCIRCLED` setting (half, pixels, r_gather, N)."""
    half, pixels, rg, _ = setting
    return rg + (2.0 * half / pixels) / math.sqrt(2.0)


def encircled_outcome(s: Subject, n: float = N_GLASS) -> tuple[Outcome, list[str]]:
    p0 = _p0(s)
    parts, notes = [], []
    t_direct = lens.direct_transmittance(N_GLASS)
    # the oracle's paths traced once for every radius below (its values are memoised)
    lens.encircled_fractions([r + sign * _edge_width(v) for r, v in ENCIRCLED.items()
                              for sign in (0.0, 1.0, -1.0)], N_GLASS, 1.5)
    internals = lens.internal_flux_within_many(list(ENCIRCLED), N_GLASS, 1.5)
    for (rho, (half, pixels, rg, count)), internal in zip(ENCIRCLED.items(), internals,
                                                          strict=True):
        name = f"caustic_encircled_{rho:g}" + ("" if n == N_GLASS else f"_n{n:g}")
        img = render_all(s, {name: ball_scene(1.5, half, pixels, rg, count, n=n)})[name]
        f_meas = encircled(img, p0, half, rho)
        f_pred = lens.encircled_fraction(rho, N_GLASS, 1.5)
        delta = _edge_width((half, pixels, rg, count))
        edge = (lens.encircled_fraction(rho + delta, N_GLASS, 1.5)
                - lens.encircled_fraction(rho - delta, N_GLASS, 1.5))
        stat = Z_SIGMA * math.sqrt(f_pred / count)
        lo, hi = f_pred - stat - edge, f_pred + stat + edge + internal
        ok = lo <= f_meas <= hi
        err = f_meas - f_pred
        where = "" if ok else "; " + save_failure(
            s, name, img, [(circle_mask(view(1.5, half), pixels, pixels, (0.0, 0.0), rho, 1.5),
                            PREDICTED)])
        parts.append(Outcome(ok, abs(err), (hi - f_pred) if err > 0 else (f_pred - lo), cases=1,
                             counterexample=None if ok else {"rho": rho, "measured": f_meas,
                                                             "predicted": f_pred},
                             message=f"flux within ρ={rho:g}: {f_meas:.5f} vs direct-path "
                             f"{f_pred:.5f} (allowed [{lo:.5f}, {hi:.5f}]){where}"))
        notes.append(f"ρ={rho:g}: measured {f_meas:.5f}, closed form {f_pred:.4f}; 4σ "
                     f"{stat:.5f} (N={count}), edge δ={delta:.2e} → {edge:.5f}, internal "
                     f"paths ≤ {internal:.1e}")
    notes.append(f"direct transmittance (disc average) {t_direct:.4f}")
    return combine(*parts), notes


@check("render_caustic_encircled_flux", "caustics", {"render"},
       "ball lens n=1.5, R=1 under parallel light: flux within ρ = 0.01, 0.1, 0.3 on the "
       "screen at z = 1.5 is 0.0958, 0.3731, 0.6074 of the entering flux (direct path, two "
       "Fresnel transmissions), within the photon-count bound")
def render_caustic_encircled_flux(s: Subject) -> Outcome:
    out, notes = encircled_outcome(s)
    return combine(out, notes=notes)


def focus_measurements(s: Subject, n: float = N_GLASS
                       ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """Mean E/E0 within FOCUS_RHO and its standard error on each focus screen, and the
    images."""
    p0 = _p0(s)
    half, pixels, rg, count = FOCUS_VIEW
    named = {f"caustic_focus_{z:g}" + ("" if n == N_GLASS else f"_n{n:g}"):
             ball_scene(z, half, pixels, rg, count, n=n) for z in FOCUS_SCREENS}
    imgs = render_all(s, named)
    e, se = [], []
    for img in imgs.values():
        frac = encircled(img, p0, half, FOCUS_RHO)
        e.append(frac / FOCUS_RHO**2)  # flux/(π ρ²) over E0·πR²/(πR²)
        se.append(math.sqrt(max(frac, 1e-12) / count) / FOCUS_RHO**2)
    return np.array(e), np.array(se), imgs


def fitted_focus(z: np.ndarray, e: np.ndarray, se: np.ndarray) -> tuple[float, float]:
    """Zero of the weighted straight line through (z, E^(-1/2)) and its standard error."""
    y = 1.0 / np.sqrt(e)
    sy = 0.5 * se / e ** 1.5
    from scipy.optimize import curve_fit
    (a, b), cov = curve_fit(lambda x, a, b: a * (x - b), z, y, p0=(1.0, 1.5), sigma=sy,
                            absolute_sigma=True)
    return float(b), float(math.sqrt(cov[1, 1]))


@check("render_caustic_ball_focus", "caustics", {"render"},
       "ball lens n=1.5, R=1: the central irradiance beyond the focus extrapolates to the "
       "paraxial focus f = nR/(2(n−1)) = 1.5 within 1 %")
def render_caustic_ball_focus(s: Subject) -> Outcome:
    return focus_outcome(s)


def focus_outcome(s: Subject, n: float = N_GLASS) -> Outcome:
    e, se, imgs = focus_measurements(s, n)
    z = np.array(FOCUS_SCREENS)
    f_meas, f_se = fitted_focus(z, e, se)
    f = lens.paraxial_focus(N_GLASS, RADIUS)
    # the same estimator on the oracle's exact direct-path fluxes (its own aberration bias)
    e_exact = np.array([lens.encircled_fraction(FOCUS_RHO, N_GLASS, zz) for zz in z]) / FOCUS_RHO**2
    f_oracle, _ = fitted_focus(z, e_exact, e_exact * 1e-3)
    tol = 0.01 * f
    err = abs(f_meas - f)
    where = "" if err <= tol else "; " + save_failure(s, "caustic_focus", next(iter(
        imgs.values())))
    return Outcome(err <= tol, err, tol, cases=1,
                   message=f"focus {f_meas:.4f} ± {f_se:.4f} vs f = {f:g} (1 % = {tol:.3f}); "
                   f"the estimator on the exact fluxes gives {f_oracle:.4f}; E/E0 at z = "
                   f"{', '.join(f'{zz:g}: {v:.1f}' for zz, v in zip(z, e, strict=True))}{where}")


# --- nephroid -----------------------------------------------------------------------------
CUP_HEIGHT = 0.15
SLOPE = 0.2
CUP_VIEW = View((0.0, 0.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0),
                2.0 * math.degrees(math.atan(1.1 / 4.0)))
CUP_PIXELS = 121  # odd: a pixel row on the axis y = 0
CUP_PHOTONS = 1_500_000


def cup_scene(radius: float = RADIUS) -> dict:
    """A mirror ring on a matte floor under sloping parallel light."""
    mats = {"floor": scenes.material([1.0, 1.0, 1.0], kd=1.0),
            "mirror": scenes.material([1.0, 1.0, 1.0], kr=1.0)}
    objects = [scenes.shape("cylinder", [0.0, 0.0, 0.0], [0.0, 0.0, CUP_HEIGHT], radius,
                            mat="mirror", capped=False),
               scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")]
    px = CUP_VIEW.footprint(CUP_PIXELS, CUP_PIXELS)
    sc = scenes.scene(CUP_VIEW.table(), scenes.image(CUP_PIXELS, CUP_PIXELS), mats, objects,
                      [scenes.directional_light([1.0, 0.0, -SLOPE], [1.0, 1.0, 1.0])])
    sc["photons"] = {"count": CUP_PHOTONS, "targets": [0], "radius": 0.75 * px}
    return sc


def ridge(img: np.ndarray, pts: np.ndarray, rows: np.ndarray, x_lo: float, x_hi: float
          ) -> np.ndarray:
    """Sub-pixel x of the brightest point of each image row in ``rows`` between ``x_lo`` and
    ``x_hi`` (parabola through the brightest pixel and its neighbours)."""
    out = []
    for r in rows:
        x = pts[r, :, 0]
        idx = np.flatnonzero((x > x_lo) & (x < x_hi))
        k = idx[np.argmax(img[r, idx])]
        a, b, c = img[r, k - 1], img[r, k], img[r, k + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den < 0 else 0.0
        out.append(x[k] + off * (x[k + 1] - x[k]))
    return np.array(out)


def nephroid_x(y: np.ndarray, radius: float = RADIUS) -> np.ndarray:
    """x of the nephroid's branch from the cusp (t in [0, π/4]) at height ``y``."""
    t = np.linspace(0.0, math.pi / 4, 20001)
    xs, ys = lens.nephroid(t, radius)
    return np.interp(y, ys, xs)


@check("render_caustic_nephroid", "caustics", {"render"},
       "parallel light in a mirror ring of radius R: the caustic on the floor is a nephroid "
       "whose cusp lies R/2 from the centre (fitted to its two branches), within one pixel")
def render_caustic_nephroid(s: Subject) -> Outcome:
    img = render_all(s, {"caustic_cup": cup_scene()})["caustic_cup"].mean(axis=2)
    pts = CUP_VIEW.floor_points(CUP_PIXELS, CUP_PIXELS)
    px = CUP_VIEW.footprint(CUP_PIXELS, CUP_PIXELS)
    y = pts[:, 0, 1]
    rows = np.flatnonzero((np.abs(y) > 2.5 * px) & (np.abs(y) < 0.25 * RADIUS))
    x_ridge = ridge(img, pts, rows, 0.45 * RADIUS, 0.75 * RADIUS)
    # the branch's shape is the nephroid's; its offset along the axis puts the cusp
    shift = x_ridge - nephroid_x(np.abs(y[rows]))
    cusp = RADIUS / 2 + float(np.median(shift))
    err = abs(cusp - RADIUS / 2) / px
    t = np.linspace(0.0, 2 * math.pi, 2000)
    xn, yn = lens.nephroid(t, RADIUS)
    where = "" if err <= 1.0 else "; " + save_failure(
        s, "caustic_cup", img[..., None] * np.ones(3), [(_curve_mask(xn, yn), PREDICTED)])
    return Outcome(err <= 1.0, float(err), 1.0, cases=int(rows.size),
                   message=f"cusp fitted at x = {cusp:.4f} from {rows.size} rows of its branches "
                   f"vs R/2 = {RADIUS / 2:g}: {err:.2f} px (1 px = {px:.4f}){where}")


def _curve_mask(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Pixels (H, W) of the cup view that the floor curve (x, y) passes through."""
    mask = np.zeros((CUP_PIXELS, CUP_PIXELS), dtype=bool)
    cr = np.rint(CUP_VIEW.project(np.stack([x, y, np.zeros_like(x)], axis=1), CUP_PIXELS,
                                  CUP_PIXELS)).astype(int)
    ok = (cr >= 0).all(axis=1) & (cr < CUP_PIXELS).all(axis=1)
    mask[cr[ok, 1], cr[ok, 0]] = True
    return mask
