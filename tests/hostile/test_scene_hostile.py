"""Hostile scene files: each class of the issue with a minimal input.

Every rejection is one :class:`SceneError` line naming the field; every accepted
degenerate scene renders to finite pixels without a warning.
"""

from __future__ import annotations

import copy
import os

import numpy as np
import pytest
import tomli_w

from reference_tracer import limits
from reference_tracer.fields import SceneError, one_line, show
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import load_scene, parse_scene

from .strategies import ALL_SHAPES_SCENE


def scene(**changes) -> dict:
    """The all-shapes scene with dotted-path changes (``objects.1.radius=...``)."""
    data = copy.deepcopy(ALL_SHAPES_SCENE)
    for path, value in changes.items():
        keys = [int(k) if k.isdigit() else k for k in path.split("__")]
        node = data
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return data


def rejected(tmp_path, data: bytes | str | dict) -> str:
    p = tmp_path / "s.toml"
    if isinstance(data, dict):
        data = tomli_w.dumps(data)
    p.write_bytes(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(SceneError) as e:
        load_scene(p)
    msg = str(e.value)
    assert "\n" not in msg and "\x1b" not in msg and len(msg) <= limits.MAX_MESSAGE
    return msg


def renders_finite(data: dict) -> np.ndarray:
    s = with_overrides(parse_scene(data), width=6, height=4)
    img, _ = render(s, workers=1)  # filterwarnings = error: a RuntimeWarning fails
    assert np.all(np.isfinite(img))
    return img


# Bytes and TOML ----------------------------------------------------------------------------

def test_not_utf8_names_the_byte_and_line(tmp_path):
    msg = rejected(tmp_path, b"[camera]\nfov = 60 # caf\xe9\n")
    assert "not UTF-8" in msg and "0xe9" in msg and "line 2" in msg


def test_integer_with_thousands_of_digits(tmp_path):
    msg = rejected(tmp_path, "[image]\nwidth = " + "9" * 5000 + "\n")
    assert "TOML value error" in msg and "digits" in msg


def test_integer_beyond_float_range_in_a_float_field(tmp_path):
    msg = rejected(tmp_path, scene(camera__fov=10**400))
    assert msg.startswith("camera.fov must be finite") and "digits" in msg


def test_integer_beyond_float_range_in_a_vector(tmp_path):
    msg = rejected(tmp_path, scene(objects__1__center=[10**309, 0, 0]))
    assert msg.startswith("objects[1].center must be finite")


@pytest.mark.parametrize("opener,closer", [("[", "]"), ("{a = ", "}")])
def test_deep_nesting_is_refused_before_parsing(tmp_path, opener, closer):
    n = 5000
    msg = rejected(tmp_path, "a = " + opener * n + "1" + closer * n + "\n")
    assert f"nested {n} deep" in msg


def test_nesting_inside_strings_and_comments_does_not_count(tmp_path):
    brackets = "[" * 40
    data = f'# {brackets}\nx = "{brackets}"\ny = \'{brackets}\'\n' + tomli_w.dumps(scene())
    msg = rejected(tmp_path, data)
    assert msg.startswith("x is not a known key (known: camera, image, lights,")


def test_large_file_is_rejected_before_parsing(tmp_path, monkeypatch):
    import tomllib

    def never(*a, **k):
        raise AssertionError("a file over the cap reached the parser")

    monkeypatch.setattr(tomllib, "loads", never)
    p = tmp_path / "big.toml"
    p.write_bytes(b"#" * (limits.MAX_SCENE_BYTES + 1))
    with pytest.raises(SceneError, match="over the limit"):
        load_scene(p)


@pytest.mark.parametrize("kind", ["fifo", "dev_zero", "dir"])
def test_non_regular_scene_files(tmp_path, kind):
    p = tmp_path / "s.toml"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "dir":
        p.mkdir()
    else:
        p = "/dev/zero"
    with pytest.raises(SceneError, match="not a regular file"):
        load_scene(p)


# Values that validate but would break the render ----------------------------------------

@pytest.mark.parametrize("path,value,message", [
    ("camera__fov", 5e-324, "camera.fov must be >= 0.001"),
    ("camera__fov", 179.5, "camera.fov must be <= 179"),
    ("lights__0__attenuation", [5e-324, 0, 0], "attenuation coefficients must each be 0 or"),
    ("lights__0__attenuation", [1e300, 0, 0], "attenuation coefficients must each be 0 or"),
    ("lights__2__angle", 1e-9, "lights[2].angle must be >= 0.001"),
    ("materials__glass__ior", 5e-324, "ior must be >= 0.001"),
    ("materials__m__kr", 2.0, "materials.m.kr must be <= 1"),
    ("materials__glass__color", [2, 1, 1], "kt times color must be <= 1"),
    ("lights__0__color", [1e300, 1, 1], "lights[0].color components must be <= 1e+06"),
    ("objects__1__center", [1e300, 0, 0], "at most 1e+30 in magnitude"),
    ("objects__1__center", [1e8, 0, 0], "is over 1e+06 times the scene's scale"),
    ("camera__position", [1e8, 0, 5], "camera.position = [100000000.0, 0.0, 5.0] is over 1e+06"),
    ("objects__1__radius", 5e-324, "at least 1e-30 in magnitude"),
    ("image__max_depth", 257, "image.max_depth must be <= 256"),
])
def test_values_outside_what_the_renderer_honours(tmp_path, path, value, message):
    data = scene(**{path: value})
    if path == "camera__position":
        data["camera"]["look_at"] = [1e8, 1, 5]
    assert message in rejected(tmp_path, data)


@pytest.mark.parametrize("path,value", [
    ("camera__fov", limits.MIN_FOV_DEG), ("camera__fov", limits.MAX_FOV_DEG),
    ("lights__0__attenuation", [0, 0, limits.MIN_ATTENUATION]),
    ("lights__0__attenuation", [limits.MAX_ATTENUATION, 0, 0]),
    ("lights__2__angle", limits.MIN_SPOT_ANGLE_DEG),
    ("materials__glass__ior", limits.MIN_IOR), ("materials__glass__ior", limits.MAX_IOR),
    ("lights__0__color", [limits.MAX_COLOR] * 3), ("materials__m__kd", limits.MAX_COLOR),
    ("objects__1__radius", 1e-30), ("objects__5__minor_radius", 1e-30),
    ("objects__0__normal", [1e-30, 0, 1]),
])
def test_values_at_the_documented_limits_render_finite(path, value):
    renders_finite(scene(**{path: value}))


def _glass_copies(n: int) -> dict:
    data = scene()
    data["objects"] = [o for o in data["objects"] if o["material"] != "glass"]
    data["objects"] += [copy.deepcopy(ALL_SHAPES_SCENE["objects"][1]) for _ in range(n)]
    data["camera"].update(position=[0, -3, 1], look_at=[0, 0, 1])  # looking through them
    return data


def test_coincident_transparent_solids_render_finite_or_are_refused(tmp_path):
    cap = limits.MAX_TRANSPARENT_SOLIDS
    if cap is None:  # the medium stack grows: any number renders
        renders_finite(_glass_copies(24))
        return
    renders_finite(_glass_copies(cap))
    assert f"more than {cap} closed transparent solids" in rejected(
        tmp_path, _glass_copies(cap + 1))


def test_nested_transparent_shells_render_finite():
    data = scene()
    data["objects"] = [o for o in data["objects"] if o["material"] != "glass"]
    n = limits.MAX_TRANSPARENT_SOLIDS or 24
    data["objects"] += [{"shape": "sphere", "center": [0, 0, 1], "radius": 0.05 * (k + 1),
                         "material": "glass"} for k in range(n)]
    data["camera"].update(position=[0, -3, 1], look_at=[0, 0, 1])
    renders_finite(data)


# Sizes -----------------------------------------------------------------------------------

@pytest.mark.parametrize("light", [
    {"type": "sphere", "center": [0, 0, 9], "radius": 1, "samples": (1 << 16) + 1},
    {"type": "window", "center": [0, 0, 9], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
     "strategy": "grid", "grid": [1 << 20, 1 << 20]},
    {"type": "tube", "start": [0, 0, 9], "end": [1, 0, 9], "samples": 10**12},
])
def test_light_point_caps_are_checked_before_allocating(tmp_path, light):
    import tracemalloc

    data = scene()
    data["lights"] = [light]
    tracemalloc.start()
    try:
        msg = rejected(tmp_path, data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert "limit of 65,536" in msg or "<= 65536" in msg
    assert peak < 8 << 20  # refused before any light point is allocated


def test_total_light_points_cap(tmp_path):
    data = scene()
    data["lights"] = [{"type": "sphere", "center": [0, 0, 9], "radius": 1,
                       "samples": 1 << 16}] * 5
    assert "light points in all, over the limit" in rejected(tmp_path, data)


def test_image_pixels_cap(tmp_path):
    msg = rejected(tmp_path, scene(image__width=16384, image__height=16384))
    assert "pixels is over the limit of 16,777,216" in msg


# Messages --------------------------------------------------------------------------------

def test_unknown_key_with_newline_and_ansi_cannot_fake_lines(tmp_path):
    data = scene()
    data["camera"]["x\nobjects[0].radius must be > 0\x1b[31m"] = 1
    msg = rejected(tmp_path, data)
    assert msg.startswith("camera.'x\\nobjects[0].radius must be > 0\\x1b[31m' is not a known")


def test_huge_vector_message_is_short(tmp_path):
    msg = rejected(tmp_path, scene(objects__1__center=[1.0] * 100_000))
    assert "100000 items" in msg and len(msg) < 200


def test_long_string_value_is_elided(tmp_path):
    msg = rejected(tmp_path, scene(objects__1__shape="s" * 100_000))
    assert " … " in msg and len(msg) < 300


def test_show_and_one_line():
    assert show("a\nb\x1b") == "'a\\nb\\x1b'"
    assert show(10**5000).startswith("<integer of about 500")
    assert one_line("x\r\ny", 100) == "x\\r\\ny"
    assert len(one_line("x" * 10_000)) <= limits.MAX_MESSAGE
    assert SceneError("two\nlines").args[0] == "two\\nlines"


@pytest.mark.slow
def test_object_and_light_counts_are_capped(tmp_path):
    data = scene()
    data["objects"] = [data["objects"][2]] * (limits.MAX_OBJECTS + 1)
    n = limits.MAX_OBJECTS
    assert f"{n + 1:,} objects, over the limit of {n:,}" in rejected(tmp_path, data)
    data = scene()
    data["lights"] = [data["lights"][0]] * (limits.MAX_LIGHTS + 1)
    assert "65 lights (ambient terms not counted), over the limit of 64" in rejected(tmp_path,
                                                                                     data)
