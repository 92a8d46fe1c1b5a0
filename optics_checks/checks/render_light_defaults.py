"""Lights with every optional field left out render with the format's documented defaults.

docs/scene-format.md (``[[lights]]``): a light's ``color`` defaults to [1, 1, 1], its
``attenuation`` to [1, 0, 0] (A = 1), ``shadows`` to true; a POV-Ray-profile spot's
``radius``, ``falloff`` and ``tightness`` to 30°, 45° and 0; a sphere light's ``samples``,
``strategy`` and ``seed`` to 16, stratified and 0. Every other render check writes these
fields out, so a renderer whose default is wrong passes them; here five lights give only
what the format requires (and the spot its ``profile``):

* an ambient light (La = 1);
* a point light at L = (−0.7, 0.5, 4);
* a directional light travelling along ô ∝ (0.7, −0.3, −1);
* a POV-Ray spot at S = (−1, −0.5, 4) pointing straight down;
* a sphere light of radius ρ = 10⁻³ at Q = (−1, −1.2, 3).

They light a matte floor z = 0 (ka = 0.1, kd = 0.2, colour P), seen straight down from
z = 1.5, under an opaque rectangle at z = 2 covering x < −0.6 (above the camera: it is
never seen). A shadow ray from floor point p toward a light at height h crosses z = 2 at
p + (2/h)(light − p), so each light's shadow on the floor is the half-plane beyond one line
x = const (the sphere light's within ρ of its centre's), and with N = +z, no attenuation:

    v = P·(ka + kd·[cos_L·V_L + cos_o·V_o + f(cos α)·cos_S·V_S + c_Q·V_Q]),

f POV-Ray's profile with the default angles (:func:`.render_spot.profile`), V ∈ {0, 1} the
closed-form visibility, c_Q ∈ [cos(θ_Q + δ), cos(θ_Q − δ)] with δ = asin(ρ/|Q − p|)
(wherever the 16 points lie on the sphere, as in :mod:`.render_grid_tangent`). Pixels
whose footprint meets a shadow line, or the spot's radius or falloff circle (where the
profile is not smooth), are not judged; inside a judged footprint the value is smooth, so
a centre sample and a box average differ by at most
:func:`.render_grid_light.footprint_allowance`. Pass: every judged pixel within
:func:`._imaging.pixel_tolerance` plus that allowance of the interval. A colour default of
2 in one channel, or a light casting no shadow when ``shadows`` is left out, changes the
judged pixels by far more.

A second pair of scenes holds one shadowless sphere light of radius 0.6 close above the
same floor: once with ``samples``, ``strategy`` and ``seed`` left out, once with their
documented defaults (16, stratified, 0) written out. The two files describe the same
scene, so a deterministic renderer gives the same image: pass when every pixel of the
first is within :func:`._imaging.pixel_tolerance` of the second (a default of 17 points,
or of seed 1, moves the light's points and the floor by ~10⁻²; the 10⁻³ light above
cannot show it: held-out mutants 520, 522). Skips where the adapter declares
``render_limits["chapter_shading"]``.
"""

from __future__ import annotations

import math

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all
from .render_grid_light import footprint_allowance
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_spot import POVRAY_DEFAULTS, profile
from .render_weights import per_channel

