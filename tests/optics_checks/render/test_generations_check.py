"""render_generations: a ray at max_depth beside rays below it, and a lone reflected ray.

The judged half sees the glass only, the reference and POV-Ray pass, Mitsuba skips with
its translator's reason. The control (``LoneReflectionDropped``, a reach control) and the
older ones that fail this check too are run over the whole render group by the render
test modules.
"""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.checks import render_generations as rg


def test_judged_pixels_look_up_through_the_glass_half_only():
    d = rg.VIEW.rays(rg.W, rg.H)
    keep = rg.mixed_mask()
    assert keep.sum() >= 0.4 * keep.size
    assert np.all(d[..., 2][keep] > 0)
    # a ray from the eye (z = 0) going up stays in z > 0: it crosses the glass box only
    glass, matched = rg.mixed_scene()["objects"][:2]
    assert glass["material"] == "glass" and matched["material"] == "matched"
    assert glass["center"][2] - glass["size"][2] / 2 == 0.0  # the glass is z >= 0
    assert matched["center"][2] + matched["size"][2] / 2 == 0.0


def test_reference_passes_with_filled_scene_results(reference):
    (r,) = run_checks(reference, ["render_generations"])
    assert r.status == "passed", r.message
    assert [s["status"] for s in r.scenes] == ["passed", "passed"]


@pytest.mark.slow  # real POV-Ray renders (1.9 s)
def test_povray_passes(povray):
    (r,) = run_checks(povray, ["render_generations"])
    assert r.status == "passed", r.message


def test_mitsuba_skips_with_the_translators_reason():
    from optics_checks.adapters.mitsuba import MitsubaAdapter

    (r,) = run_checks(MitsubaAdapter(), ["render_generations"])
    assert r.status == "skipped" and "emitting" in r.message
