"""Model only what a scene needs: ray counts by kind (issue: tests assert the counts)."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from reference_tracer.render import render, with_overrides
from reference_tracer.scene import load_scene, parse_scene, scene_text


def test_opaque_reference_variant_spawns_no_secondary_rays():
    data = tomllib.loads(scene_text("reference-directional-1")[0])
    for m in data["materials"].values():  # every material opaque, no mirror
        m.pop("kt", None)
        m.pop("kr", None)
    s = with_overrides(parse_scene(data), 40, 30)
    _, st = render(s, workers=1)
    assert st.reflected_rays == 0 and st.refracted_rays == 0
    assert 0 < st.shadow_rays <= st.camera_rays


def test_two_mirrors_at_90_degrees_never_exceed_the_path_count():
    # Between mirrors at θ a ray reflects at most ceil(180/θ) = 2 times
    # (docs/chapter-formulas.md §12), kr is the only secondary ray: reflected <= 2 per camera
    # ray, and raising the depth limit from 4 to 10 adds no ray at all.
    s4 = with_overrides(load_scene("mirrors-90-depth4"), 64, 48)
    _, st4 = render(s4, workers=1)
    _, st10 = render(with_overrides(s4, max_depth=10), workers=1)
    bounces = math.ceil(180 / 90)
    assert st4.refracted_rays == 0
    assert 0 < st4.reflected_rays <= bounces * st4.camera_rays
    assert st10.reflected_rays == st4.reflected_rays


def test_depth_one_traces_no_secondary_rays():
    _, st = render(with_overrides(load_scene("prism-depth1"), 32, 24), workers=1)
    assert st.reflected_rays == 0 and st.refracted_rays == 0


def test_area_light_casts_at_most_one_shadow_ray_per_point_per_lit_hit():
    s = with_overrides(load_scene("reference-sphere-light-5"), 24, 18)
    _, st = render(s, workers=1)
    assert 0 < st.shadow_rays <= 5 * (st.camera_rays + st.reflected_rays + st.refracted_rays)


@pytest.mark.parametrize("scene", ["reference-sphere-light-25", "prism-depth5", "grid"])
def test_shadow_ray_culling_changes_no_pixel(scene, monkeypatch):
    # Culling (cones that meet no object, convex solids that cannot shadow their own lit
    # points, solids a ray surely leaves once) must give the image of tracing every
    # shadow ray, with fewer rays.
    from reference_tracer.world import World

    data = tomllib.loads(scene_text("reference" if scene == "grid" else scene)[0])
    if scene == "grid":  # POV-Ray's centre-shaded grid: culling by the light's side
        data["lights"][-1] = {"type": "window", "center": [0, 0, 10], "axis1": [2, 0, 0],
                              "axis2": [0, 2, 0], "strategy": "grid", "grid": [4, 4]}
    if scene.startswith("prism"):  # give the prism scene an extended light
        data["lights"][-1] = {"type": "sphere", "center": [3, -5, 9], "radius": 1.5,
                              "samples": 9, "color": [0.8, 0.8, 0.8]}
    s = with_overrides(parse_scene(data), 48, 36)
    culled, st_culled = render(s, workers=1)
    monkeypatch.setattr(World, "occluder_masks",
                        lambda self, p, *a, **k: ([None] * len(self.shapes), None))
    full, st_full = render(s, workers=1)
    np.testing.assert_allclose(culled, full, rtol=1e-13, atol=1e-15)
    assert st_culled.shadow_rays < st_full.shadow_rays


def test_rays_below_min_weight_are_not_spawned():
    # A faint mirror (kr = 1e-6) cannot change a 16-bit pixel: with the default
    # min_weight (0.5/65535) its reflected rays are never traced; with 0 they are.
    data = tomllib.loads(scene_text("mirrors-90-depth4")[0])
    data["materials"]["mirror"]["kr"] = 1e-6
    _, st = render(with_overrides(parse_scene(data), 32, 24), workers=1)
    assert st.reflected_rays == 0
    data["image"]["min_weight"] = 0.0
    _, st0 = render(with_overrides(parse_scene(data), 32, 24), workers=1)
    assert st0.reflected_rays > 0
