"""Partial mirror and transmission weights: kr, kt and the filter colour applied exactly once.

Every test mirror and glass of the other checks has kr = 1 or kt = 1 and a white colour,
where applying a weight twice, or not at all, changes nothing. Here the weights are
partial and the glass coloured, and the scenes are built so that every pixel sees the
same thing (a plane mirror or a slab filling the view, an emitting plane filling
everything behind it): the image is uniform and its value is a product of the scene's
numbers, so a centre-sampling and an area-averaging renderer render the same image.

* ``render_mirror_weight``: a plane mirror (kr = 0.6, then 0.25; no local shading) turns
  every camera ray toward an emitting plane of radiance E: every pixel is ``kr·E``
  (docs/chapter-formulas.md §11: the reflected ray's colour times kr). Its caustic case
  weights the photon term too: under a directional light C straight down, an
  index-matched clear ball (a photon target, docs/caustics.md §6) shadows a matte floor
  (kd·P) for the direct term, and its photons, passing straight through, give the floor
  in its shadow the irradiance C (docs/caustics.md §2). Seen directly every pixel is
  ``kd·P·C``, seen in a mirror of kr = 0.5 beside the ball ``kr·kd·P·C``. Photons are
  uniform on the ball's cross-section (R = 1), so a gather disc of radius r under it
  holds Binomial(N, r²) of them and the pixel is ``kd·P·C·k/(N r²)``: its bound is the
  binomial interval at α = 1e-9 (scipy.stats; an estimate each, so a 4 × 4
  supersampler's 16 per pixel over both images still keep the family's error < 3e-6).
* ``render_transmission_filter``: index-matched boxes (relative index 1, no refraction;
  no local shading) between the camera and an emitting plane: a clear one (kt = 0.7,
  white), a coloured one (kt = 0.8, P = (1, 0.6, 0.3)) and that one behind a second
  coloured box (kt = 0.9, P = (0.5, 0.9, 1)). Every pixel is ``E·Π S_i`` with
  ``S = kt·P`` (the ``object`` convention: once per object, on entering) or ``E·Π S_i²``
  (``surface``, POV-Ray: once per surface crossing), as the adapter declares
  (``conventions["shadow_filter"]``, which governs refracted rays too).

Tolerance per pixel: :func:`._imaging.pixel_tolerance` of the value. Mitsuba skips (its
translation has no partial mirror or tinted transparency).
"""

from __future__ import annotations

import numpy as np

from .. import render_scenes, scenes
from ..protocol import Subject
from ..registry import SkipCheck, check
from ..results import Outcome, combine, worst_case
from ._imaging import View, convention, pixel_tolerance, render_all, save_failure

W, H = 32, 24
#: Looking along +x from the origin; every ray meets the mirror or slab first.
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 30.0)

#: Mirror through (3, 0, 0) at 45°: rays along +x leave along +z, toward the emitter z = 10.
MIRROR_POINT, MIRROR_NORMAL = (3.0, 0.0, 0.0), (-1.0, 0.0, 1.0)
MIRROR_EMITTER = ((0.0, 0.0, 10.0), (0.0, 0.0, -1.0))
#: (kr, emitter radiance E)
MIRRORS = ((0.6, (1.0, 0.8, 0.5)), (0.25, (0.9, 0.9, 0.9)))

#: Emitting plane x = 10, facing the camera, behind the slabs.
SLAB_EMITTER = ((10.0, 0.0, 0.0), (-1.0, 0.0, 0.0))
SLAB_E = (1.0, 0.9, 0.8)
_SIZE = (0.5, 40.0, 40.0)
CLEAR = ((1.0, 1.0, 1.0), 0.7, (3.0, 0.0, 0.0), _SIZE)
TINTED = ((1.0, 0.6, 0.3), 0.8, (3.0, 0.0, 0.0), _SIZE)
SECOND = ((0.5, 0.9, 1.0), 0.9, (5.0, 0.0, 0.0), _SIZE)
SLABS = {"clear": (CLEAR,), "tinted": (TINTED,), "stacked": (TINTED, SECOND)}

