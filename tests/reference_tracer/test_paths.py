"""Single-ray path following: refraction through a slab, TIR in a half-cylinder, mirrors."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.paths import trace_path
from reference_tracer.scene import parse_scene

CAMERA = {"position": [0, -20, 0], "look_at": [0, 0, 0]}


def scene(objects, **materials):
    mats = {"glass": {"kt": 1.0, "ior": 1.5}, **materials}
    return parse_scene({"camera": CAMERA, "materials": mats, "objects": objects})


SLAB = scene([{"shape": "box", "center": [0, 0, 0], "size": [400, 400, 1], "material": "glass"}])
BLOCK = scene([{"shape": "half_cylinder", "base": [0, 0, -1], "top": [0, 0, 1], "radius": 5,
                "flat_normal": [0, 1, 0], "material": "glass"}])


@pytest.mark.parametrize("deg", [0.0, 20.0, 60.0, 85.0])
def test_slab_output_parallel_to_input(deg):
    a = np.radians(deg)
    d = np.array([np.sin(a), 0.0, -np.cos(a)])
    path = trace_path(SLAB, (0.0, 0.0, 5.0), d)
    assert [s.event for s in path] == ["refract", "refract", "escape"]
    assert (path[0].n1, path[0].n2, path[1].n1, path[1].n2) == (1.0, 1.5, 1.5, 1.0)
    np.testing.assert_allclose(path[-1].direction, d, atol=4e-16)
    # inside: Snell's law (docs/chapter-formulas.md §11), and the lateral shift
    # t·sin(θi − θr)/cos θr
    r = np.arcsin(np.sin(a) / 1.5)
    inner = path[1].direction
    np.testing.assert_allclose(np.arctan2(abs(inner[0]), abs(inner[2])), r, atol=1e-15)
    shift = np.sin(a - r) / np.cos(r)
    p_in, p_out = path[0].point, path[1].point
    along = np.dot(p_out - p_in, d)
    np.testing.assert_allclose(np.linalg.norm(p_out - p_in - along * d), shift, atol=1e-14)
    for s in path[:-1]:
        assert np.dot(s.normal, s.direction) <= 0.0  # normals face the ray


def test_tir_in_half_cylinder_beyond_the_critical_angle():
    a = np.radians(60.0)  # critical angle asin(1/1.5) = 41.8°
    d = np.array([np.sin(a), np.cos(a), 0.0])
    path = trace_path(BLOCK, -2.0 * d, d)  # starts inside the block, aims at the centre
    assert [s.event for s in path] == ["tir", "refract", "escape"]
    s0 = path[0]
    assert s0.tir and (s0.n1, s0.n2) == (1.5, 1.5)
    np.testing.assert_allclose(s0.point, 0.0, atol=1e-15)
    np.testing.assert_allclose(s0.normal, [0, -1, 0], atol=0)
    np.testing.assert_allclose(path[1].direction, [np.sin(a), -np.cos(a), 0.0], atol=1e-15)
    assert (path[1].n1, path[1].n2) == (1.5, 1.0)  # leaves through the curved face, radially
    np.testing.assert_allclose(path[2].direction, path[1].direction, atol=1e-15)


def test_below_the_critical_angle_it_refracts_out():
    a = np.radians(30.0)
    d = np.array([np.sin(a), np.cos(a), 0.0])
    path = trace_path(BLOCK, -2.0 * d, d)
    assert [s.event for s in path] == ["refract", "escape"] and not path[0].tir
    out = path[1].direction
    np.testing.assert_allclose(np.arcsin(abs(out[0])), np.arcsin(1.5 * np.sin(a)), atol=1e-15)


def test_mirror_absorber_and_segment_limit():
    s = scene([{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "m"}],
              m={"kr": 1.0})
    path = trace_path(s, (0, 0, 1), (1, 0, -1))
    assert [p.event for p in path] == ["reflect", "escape"]
    np.testing.assert_allclose(path[1].direction, np.array([1, 0, 1]) / np.sqrt(2), atol=1e-15)
    s = scene([{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "m"}],
              m={"kd": 0.8})
    assert [p.event for p in trace_path(s, (0, 0, 1), (0, 0, -1))] == ["absorb"]
    assert len(trace_path(SLAB, (0, 0, 5), (0, 0, -1), max_segments=1)) == 1
