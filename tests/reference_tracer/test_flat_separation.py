"""Flat shapes behind their plane (Shape.separated, shapes.base.clear_separated).

A hit whose every shadow segment starts on the light's side of a disc's or rectangle's
plane and heads away from it needs no test against that shape. The certificate must be
exact for the roots as computed: wherever it says "separated", the shape's roots put no
crossing in ``(0, t_max)`` for any shadow ray of that hit, and a render with it is the
render without it, bit for bit (docs/architecture.md, "Flat shapes behind their plane").
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer import shadows
from reference_tracer.object_tests import segment_hits
from reference_tracer.rays import shadow_end, spawn
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import parse_scene
from reference_tracer.shapes.base import plane_side
from reference_tracer.shapes.disk import Disk
from reference_tracer.shapes.rectangle import Rectangle
from reference_tracer.vec import column, normalize, unit_and_length

coord = st.floats(-4.0, 4.0, allow_nan=False, width=64)
vec3 = st.tuples(coord, coord, coord).filter(lambda v: sum(x * x for x in v) > 1e-6)


def _flat(kind: str, c, n, a, b):
    if kind == "disk":
        return Disk(c, n, 1.0 + abs(a[0]))
    e1 = np.cross(np.asarray(n, dtype=float), np.asarray(a, dtype=float))
    if np.linalg.norm(e1) < 1e-3:
        e1 = np.cross(np.asarray(n, dtype=float), [0.3, -0.7, 0.2])
    e2 = np.cross(np.asarray(n, dtype=float), e1)
    return Rectangle(np.asarray(c) - 0.5 * (e1 + e2), e1, e2 * (0.5 + abs(b[1])))


def _segments(shape, p, hit_normal, centre, radius, rng, k=64):
    """Shadow rays of one hit as the tracer makes them: directions and lengths from the
    hit point to points of the light's sphere (``unit_and_length``), the origin spawned
    once toward the light's side of the hit's own surface, segments cut by shadow_end."""
    u = normalize(rng.normal(size=(3, k)))
    q = centre + radius * u * rng.uniform(0.0, 1.0, size=k) ** (1 / 3)
    q[:, :8] = centre + radius * u[:, :8]  # on the sphere itself too
    wi, dist = unit_and_length(q - p)
    lit = hit_normal if float((hit_normal.T @ (centre - p))[0, 0]) >= 0 else -hit_normal
    o = spawn(p, hit_normal, lit, shape.magnitude())
    return np.repeat(o, k, axis=1), wi, dist * shadow_end(dist)


@pytest.mark.slow  # 300 examples, ~1.1 CPU-s; the quick loop keeps the fuzzer's coincident disc
# and the 8 renders with the certificate against without it, below
@settings(max_examples=300, deadline=None, derandomize=True)
@given(kind=st.sampled_from(["disk", "rectangle"]), c=vec3, n=vec3, a=vec3, b=vec3,
       light=vec3, radius=st.floats(0.0, 2.0), lift=st.sampled_from([0.0, 1e-300, 1e-12, 0.3]),
       on_plane=st.booleans(), seed=st.integers(0, 2**32 - 1))
def test_separated_is_certain_for_the_roots_as_computed(kind, c, n, a, b, light, radius, lift,
                                                      on_plane, seed):
    # The fast path's verdict (no crossing) equals the roots' verdict on every shadow ray
    # of every hit it certifies: hit points on the shape's own plane (a coincident disc),
    # just off it, or anywhere, with origins spawned as the tracer spawns them.
    rng = np.random.default_rng(seed)
    shape = _flat(kind, c, n, a, b)
    centre = column(light) * 3.0
    pts = rng.uniform(-4.0, 4.0, size=(3, 6))
    if on_plane:  # project onto the plane, then lift along the normal by `lift`
        pts = shape.refine(pts) + lift * rng.choice([-1.0, 1.0], size=6) * shape.n
    normals = normalize(rng.normal(size=(3, 6)))
    normals[:, :3] = np.broadcast_to(shape.n, (3, 3))  # a coincident shape's own normal
    for j in range(6):
        p, hn = pts[:, j : j + 1], normals[:, j : j + 1]
        o, wi, tm = _segments(shape, p, hn, centre, radius, rng)
        sep = shape.separated(o[:, :1], p, centre, radius)
        assert sep.dtype == bool and sep.shape == (1,)
        if sep[0]:
            assert not segment_hits(shape, False, o, wi, tm).any()


def test_separated_holds_on_a_coincident_disc_under_a_light_above():
    # The fuzzer's case: two identical ground discs; the hits on one see the other's
    # plane, which the spawned origin is above by 256 ulps, every ray going up.
    disk = Disk([0, 0, 0], [0, 0, 1], 4.0)
    centre = column([0.0, 0.0, 10.0])
    p = np.array([[-2.2, 3.27, 0.0], [-1.9, 0.96, 0.0], [0.0, 0.0, 0.0]])
    o = spawn(p, np.broadcast_to(disk.n, p.shape), np.broadcast_to(disk.n, p.shape),
              disk.magnitude())
    assert disk.separated(o, p, centre, 1.0).all()
    below = spawn(p, np.broadcast_to(disk.n, p.shape), -np.broadcast_to(disk.n, p.shape),
                  disk.magnitude())
    assert not disk.separated(below, p, centre, 1.0).any()  # origin under the plane
    assert not disk.separated(o, p, column([0.0, 0.0, 0.5]), 1.0).any()  # light straddles


def test_plane_side_needs_the_whole_light_beyond_its_margin():
    n = column([0.0, 0.0, 1.0])
    p = np.zeros((3, 1))
    assert plane_side(n, p, column([0.0, 0.0, 2.0]), 1.0)[0] == 1
    assert plane_side(n, p, column([0.0, 0.0, -2.0]), 1.0)[0] == -1
    assert plane_side(n, p, column([0.0, 0.0, 1.0 + 1e-12]), 1.0)[0] == 0
    assert plane_side(n, p, column([5.0, 0.0, 0.5]), 1.0)[0] == 0


FLAT_SCENE = """
[camera]
position = [4.5, -8, 5.5]
look_at = [0, 0.5, 1.2]
fov = 50
[image]
width = 6
height = 4
max_depth = 5
[materials.glass]
color = [0.9, 1.0, 0.95]
ka = 0
kd = 0
ks = 0.4
n = 60
kt = 1
ior = 1.66
[materials.disc]
ks = 0
[materials.blue]
color = [0.2, 0.3, 1]
[materials.mirror]
kr = 0.6
[[objects]]
shape = "disk"
center = [0, 0, 0]
normal = [0, 0, 1]
radius = 4
material = "disc"
[[objects]]
shape = "box"
center = [0, 0, 1.26]
size = [2, 1.4, 2.5]
material = "glass"
[[objects]]
shape = "sphere"
center = [-1.2, 3.5, 1]
radius = 1
material = "blue"
[[objects]]
shape = "torus"
center = [1.6, 3.2, 1.0]
axis = [0.4, -1, 0.6]
major_radius = 0.9
minor_radius = 0.3
material = "blue"
[[objects]]
shape = "disk"
center = [0, 0, 0]
normal = [0, 0, 1]
radius = 4
material = "disc"
[[objects]]
shape = "rectangle"
corner = [-3, 4, 0]
edge1 = [6, 0, 0]
edge2 = [0, 0.3, 3]
material = "mirror"
[[objects]]
shape = "disk"
center = [2.5, -1, 1.5]
normal = [0.3, 0.2, 1]
radius = 0.6
material = "blue"
[[lights]]
type = "ambient"
[[lights]]
type = "point"
position = [3, -5, 9]
color = [0.8, 0.8, 0.8]
"""

LIGHTS = {
    "sphere": {"type": "sphere", "center": [0, 0, 10], "radius": 1.0, "samples": 40},
    "low-sphere": {"type": "sphere", "center": [1, -2, 1.2], "radius": 0.8, "samples": 24},
    "grid": {"type": "window", "center": [0, 0, 10], "axis1": [2, 0, 0], "axis2": [0, 2, 0],
             "strategy": "grid", "grid": [4, 4]},
    "tube": {"type": "tube", "start": [-2, -2, 6], "end": [2, -1, 7], "samples": 12},
}


@pytest.mark.parametrize("light", sorted(LIGHTS))
@pytest.mark.parametrize("filter_mode", ["object", "surface"])
def test_a_render_with_the_certificate_is_the_render_without_it(light, filter_mode,
                                                                 monkeypatch):
    data = tomllib.loads(FLAT_SCENE)
    data["lights"].append(LIGHTS[light])
    data["shading"] = {"filter": filter_mode}
    scene = with_overrides(parse_scene(data), 24, 16)
    fast, st_fast = render(scene, workers=1)
    monkeypatch.setattr(shadows, "clear_separated", lambda *a: None)
    full, st_full = render(scene, workers=1)
    assert fast.tobytes() == full.tobytes()  # bit for bit
    assert st_fast.shadow_rays < st_full.shadow_rays
    assert st_fast.camera_rays == st_full.camera_rays


def test_float32_render_with_the_certificate_is_the_render_without_it(monkeypatch):
    data = tomllib.loads(FLAT_SCENE)
    data["lights"].append(LIGHTS["sphere"])
    data["image"]["precision"] = "float32"
    scene = with_overrides(parse_scene(data), 16, 12)
    fast, st_fast = render(scene, workers=1)
    monkeypatch.setattr(shadows, "clear_separated", lambda *a: None)
    full, st_full = render(scene, workers=1)
    assert fast.dtype == full.dtype and fast.tobytes() == full.tobytes()
    assert st_fast.shadow_rays < st_full.shadow_rays


def test_the_fuzzers_case_traces_almost_no_sphere_light_rays():
    # The scene test_scene_files shrank to (two coincident ground discs, a glass box,
    # 65,535 light points): every hit's cone is now certified, so no shadow ray of the
    # sphere light is traced at all, only the point light's.
    data = tomllib.loads(FLAT_SCENE)
    data["objects"] = data["objects"][:5]
    data["lights"].append(dict(LIGHTS["sphere"], samples=2048))
    _, st = render(with_overrides(parse_scene(data), 3, 2), workers=1)
    assert st.shadow_rays < 10
