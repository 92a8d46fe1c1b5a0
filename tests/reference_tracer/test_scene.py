"""Scene validation: every error names its field; good scenes load."""

from __future__ import annotations

import copy
import math

import pytest

from reference_tracer.fields import SceneError
from reference_tracer.scene import builtin_scenes, load_scene, parse_scene

from ..conftest import base_scene


def _with(path: str, value):
    """The base scene with the value at a dotted path (list indices as integers) replaced;
    ``value=KeyError`` deletes the key."""
    d = copy.deepcopy(base_scene())
    keys = [int(k) if k.isdigit() else k for k in path.split(".")]
    node = d
    for k in keys[:-1]:
        node = node[k]
    if value is KeyError:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return d


def test_base_scene_loads():
    s = parse_scene(base_scene())
    assert len(s.objects) == 2 and len(s.lights) == 1
    assert list(s.ambient) == [1.0, 1.0, 1.0]


@pytest.mark.parametrize(
    "path, value, message",
    [
        ("objects.1.radius", -1.0, "objects[1].radius must be > 0 (got -1)"),
        ("objects.1.radius", 0, "objects[1].radius must be > 0 (got 0)"),
        ("objects.1.radius", "big", "objects[1].radius must be a number (got 'big')"),
        ("objects.1.radius", math.nan, "objects[1].radius must be finite (got nan)"),
        ("objects.1.center", [0, math.inf, 1], "objects[1].center must be finite"),
        ("objects.1.center", [0, 1], "objects[1].center must be a list of 3 numbers"),
        ("objects.1.radius", KeyError, "objects[1].radius is required"),
        ("objects.1.material", "glass", "objects[1].material names an unknown material 'glass'"),
        ("objects.1.shape", "blob", "objects[1].shape must be one of"),
        ("objects.1.colour", [1, 0, 0], "objects[1].colour is not a known key"),
        ("objects.0.normal", [0, 0, 0], "objects[0].normal must not be the zero vector"),
        ("camera.look_at", [0, -8, 5], "camera.look_at must differ from camera.position"),
        ("camera.up", [0, 9, -5], "camera.up must not be parallel to the view direction"),
        ("camera.fov", 180, "camera.fov must be <= 179"),
        ("camera.fov", 5e-324, "camera.fov must be >= 0.001"),
        ("camera.fov", True, "camera.fov must be a number (got True)"),
        ("image.width", 0, "image.width must be >= 1 (got 0)"),
        ("image.width", 32.5, "image.width must be an integer (got 32.5)"),
        ("image.max_depth", 0, "image.max_depth must be >= 1"),
        ("image.depth_convention", "pbrt", "image.depth_convention must be one of"),
        ("materials.ball.kt", 1.5, "materials.ball.kt must be <= 1 (got 1.5)"),
        ("materials.ball.color", [1, -0.1, 0], "materials.ball.color components must be >= 0"),
        ("materials.ball.ior", 0.0, "materials.ball.ior must be >= 0.001"),
        ("materials.ball.shininess", 3, "materials.ball.shininess is not a known key"),
        ("lights.1.type", "laser", "lights[1].type must be one of"),
        ("lights.1.attenuation", [0, 0, 0], "lights[1].attenuation must not be all zero"),
        ("lights.1.attenuation", [1, -1, 0], "lights[1].attenuation components must be >= 0"),
        ("lights.1.position", KeyError, "lights[1].position is required"),
        ("shading", {"filter": "pixel"}, "shading.filter must be one of"),
        ("extra", 1, "extra is not a known key"),
    ],
)
def test_scene_error_names_the_field(path, value, message):
    with pytest.raises(SceneError) as err:
        parse_scene(_with(path, value))
    assert message in str(err.value)


def test_toml_syntax_error_reports_line(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[camera]\nposition = [0, -8 5]\nlook_at = [0, 1, 0]\n")
    with pytest.raises(SceneError, match=r"TOML syntax error.*line 2"):
        load_scene(f)


def test_missing_scene_names_builtins():
    with pytest.raises(SceneError, match="neither a file nor a built-in scene"):
        load_scene("no-such-scene")


def test_every_builtin_scene_loads():
    names = builtin_scenes()
    assert "reference" in names
    for name in names:
        assert load_scene(name).objects, name


def test_reference_scene_is_the_chapters():
    s = load_scene("reference")
    assert list(s.camera.position) == [0, -8, 5] and list(s.camera.look_at) == [0, 1, 0]
    kinds = sorted(o.shape.kind for o in s.objects)
    assert kinds == ["box", "cone", "cylinder", "plane", "sphere", "sphere", "torus"]
    glass = [o.material for o in s.objects if o.material.kt > 0]
    assert len(glass) == 2
