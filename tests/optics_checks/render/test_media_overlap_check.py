"""render_media_overlap: overlapping clear slabs, leaving a solid that is not the innermost.

The prediction is the closed form (lit iff sin θ0 < n_A/n_B), the reference passes, its
control fails exactly this check among the render group, POV-Ray and Mitsuba skip with
their reasons. Its control (``InnermostRemoved``, a reach control) is run over the whole
render group by tests/optics_checks/render/test_output_and_reach_checks.py.
"""

from __future__ import annotations

import numpy as np

from optics_checks import run_checks
from optics_checks.checks import render_media_overlap as mo
from optics_checks.checks.render_camera_in_glass import judged_mask


def test_prediction_is_the_product_of_the_face_ratios():
    """Walking sin θ through the four faces (n1 of the solid left, n2 of the innermost one
    still around the ray) reflects totally first at x = 4, exactly where the closed form
    says; an air-filled overlap (1/n_B) and an unchanged index (always lit) differ."""
    n_a, n_b = mo.OVERLAP
    s0 = np.sqrt(np.maximum(0.0, 1.0 - mo.VIEW.rays(mo.W, mo.H)[..., 0] ** 2))
    s, lit = s0.copy(), np.ones_like(s0, dtype=bool)
    for n1, n2 in ((1.0, n_b), (n_b, n_a), (n_b, n_a), (n_a, 1.0)):
        s = s * n1 / n2
        lit &= s < 1.0
    assert np.array_equal(lit, mo.margin("overlap") > 0)
    assert (s0 < 1 / n_b).sum() < lit.sum() < lit.size
    assert judged_mask(mo.margin("overlap")).sum() > 0.8 * lit.size


def test_reference_passes_with_a_filled_scene_result(reference):
    (r,) = run_checks(reference, ["render_media_overlap"])
    assert r.status == "passed", r.message
    assert r.scenes and r.scenes[0]["status"] == "passed"


def test_povray_and_mitsuba_skip_with_their_reasons():
    from optics_checks.adapters.mitsuba import MitsubaAdapter
    from optics_checks.adapters.povray import PovrayAdapter

    (p,) = run_checks(PovrayAdapter(), ["render_media_overlap"])
    assert p.status == "skipped" and "interior list" in p.message
    (m,) = run_checks(MitsubaAdapter(), ["render_media_overlap"])
    assert m.status == "skipped" and "Fresnel" in m.message


def test_touching_and_nested_predictions_follow_the_face_ratios():
    """From inside A straight into the touching B: one face, n_A/n_B (lit iff
    n_A sin θ0 < n_B); an air gap would be n_A/1 then 1/n_B (lit iff n_A sin θ0 < 1).
    Nested slabs conserve n·sin θ: every pixel lit."""
    n_a, n_b = mo.TOUCHING
    s0 = np.sqrt(np.maximum(0.0, 1.0 - mo.VIEW.rays(mo.W, mo.H)[..., 0] ** 2))
    lit = s0 * n_a / n_b < 1.0
    assert np.array_equal(lit, mo.margin("touching") > 0)
    assert (s0 * n_a < 1.0).sum() < lit.sum() < lit.size  # the air gap's disc is smaller
    assert np.all(mo.margin("nested") > 0)
    slabs = {name: [(x - w / 2, x + w / 2) for _, _, x, w in mo.SCENES[name][0]]
             for name in mo.SCENES}
    assert slabs["touching"] == [(-2.0, 2.0), (2.0, 9.0)]  # touching at x = 2, eye in A
    assert slabs["overlap"] == [(2.0, 4.0), (1.0, 3.0)]
    assert slabs["nested"] == [(3.0, 4.0), (2.0, 5.0), (1.0, 6.0)]