#: The caustic case: light colour C, floor colour P and kd, the viewing mirror's kr,
#: photons N and gather radius r. The clear ball (R = 1, index-matched) is centred 3 above
#: the floor z = 0; every gather disc lies within 0.82 of its axis (inside its shadow).
CAUSTIC_C, CAUSTIC_P, CAUSTIC_KD, CAUSTIC_KR = (0.9, 0.9, 0.9), (1.0, 0.8, 0.5), 0.5, 0.5
CAUSTIC_N, CAUSTIC_R, CAUSTIC_ALPHA = 20_000, 0.4, 1e-9
CAUSTIC_BALL = ((0.0, 0.0, 3.0), 1.0)
#: Mirror wall x = −1.5 (a box behind it), beside the ball's light column
CAUSTIC_MIRROR = ((-1.55, 0.0, 0.95), (0.1, 4.0, 1.8))
#: Straight down from under the ball (floor |x|, |y| ≤ 0.3), and at the floor's mirror
#: image in the wall (floor |x| ≤ 0.25, |y| ≤ 0.08)
CAUSTIC_VIEWS = {"direct": View((0.0, 0.0, 0.8), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 41.11),
                 "mirrored": View((1.3, 0.0, 1.5), (-3.0, 0.0, 0.0), (0.0, 0.0, 1.0), 2.0)}
CAUSTIC_W, CAUSTIC_H = 8, 8


def mirror_scenes(s: Subject) -> dict[str, dict]:
    """The scenes of ``render_mirror_weight``."""
    return {f"mirror_kr{kr:g}": render_scenes.uniform_mirror_scene(
        VIEW.table(), W, H, MIRROR_POINT, MIRROR_NORMAL, kr, *MIRROR_EMITTER, e)
        for kr, e in MIRRORS}


