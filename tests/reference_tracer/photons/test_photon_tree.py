"""The photon map's tree: the fixed-radius gather does not depend on its shape."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from reference_tracer.camera import primary_rays
from reference_tracer.photons.caustics import photon_map
from reference_tracer.photons.estimate import irradiance
from reference_tracer.scene import parse_scene
from reference_tracer.world import World

from .test_photons import ball


def _built_as(tree: cKDTree, **options) -> bool:
    """Whether ``tree`` orders its points as a tree built with ``options`` does."""
    return np.array_equal(tree.indices, cKDTree(tree.data, **options).indices)


def _map_and_screen(gather: int):
    scene = parse_scene(ball(count=40_000, radius=0.02, gather=gather))
    world = World(scene)
    img = scene.image
    o, d = primary_rays(scene.camera, img.width, img.height, np.arange(img.width * img.height))
    hits = world.intersect(o, d)
    return photon_map(world, scene), hits.point, hits.facing


def test_fixed_radius_irradiance_is_the_balanced_trees_to_the_bit() -> None:
    pm, points, facing = _map_and_screen(gather=0)
    assert _built_as(pm.tree, balanced_tree=False, compact_nodes=False)  # the cheaper one
    assert not _built_as(pm.tree)
    got = irradiance(pm, points, facing)
    assert np.count_nonzero(got) > got.size // 2  # a caustic is gathered, not an empty image
    pm.tree = cKDTree(pm.position)  # balanced and compact: scipy's default
    assert irradiance(pm, points, facing).tobytes() == got.tobytes()


def test_the_nearest_neighbour_gather_keeps_the_balanced_tree() -> None:
    pm, _, _ = _map_and_screen(gather=20)
    assert _built_as(pm.tree) and not _built_as(pm.tree, balanced_tree=False,
                                                compact_nodes=False)
