"""The World built from a scene's plain-sphere block (bulk_objects.PlainSpheres) is the
World built object by object: the same bounds, tables, tree and stacks, bit for bit,
and the same images; a scene whose objects no longer match its block is built object
by object."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer.render import render
from reference_tracer.scene import parse_scene
from reference_tracer.world import World

BASE = {
    "camera": {"position": [0.0, -9.0, 6.0], "look_at": [0.0, 0.0, 0.0], "up": [0, 0, 1],
               "fov": 60},
    "image": {"width": 24, "height": 18, "max_depth": 3},
    "materials": {"m": {"color": [0.9, 0.4, 0.2]}, "mirror": {"kr": 0.5},
                  "glass": {"kt": 0.6, "ior": 1.3, "color": [0.8, 1.0, 0.9]}},
    "lights": [{"type": "point", "position": [3.0, -4.0, 8.0], "color": [1, 1, 1]}],
}
EXTRA = [{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "m"},
         {"shape": "box", "center": [0.5, 0.5, 0.5], "size": 1, "material": "mirror"}]


class TreeWorld(World):
    bvh_min_objects = 1


def _scene(spheres, extra_at, glass_every=0):
    objs = [{"shape": "sphere", "center": c, "radius": r,
             "material": "glass" if glass_every and i % glass_every == 0 else "m"}
            for i, (c, r) in enumerate(spheres)]
    for j, at in enumerate(extra_at):
        objs.insert(min(at, len(objs)), EXTRA[j])
    return parse_scene({**BASE, "objects": objs})


def _without_block(scene):
    return dataclasses.replace(scene, plain_spheres=None)


def _arrays(world: World) -> dict:
    t = world.table
    out = {f.name: getattr(t, f.name) for f in dataclasses.fields(t)}
    out["bounds"] = [None if b is None else (b[0].tobytes(), b[0].shape, b[1], type(b[1]))
                     for b in world.bounds]
    out["unbounded"], out["opaque"] = world.unbounded, world.opaque
    out["transparent"], out["certified"] = world.transparent, world.certified
    if world.tree is not None:
        tq = world.tree
        out.update(bound_c=tq.bound_c, bound_r=tq.bound_r, slots=tq.bvh.slots,
                   group=tq.stacks.group, pos=tq.stacks.pos,
                   stacks=[(type(m), {k: (v.tobytes(), v.shape, v.dtype) for k, v in a.items()})
                           for m, a in tq.stacks.stacks])
    return {k: (v.tobytes(), v.shape, v.dtype) if isinstance(v, np.ndarray) else v
            for k, v in out.items()}


coord = st.floats(-4.0, 4.0, allow_nan=False).map(lambda x: round(x, 3))
spheres = st.lists(st.tuples(st.tuples(coord, coord, st.floats(0.2, 2.0)).map(list),
                             st.sampled_from([0.25, 0.5, 1, 0.3])), min_size=1, max_size=40)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(spheres, st.lists(st.integers(0, 40), max_size=2), st.sampled_from([0, 3]),
       st.sampled_from([World, TreeWorld]))
def test_the_block_builds_the_same_world(spheres, extra_at, glass_every, world):
    scene = _scene(spheres, extra_at, glass_every)
    assert scene.plain_spheres is not None and scene.plain_spheres.index.size == len(spheres)
    fast, slow = world(scene), world(_without_block(scene))
    assert fast.plain is scene.plain_spheres and slow.plain is None
    assert (fast.tree is None) == (slow.tree is None) == (world is World and len(spheres) < 64)
    assert _arrays(fast) == _arrays(slow)


def test_the_block_holds_the_spheres_numbers_as_views():
    scene = _scene([([1.0, 2, 0.5], 0.5), ([-1, 0, 1], 2)], [1])
    block = scene.plain_spheres
    assert block.index.tolist() == [0, 2]
    for j, i in enumerate(block.index.tolist()):
        shape = scene.objects[i].shape
        assert shape is block.shapes[j]
        assert np.shares_memory(shape.centre, block.centres)
        assert shape.centre.shape == (3, 1) and shape.radius == block.radii[j]
        np.testing.assert_array_equal(shape.centre[:, 0], block.centres[j])


def test_objects_that_no_longer_match_the_block_are_read_one_by_one():
    scene = _scene([([1.0, 2, 0.5], 0.5), ([-1, 0, 1], 2), ([0, 1, 1], 1)], [0])
    fewer = dataclasses.replace(scene, objects=scene.objects[1:])
    assert not scene.plain_spheres.matches(fewer.objects)
    assert World(fewer).plain is None
    other = dataclasses.replace(scene, objects=[scene.objects[0], scene.objects[2],
                                                scene.objects[1], scene.objects[3]])
    assert not scene.plain_spheres.matches(other.objects)
    assert scene.plain_spheres.matches(scene.objects)


def test_a_float32_render_does_not_use_the_block():
    data = {**BASE, "image": {**BASE["image"], "precision": "float32"},
            "objects": [{"shape": "sphere", "center": [0, 0, 1], "radius": 1, "material": "m"}]}
    world = World(parse_scene(data))
    assert world.plain is None and world.shapes[0].centre.dtype == np.float32


@pytest.mark.parametrize("world", [World, TreeWorld])
def test_the_same_image_with_and_without_the_block(world):
    rng = np.random.default_rng(5)
    spheres = [([float(x), float(y), 0.4], 0.4) for x, y in rng.uniform(-4, 4, size=(80, 2))]
    scene = _scene(spheres, [0, 30], glass_every=7)
    a = render(scene, workers=1, world=world)[0]
    b = render(_without_block(scene), workers=1, world=world)[0]
    assert a.tobytes() == b.tobytes()
