"""Energy properties of whole renders: light totals, filters and attenuation.

Each check renders its own small scenes (written by :mod:`optics_checks.scenes` into a
temporary directory) and compares images pixel by pixel. Rendering is linear in the
lights, so the tolerances are a few roundings per light per pixel, plus the output step of
an implementation that declares one (``render_quantum``: two rounded images differ by up
to one step).

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ..scenes import filter_ball, lit_floor_scene, point_light
from ._imaging import convention, quantum, render_all

W, H = 96, 72
#: Roundings allowed per light per pixel, in units of the unit roundoff.
C_RENDER = 64.0
LIGHT_POS = (1.5, -1.0, 4.0)


def _bound(s: Subject, k: int, top: float) -> float:
    """``C·k·u`` per light and pixel, plus one output step (two rounded images)."""
    return C_RENDER * k * s.u * max(1.0, top) + quantum(s)


def _pixels(err: np.ndarray, bound: float, a: np.ndarray, b: np.ndarray, what: str,
            names: tuple[str, str]) -> Outcome:
    e = err.reshape(-1, 3).max(axis=1)
    rows, cols = np.divmod(np.arange(e.size), W)
    return worst_case(e, bound, {"row": rows, "col": cols, names[0]: a.reshape(-1, 3),
                                 names[1]: b.reshape(-1, 3)}, what)


@check("render_light_total", ("render", "energy"), {"render"},
       "a light split into k coincident points of 1/k the colour renders the same image")
def render_light_total(s: Subject) -> Outcome:
    k = 8
    one = lit_floor_scene([point_light(LIGHT_POS, [1.0, 1.0, 1.0])])
    many = lit_floor_scene([point_light(LIGHT_POS, [1.0 / k] * 3) for _ in range(k)])
    img = render_all(s, {"one": one, "many": many})
    a, b = img["one"], img["many"]
    if not np.any(a > 0):
        return Outcome(False, message="the single-light render is black; the check is vacuous")
    bound = _bound(s, k, float(np.max(a)))
    return _pixels(np.abs(a - b), bound, a, b, "|one light − k lights of 1/k|",
                   ("one_light", "k_lights"))


@check("render_filter_never_brightens", ("render", "energy"), {"render"},
       "adding an index-matched transparent filter never brightens any pixel")
def render_filter_never_brightens(s: Subject) -> Outcome:
    ball, mat = filter_ball([0.3, 0.0, 1.6], 0.7, [1.0, 0.6, 0.3])
    light = [point_light(LIGHT_POS, [1.0, 1.0, 1.0])]
    # written in the declared filter convention, exactly exportable (min_weight 0, povray depth)
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {"without": lit_floor_scene(light, filter_convention=conv),
                      "with": lit_floor_scene(light, [ball], mat, filter_convention=conv)})
    a, b = img["without"], img["with"]
    if np.allclose(a, b):
        return Outcome(False, message="the filter changed nothing; the check is vacuous")
    bound = _bound(s, 1, float(np.max(a)))
    return _pixels(np.maximum(0.0, b - a), bound, a, b, "brightening",
                   ("without_filter", "with_filter"))


@check("render_attenuation_bounded", ("render", "energy"), {"render"},
       "attenuation 1/(c0 + c1 d + c2 d²) with c0 ≥ 1 never exceeds 1; [1, 0, 0] changes nothing")
def render_attenuation_bounded(s: Subject) -> Outcome:
    near = (0.5, -0.5, 0.4)  # close to the floor, so d < 1 for nearby points
    img = render_all(s, {
        "plain": lit_floor_scene([point_light(near, [1.0, 1.0, 1.0])]),
        "unit": lit_floor_scene([point_light(near, [1.0, 1.0, 1.0], [1.0, 0.0, 0.0])]),
        # One of C_lin, C_quad at a time: both forms export exactly to POV-Ray (§8)
        "linear": lit_floor_scene([point_light(near, [1.0, 1.0, 1.0], [1.0, 0.3, 0.0])]),
        "quadratic": lit_floor_scene([point_light(near, [1.0, 1.0, 1.0], [1.0, 0.0, 0.2])]),
    })
    a = img["plain"]
    bound = _bound(s, 1, float(np.max(a)))
    same = _pixels(np.abs(img["unit"] - a), bound, a, img["unit"],
                   "|attenuation [1, 0, 0] − none|", ("no_attenuation", "unit_attenuation"))
    lin = _pixels(np.maximum(0.0, img["linear"] - a), bound, a, img["linear"],
                  "brightening by attenuation [1, 0.3, 0]", ("no_attenuation", "linear"))
    quad = _pixels(np.maximum(0.0, img["quadratic"] - a), bound, a, img["quadratic"],
                   "brightening by attenuation [1, 0, 0.2]", ("no_attenuation", "quadratic"))
    return combine(same, lin, quad)
