"""Linear and quadratic attenuation together: ``A = 1/(C_const + C_lin·d + C_quad·d²)``
with all three constants non-zero, pixel by pixel.

The falloff checks (:mod:`.render_falloff`) render one constant at a time beside the
constant term (what POV-Ray's ``fade`` can express), so an evaluation that is right for
each term alone and wrong for their sum (a sign, a Horner step, a dropped term when both
are present) passes them. This check renders the same floor under ``[0.5, 0.7, 0.6]`` and
compares every pixel with the closed form ``kd·P·C·A(d)·cos θ + ka·P·ambient``
(docs/chapter-formulas.md §3, §6), within the same per-pixel tolerance. An implementation
limited to POV-Ray's ``fade`` skips it (its adapter refuses the scene).
"""

from __future__ import annotations

from ..protocol import Subject
from ..registry import check
from ..results import Outcome
from . import render_falloff as falloff
from ._imaging import PIXEL_TOLERANCE_NOTE, judge_pixels, render_all

#: Every constant non-zero, each term a sizeable share of A over the floor (d ≈ 1..3).
MIXED = (0.5, 0.7, 0.6)


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scene this check renders, by name."""
    return {"falloff_mixed": falloff.scene(MIXED)}


@check("render_attenuation_mixed", "render", {"render"},
       "point light over a diffuse floor with linear and quadratic attenuation together "
       "[0.5, 0.7, 0.6]: every pixel equals kd·P·C·A(d)·cos θ + ambient")
def render_attenuation_mixed(s: Subject) -> Outcome:
    img = render_all(s, check_scenes(s))["falloff_mixed"]
    out = judge_pixels(s, "render_attenuation_mixed", img, falloff.predicted(MIXED),
                       "|v − kd·P·C·A(d)·cos θ − ambient| (mixed)")
    out.message += PIXEL_TOLERANCE_NOTE
    return out