W = H = 24
KA, KD = 0.1, 0.2
FLOOR = (1.0, 0.9, 0.8)
POINT = np.array([-0.7, 0.5, 4.0])
TRAVEL = np.array([0.7, -0.3, -1.0])  # the directional light's ô (not unit in the file)
SPOT = np.array([-1.0, -0.5, 4.0])
SPHERE, RHO = np.array([-1.0, -1.2, 3.0]), 1e-3
Z_BLOCK, X_BLOCK = 2.0, -0.6
VIEW = View((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 80.0)
#: The documented defaults this scene relies on (docs/scene-format.md, [[lights]]).
COLOR_DEFAULT = (1.0, 1.0, 1.0)
#: The twin scenes' light (optional sampling fields left out) and the documented values of
#: those fields (docs/scene-format.md, [[lights]]: samples 16, strategy stratified, seed 0).
TWIN_LIGHT = {"type": "sphere", "center": [0.2, -0.1, 0.9], "radius": 0.6, "shadows": False}
SAMPLING_DEFAULTS = {"samples": 16, "strategy": "stratified", "seed": 0}
TWIN_SIDE = 16


def scene(filter_convention: str = "object") -> dict:
    """The floor, the opaque rectangle and the five lights with their optional fields out."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=2, depth_convention="povray"),
        {"floor": scenes.material(list(FLOOR), ka=KA, kd=KD),
         "blocker": scenes.material([0.5, 0.5, 0.5], kd=0.5)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.rectangle([-10.0, -10.0, Z_BLOCK], [10.0 + X_BLOCK, 0.0, 0.0],
                          [0.0, 20.0, 0.0], "blocker")],
        [{"type": "ambient"},
         {"type": "point", "position": POINT.tolist()},
         {"type": "directional", "direction": TRAVEL.tolist()},
         {"type": "spot", "position": SPOT.tolist(), "direction": [0.0, 0.0, -1.0],
          "profile": "povray"},
         {"type": "sphere", "center": SPHERE.tolist(), "radius": RHO}], filter_convention)


def twin_scene(explicit: bool) -> dict:
    """The floor under :data:`TWIN_LIGHT`, its sampling fields left out or, ``explicit``,
    written with the documented defaults."""
    light = {**TWIN_LIGHT, **(SAMPLING_DEFAULTS if explicit else {})}
    return scenes.scene(
        VIEW.table(), scenes.image(TWIN_SIDE, TWIN_SIDE, max_depth=2, depth_convention="povray"),
        {"floor": scenes.material(list(FLOOR), ka=KA, kd=KD)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")], [light])


def _toward() -> np.ndarray:
    """Unit direction toward the directional light (−ô)."""
    return -TRAVEL / np.linalg.norm(TRAVEL)


def shadow_lines() -> dict[str, tuple[float, float]]:
    """Per shadowing light, (x of its shadow line on the floor, |d(crossing x)/d p_x|): a
    floor point is shadowed iff its p_x is below the line (the crossing of z = 2 is then at
    x < −0.6)."""
    out = {}
    for name, c in (("point", POINT), ("spot", SPOT), ("sphere", SPHERE)):
        s = Z_BLOCK / c[2]  # crossing x = p_x + s (c_x − p_x) = X_BLOCK
        out[name] = ((X_BLOCK - s * c[0]) / (1.0 - s), 1.0 - s)
    w = _toward()
    out["directional"] = (X_BLOCK - Z_BLOCK * w[0] / w[2], 1.0)
    return out


def predicted(p: np.ndarray, spread: float = 0.0) -> np.ndarray:
    """Values (M, 3) at floor points p (M, 3) (the module docstring's formula); the sphere
    light's c_Q at θ_Q − spread·δ (−1, 0, 1: the interval's low end, centre, high end)."""
    lines = shadow_lines()

    def lit(name: str) -> np.ndarray:
        return (p[:, 0] > lines[name][0]).astype(np.float64)

    def cos_to(c: np.ndarray) -> np.ndarray:
        v = c - p
        return v[:, 2] / np.linalg.norm(v, axis=1)  # N·L̂ with N = +z

    cos_s = cos_to(SPOT)  # the spot points straight down: cos α = N·L̂
    d = np.linalg.norm(SPHERE - p, axis=1)
    theta = np.arccos((SPHERE[2] - p[:, 2]) / d) - spread * np.arcsin(RHO / d)
    # kd·P·C·max(0, N·L̂)·A·f·V per light, C = 1 and A = 1 by default, docs/chapter-formulas.md §2
    diffuse = (cos_to(POINT) * lit("point") + _toward()[2] * lit("directional")
               + profile("povray", {}, cos_s) * cos_s * lit("spot")
               + np.maximum(0.0, np.cos(theta)) * lit("sphere"))
    return np.asarray(FLOOR) * (KA + KD * diffuse)[:, None]


def judged_mask(p: np.ndarray) -> np.ndarray:
    """Pixels (M,) whose footprint meets no shadow line and neither of the spot's circles."""
    fp = VIEW.footprint(W, H)
    keep = np.ones(p.shape[0], dtype=bool)
    for name, (x, slope) in shadow_lines().items():
        margin = slope * fp / 2 + (4.0 * RHO if name == "sphere" else 0.0) + 1e-9
        keep &= np.abs(p[:, 0] - x) > margin
    rho = np.hypot(p[:, 0] - SPOT[0], p[:, 1] - SPOT[1])
    for angle in (POVRAY_DEFAULTS["radius"], POVRAY_DEFAULTS["falloff"]):
        r = SPOT[2] * math.tan(math.radians(angle))
        keep &= np.abs(rho - r) > fp / math.sqrt(2.0) + 1e-9
    return keep


@check("render_light_defaults", "render", {"render"},
       "ambient, point, directional, POV-Ray spot and sphere lights that give only their "
       "required fields render with the documented defaults: colour 1, attenuation 1, "
       "shadows on, radius 30°, falloff 45°, tightness 0")
def render_light_defaults(s: Subject) -> Outcome:
    require_chapter_shading(s)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, {"light_defaults": scene(conv),
                          "sampling_implicit": twin_scene(False),
                          "sampling_explicit": twin_scene(True)})
    img = imgs["light_defaults"]
    p = VIEW.floor_points(W, H).reshape(-1, 3)
    flat = predicted(p)
    pred = flat.reshape(H, W, 3)
    lo, hi = (predicted(p, k).reshape(H, W, 3) for k in (-1.0, 1.0))
    keep = judged_mask(p).reshape(H, W)
    err = np.where(keep[..., None], np.maximum(0.0, np.maximum(img - hi, lo - img)), 0.0)
    bound = pixel_tolerance(s, pred) + footprint_allowance(VIEW, W, H, predicted, p,
                                                           flat).reshape(H, W, 3)
    part = per_channel(s, "render_light_defaults", img, err, bound,
                       "distance of the pixel from P·(ka + kd·Σ cos·f·V), every light's "
                       "colour and attenuation 1", {"value": img, "predicted": pred})
    shadowed = {n: int(((p[:, 0] < x) & keep.reshape(-1)).sum())
                for n, (x, _) in shadow_lines().items()}
    a, b = imgs["sampling_implicit"], imgs["sampling_explicit"]
    twin = per_channel(s, "render_light_defaults_sampling", a, np.abs(a - b),
                       pixel_tolerance(s, np.maximum(np.abs(a), np.abs(b))),
                       "|sphere light with samples, strategy, seed left out − the same with "
                       "16, stratified, 0 written|", {"value": a, "predicted": b})
    out = combine(part, twin, notes=[f"{int(keep.sum())} px judged; in each light's shadow: "
                                     + ", ".join(f"{n} {k}" for n, k in shadowed.items())])
    out.scenes = [scene_result("light_defaults", part), scene_result("sampling_twins", twin)]
    return out
