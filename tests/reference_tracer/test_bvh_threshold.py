"""Where World switches from the linear scan to the BVH: later with an extended light,
whose shadow rays the scan culls per shading point (world.EXTENDED_LIGHT_FACTOR)."""

from __future__ import annotations

import pytest

from reference_tracer import integrator, world
from reference_tracer.scene import parse_scene
from reference_tracer.world import World

POINT = {"type": "point", "position": [2, -3, 9], "color": [1, 1, 1]}
SPHERE = {"type": "sphere", "center": [2, -3, 9], "radius": 1, "samples": 16,
          "strategy": "random", "seed": 1}


def _scene(n: int, light: dict):
    objs = [{"shape": "sphere", "center": [k, 0, 0], "radius": 0.5, "material": "m"}
            for k in range(n)]
    return parse_scene({
        "camera": {"position": [0, -12, 6], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 60},
        "image": {"width": 4, "height": 3}, "materials": {"m": {"color": [1, 1, 1]}},
        "objects": objs, "lights": [light]})


@pytest.mark.parametrize(("light", "factor"), [(POINT, 1), (SPHERE, world.EXTENDED_LIGHT_FACTOR)])
def test_the_tree_starts_at_the_lights_threshold(light, factor):
    n = World.bvh_min_objects * factor
    assert World.bvh_threshold(_scene(n, light)) == n
    below, at = World(_scene(n - 1, light)), World(_scene(n, light))
    assert below.tree is None and below.shadow_culling
    assert at.tree is not None and not at.shadow_culling


def test_the_ray_cap_counts_culling_masks_exactly_when_the_scan_is_used(monkeypatch):
    scene = _scene(World.bvh_min_objects, SPHERE)  # the scan: a mask byte per object per ray
    scan = integrator.Integrator(scene)
    assert scan.world.tree is None and scan.max_rays == integrator.ray_cap(scene)
    monkeypatch.setattr(World, "bvh_min_objects", 1)
    tree = integrator.Integrator(scene)
    assert tree.world.tree is not None
    assert tree.max_rays == integrator.ray_cap(scene, tree=True) > scan.max_rays  # no masks


def test_forcing_the_tree_still_forces_it(monkeypatch):
    monkeypatch.setattr(World, "bvh_min_objects", 0)
    assert World.bvh_threshold(_scene(3, SPHERE)) == 0
    assert World(_scene(3, SPHERE)).tree is not None
