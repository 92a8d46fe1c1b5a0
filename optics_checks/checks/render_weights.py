"""Partial mirror and transmission weights: kr, kt and the filter colour applied exactly once.

Every test mirror and glass of the other checks has kr = 1 or kt = 1 and a white colour,
where applying a weight twice, or not at all, changes nothing. Here the weights are
partial and the glass coloured, and the scenes are built so that every pixel sees the
same thing (a plane mirror or a slab filling the view, an emitting plane filling
everything behind it): the image is uniform and its value is a product of the scene's
numbers, so a centre-sampling and an area-averaging renderer render the same image.

* ``render_mirror_weight``: a plane mirror (kr = 0.6, then 0.25; no local shading) turns
  every camera ray toward an emitting plane of radiance E: every pixel is ``kr·E``
  (docs/chapter-formulas.md §11: the reflected ray's colour times kr).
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

from .. import render_scenes
from ..protocol import Subject
from ..registry import check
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


def mirror_scenes(s: Subject) -> dict[str, dict]:
    """The scenes of ``render_mirror_weight``."""
    return {f"mirror_kr{kr:g}": render_scenes.uniform_mirror_scene(
        VIEW.table(), W, H, MIRROR_POINT, MIRROR_NORMAL, kr, *MIRROR_EMITTER, e)
        for kr, e in MIRRORS}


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
       "a partial mirror (kr = 0.6, 0.25) reflecting an emitter E renders kr·E: the "
       "mirror weight applied exactly once")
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