def caustic_scene(view: str) -> dict:
    """The caustic case's scene seen ``view`` (:data:`CAUSTIC_VIEWS`)."""
    mats = {"ball": scenes.material(kt=1.0), "floor": scenes.material(CAUSTIC_P, kd=CAUSTIC_KD),
            "mirror": scenes.material(kr=CAUSTIC_KR)}
    objs = [scenes.shape("sphere", list(CAUSTIC_BALL[0]), CAUSTIC_BALL[1], mat="ball"),
            scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")]
    if view == "mirrored":  # a wall beside the ball's light column, facing it
        objs.append(scenes.box(list(CAUSTIC_MIRROR[0]), list(CAUSTIC_MIRROR[1]), "mirror"))
    sc = scenes.scene(CAUSTIC_VIEWS[view].table(),
                      scenes.image(CAUSTIC_W, CAUSTIC_H, max_depth=2), mats, objs,
                      # shadows written: their default is render_light_defaults' to judge
                      [{**scenes.directional_light([0.0, 0.0, -1.0], CAUSTIC_C),
                        "shadows": True}])
    sc["photons"] = {"count": CAUSTIC_N, "targets": [0], "radius": CAUSTIC_R}
    return sc


def caustic_outcome(s: Subject, view: str) -> tuple[Outcome | None, str]:
    """The caustic case seen ``view``: every pixel within the binomial interval of
    ``w·kd·P·C`` (w = 1, or kr in the mirror); None and the reason when ``s`` cannot
    render the scene."""
    name = f"mirror_caustic_{view}"
    try:
        img = render_all(s, {name: caustic_scene(view)})[name]
    except SkipCheck as exc:  # POV-Ray's photons are an approximate export; no photons
        return None, f"caustic {view}: skipped: {exc}"
    from scipy import stats  # here, not at import: ~0.75 CPU-s that only this case pays

    w = CAUSTIC_KR if view == "mirrored" else 1.0
    # kr times the reflected colour (docs/chapter-formulas.md §11), kd·P·E with the photon
    # irradiance E = C under the ball (docs/caustics.md §2, §5)
    pred = w * CAUSTIC_KD * np.asarray(CAUSTIC_P) * np.asarray(CAUSTIC_C)
    p = CAUSTIC_R * CAUSTIC_R  # the gather disc's share of the ball's cross-section
    lo, hi = stats.binom.interval(1.0 - CAUSTIC_ALPHA, CAUSTIC_N, p)
    mean = CAUSTIC_N * p
    full = np.broadcast_to(pred, img.shape)
    tol = pixel_tolerance(s, full)
    low, high = full * (lo / mean) - tol, full * (hi / mean) + tol
    err = np.where(img < full, full - img, img - full)
    bound = np.where(img < full, full - low, high - full)
    part = per_channel(s, name, img, err, bound, f"|pixel − w·kd·P·C| (caustic, {view})",
                       {"value": img, "predicted": full})
    q = img / full
    return part, (f"caustic {view}: pixel / (w·kd·P·C) in [{q.min():.4f}, {q.max():.4f}], "
                  f"allowed [{lo / mean:.4f}, {hi / mean:.4f}] (w = {w:g}, N = {CAUSTIC_N}, "
                  f"r = {CAUSTIC_R:g})")


def slab_scenes(s: Subject) -> dict[str, dict]:
    """The scenes of ``render_transmission_filter``, in the declared filter convention."""
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    return {f"slab_{k}": render_scenes.filter_slab_scene(
        VIEW.table(), W, H, slabs, *SLAB_EMITTER, SLAB_E, conv) for k, slabs in SLABS.items()}


def per_channel(s: Subject, name: str, img: np.ndarray, err: np.ndarray, bound: np.ndarray,
                what: str, extra: dict) -> Outcome:
    """``err <= bound`` for every pixel and channel of ``img`` (H, W, 3); the worst case
    names its row, column and channel and the ``extra`` arrays (H, W, 3) there; a failure
    saves ``img`` as ``name``."""
    e, b = err.reshape(-1), np.broadcast_to(bound, img.shape).reshape(-1)
    pix, channel = np.divmod(np.arange(e.size), 3)
    rows, cols = np.divmod(pix, img.shape[1])
    part = worst_case(e, b, {"row": rows, "col": cols, "channel": channel,
                             **{k: np.broadcast_to(v, img.shape).reshape(-1)
                                for k, v in extra.items()}}, what)
    if not part.passed:
        part.message += "; " + save_failure(s, name, img)
    return part


def _uniform(s: Subject, name: str, img: np.ndarray, pred: np.ndarray, what: str) -> Outcome:
    """Every pixel of ``img`` equals ``pred`` (3,) within its tolerance."""
    full = np.broadcast_to(pred, img.shape)
    return per_channel(s, name, img, np.abs(img - pred), pixel_tolerance(s, full), what,
                       {"value": img, "predicted": full})


@check("render_mirror_weight", ("render", "shading"), {"render"},
       "a partial mirror (kr = 0.6, 0.25) reflecting an emitter E renders kr·E, and a "
       "photon caustic kd·P·C seen in a kr = 0.5 mirror kr·kd·P·C: the mirror weight "
       "applied exactly once, to every term")
def render_mirror_weight(s: Subject) -> Outcome:
    imgs = render_all(s, mirror_scenes(s))
    parts, notes = [], []
    for kr, e in MIRRORS:
        name = f"mirror_kr{kr:g}"
        # reflected colour × kr, docs/chapter-formulas.md §11
        pred = kr * np.asarray(e)
        parts.append(_uniform(s, f"render_mirror_weight_kr{kr:g}", imgs[name], pred,
                              f"|pixel − kr·E| (kr = {kr:g})"))
        notes.append(f"kr = {kr:g}: mean {np.round(imgs[name].reshape(-1, 3).mean(0), 6)} "
                     f"vs {np.round(pred, 6)}")
    for view in CAUSTIC_VIEWS:
        part, note = caustic_outcome(s, view)
        if part is not None:
            parts.append(part)
        notes.append(note)
    return combine(*parts, notes=notes)


@check("render_transmission_filter", ("render", "shading"), {"render"},
       "an emitter seen through index-matched coloured boxes renders E·Π kt·P (once per "
       "object) or E·Π (kt·P)² (once per surface), as declared: kt and the filter colour "
       "applied exactly once to the refracted ray")
def render_transmission_filter(s: Subject) -> Outcome:
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    power = 1 if conv == "object" else 2
    imgs = render_all(s, slab_scenes(s))
    parts, notes = [], []
    for key, slabs in SLABS.items():
        # filter S = kt·P per object or per surface, docs/chapter-formulas.md §2
        pred = np.asarray(SLAB_E, dtype=np.float64)
        for col, kt, _, _ in slabs:
            pred = pred * (kt * np.asarray(col)) ** power
        img = imgs[f"slab_{key}"]
        parts.append(_uniform(s, f"render_transmission_filter_{key}", img, pred,
                              f"|pixel − E·Π S^{power}| ({key})"))
        notes.append(f"{key}: mean {np.round(img.reshape(-1, 3).mean(0), 6)} vs "
                     f"{np.round(pred, 6)} ({conv} convention)")
    return combine(*parts, notes=notes)
