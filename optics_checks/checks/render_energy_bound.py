"""Energy bound: no rendered pixel is brighter than the lights and materials allow.

Every scene of the render-level checks (mirrors, coloured shadows, falloff, spotlights,
penumbra, prism; images are shared with those checks within a run) is held to
:func:`optics_checks.scenes.brightness_bound`: per channel, the largest local term of any
material, ``ka·P·ambient + Σ_lights colour·A_max·(kd·P + ks)`` with ``A_max = 1/C_const``,
or the background, times ``Σ_{k=0..max_depth} w^k`` for the reflected and transmitted
continuation of weight ``w = max(kr + kt)`` (1 for scenes without mirrors or glass).
And scenes with every light switched off (colour 0, ambient included, black background)
must render black.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import SkipCheck, check
from ..results import Outcome, combine, worst_case
from . import (
    mirrors,
    render_falloff,
    render_penumbra,
    render_pixel_sampling,
    render_recursion_depth,
    render_reflection_direction,
    render_refraction_index,
    render_shadow,
    render_spot,
    render_tir,
    render_tir_edge,
)
from ._imaging import pixel_tolerance, quantum, render_all, save_failure

#: Modules whose ``check_scenes(subject)`` make up "every check scene".
SCENE_MODULES = (mirrors, render_shadow, render_falloff, render_spot, render_penumbra,
                 render_tir, render_pixel_sampling, render_refraction_index,
                 render_reflection_direction, render_recursion_depth, render_tir_edge)


def all_check_scenes(s: Subject) -> dict[str, dict]:
    """Every scene rendered by the render-level checks, by name."""
    out: dict[str, dict] = {}
    for mod in SCENE_MODULES:
        out.update(mod.check_scenes(s))
    return out


def _render_each(s: Subject, named: dict[str, dict]) -> tuple[dict[str, np.ndarray], list[str]]:
    """Render scene by scene; scenes the implementation cannot render are listed, not fatal."""
    imgs, skipped = {}, []
    for name, sc in named.items():
        try:
            imgs.update(render_all(s, {name: sc}))
        except SkipCheck as exc:
            skipped.append(f"{name} ({exc})")
    if not imgs:
        raise SkipCheck("no check scene could be rendered: " + "; ".join(skipped[:3]))
    return imgs, skipped


@check("render_energy_bound", "render", {"render"},
       "no pixel of any render-check scene exceeds the brightest value its lights and "
       "materials can produce (Σ colour·(kd + ks)/C_const + ambient, continued by kr + kt)")
def render_energy_bound(s: Subject) -> Outcome:
    named = all_check_scenes(s)
    imgs, skipped = _render_each(s, named)
    parts, worst = [], (0.0, "")
    for name, img in imgs.items():
        bound = np.asarray(scenes.brightness_bound(named[name]))
        excess = np.maximum(0.0, img - bound).reshape(-1, 3).max(axis=1)
        tol = pixel_tolerance(s, bound).max()
        out = worst_case(excess, tol, {"scene": np.full(excess.size, name),
                                       "pixel": img.reshape(-1, 3),
                                       "bound": np.tile(bound, (excess.size, 1))},
                         f"excess over the bound ({name})")
        share = float(np.max(img / np.where(bound > 0, bound, np.inf)))
        worst = max(worst, (share, name))
        if not out.passed:
            out.message += "; " + save_failure(s, f"render_energy_bound_{name}", img,
                                               [((img > bound + tol).any(axis=2),
                                                 (1.0, 0.0, 1.0))])
        parts.append(out)
    out = combine(*parts)
    out.message += (f"; {len(imgs)} scenes, brightest pixel {worst[0]:.3f} of its bound "
                    f"({worst[1]})")
    if skipped:
        out.message += f"; {len(skipped)} scenes not rendered: " + "; ".join(skipped)
    return out


@check("render_lights_off_black", "render", {"render"},
       "scenes with every light switched off (point and ambient, spot, window, directional; "
       "colour 0) render black")
def render_lights_off_black(s: Subject) -> Outcome:
    # one scene per kind of light: point + ambient, spot, window (grid), directional
    base = {**render_falloff.check_scenes(s), **render_spot.check_scenes(s),
            **render_penumbra.check_scenes(s), **render_shadow.check_scenes(s)}
    picked = ("falloff_quadratic", "spot_povray_hard", "penumbra_8x8", "shadow_2filter")
    named = {f"{k}_off": scenes.with_lights_off(base[k]) for k in picked}
    imgs, skipped = _render_each(s, named)
    parts = []
    # a float renderer must give exactly 0; a quantised one at most half a step
    bound = max(0.5 * quantum(s), 5e-324)
    for name, img in imgs.items():
        e = np.abs(img).reshape(-1, 3).max(axis=1)
        out = worst_case(e, bound, {"scene": np.full(e.size, name),
                                    "pixel": img.reshape(-1, 3)}, f"|pixel| ({name})")
        if not out.passed:
            out.message += "; " + save_failure(s, f"render_lights_off_{name}", img)
        parts.append(out)
    out = combine(*parts)
    out.message += f"; {len(imgs)} scenes"
    if skipped:
        out.message += f"; {len(skipped)} scenes not rendered: " + "; ".join(skipped)
    return out
