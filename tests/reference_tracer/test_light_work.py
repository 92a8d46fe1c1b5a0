"""The light-work bound (ray_tree.check_light_work): pixels × ray-tree bound × light points,
refused past MAX_LIGHT_WORK_PER_PIXEL or MAX_LIGHT_WORK before a ray is traced, with every
shipped, golden and measured scene still accepted (docs/scene-format.md, "Limits of the
work")."""

from __future__ import annotations

import copy
import subprocess
import sys
import time
from pathlib import Path

import pytest

from reference_tracer import limits
from reference_tracer.fields import SceneError
from reference_tracer.ray_tree import check_light_work, check_ray_tree, light_points, tree_bound
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import builtin_scenes, load_scene, parse_scene

ROOT = Path(__file__).resolve().parents[2]

FUZZ_CASE = {
    "camera": {"position": [4.5, -8, 5.5], "look_at": [0, 0.5, 1.2], "fov": 50},
    "image": {"width": 3, "height": 2, "max_depth": 5},
    "materials": {"glass": {"color": [0.9, 1.0, 0.95], "ka": 0, "kd": 0, "ks": 0.4, "n": 60,
                            "kt": 1, "ior": 1.66},
                  "disc": {"ks": 0}},
    "objects": [{"shape": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 4,
                 "material": "disc"},
                {"shape": "box", "center": [0, 0, 1.26], "size": [2, 1.4, 2.5],
                 "material": "glass"},
                {"shape": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 4,
                 "material": "disc"}],
    "lights": [{"type": "ambient"}, {"type": "point", "position": [3, -5, 9]},
               {"type": "sphere", "center": [0, 0, 10], "radius": 1.0, "samples": 65535}],
}


def _scene(**image) -> dict:
    data = copy.deepcopy(FUZZ_CASE)
    data["image"].update(image)
    return data


@pytest.mark.parametrize("name", builtin_scenes())
def test_every_builtin_scene_is_accepted_up_to_full_hd(name):
    scene = load_scene(name)
    check_light_work(scene)
    check_light_work(with_overrides(scene, width=1920, height=1080))


@pytest.mark.parametrize("path", sorted((ROOT / "golden" / "scenes").glob("*.toml")),
                         ids=lambda p: p.stem)
def test_every_golden_scene_is_accepted(path):
    check_light_work(load_scene(path))


def test_the_memory_measurements_are_accepted():
    # tests/hostile/memory_probe.py: each light case at 8x6, the point light at 4096x4096
    sys.path.insert(0, str(ROOT / "tests"))
    from hostile.memory_probe import CASES
    from hostile.strategies import ALL_SHAPES_SCENE

    for case, lights in CASES.items():
        data = copy.deepcopy(ALL_SHAPES_SCENE)
        data["lights"] = lights
        size = (4096, 4096) if case == "point" else (8, 6)
        data["image"].update(width=size[0], height=size[1])
        check_ray_tree(parse_scene(data))


def test_the_fuzzers_case_is_accepted_and_its_deep_or_large_versions_refused():
    scene = parse_scene(_scene())
    assert light_points(scene) == 65536 and tree_bound(scene) == 5
    assert check_light_work(scene) == 6 * 5 * 65536
    with pytest.raises(SceneError) as err:
        check_ray_tree(with_overrides(scene, max_depth=256))
    msg = str(err.value)
    for part in ("256 rays per pixel × 65,536 light points", "image.max_depth = 256",
                 f"over the limit of {limits.MAX_LIGHT_WORK_PER_PIXEL:,}", "samples"):
        assert part in msg, msg
    with pytest.raises(SceneError, match=f"over the limit of {limits.MAX_LIGHT_WORK:,}"):
        check_ray_tree(with_overrides(scene, width=4096, height=4096))


def test_the_caps_are_inclusive():
    # a chain of depth 64 under 65,536 points is exactly the per-pixel cap
    data = _scene(max_depth=64, width=1, height=1)
    data["lights"] = [{"type": "sphere", "center": [0, 0, 10], "radius": 1.0,
                       "samples": 65536}]
    scene = parse_scene(data)
    assert tree_bound(scene) * light_points(scene) == limits.MAX_LIGHT_WORK_PER_PIXEL
    check_light_work(scene)
    data["lights"].append({"type": "point", "position": [3, -5, 9], "shadows": False})
    with pytest.raises(SceneError, match="a pixel, over the limit"):  # shadowless counts too
        check_light_work(parse_scene(data))
    # the total: 2^38 / 2^22 = 65,536 pixels at the per-pixel cap
    check_light_work(with_overrides(scene, width=256, height=256))
    with pytest.raises(SceneError, match="pixels = .* over the limit"):
        check_light_work(with_overrides(scene, width=257, height=256))


def test_render_refuses_before_tracing_a_ray():
    scene = parse_scene(_scene(max_depth=256))
    t0 = time.process_time()
    with pytest.raises(SceneError, match="light points"):
        render(scene, workers=1)
    assert time.process_time() - t0 < 5.0


def test_the_command_line_refuses_it_with_one_line(tmp_path):
    import tomli_w

    (tmp_path / "deep.toml").write_text(tomli_w.dumps(_scene(max_depth=256)))
    exe = Path(sys.executable).with_name("reference-tracer")
    p = subprocess.run([str(exe), "render", "deep.toml"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    assert len(p.stderr.splitlines()) == 1 and "light points" in p.stderr
    assert "image.max_depth" in p.stderr and "samples" in p.stderr
    assert sorted(x.name for x in tmp_path.iterdir()) == ["deep.toml"]

