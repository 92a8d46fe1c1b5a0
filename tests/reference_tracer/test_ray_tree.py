"""The ray-tree bound (reference_tracer/ray_tree.py): an upper bound on the rays really
traced, tight enough to accept every shipped scene, and a refusal in well under a second
for the scene that used to run for days."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference_tracer import limits
from reference_tracer.fields import SceneError
from reference_tracer.ray_tree import check_ray_tree, tree_bound
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import builtin_scenes, load_scene, parse_scene

ROOT = Path(__file__).resolve().parents[2]


def nested(n: int, depth: int, kr: float, kt: float, *, filt: str = "object",
           min_weight: float | None = None, color: float = 1.0, size=(4, 3)) -> dict:
    """``n`` concentric glass spheres around the camera's target."""
    image = {"width": size[0], "height": size[1], "max_depth": depth}
    if min_weight is not None:
        image["min_weight"] = min_weight
    return {
        "camera": {"position": [0, -10, 0], "look_at": [0, 0, 0]},
        "image": image,
        "shading": {"filter": filt},
        "materials": {"glass": {"color": [color, color, 1.0], "kr": kr, "kt": kt,
                                "ior": 1.5}},
        "objects": [{"shape": "sphere", "center": [0, 0, 0],
                     "radius": 5.0 * (1 - k / (n + 1)), "material": "glass"}
                    for k in range(n)],
        "lights": [{"type": "point", "position": [5, -5, 5]}],
    }


@settings(max_examples=25, deadline=None, derandomize=True)
@given(n=st.integers(1, 6), depth=st.integers(1, 9),
       kr=st.sampled_from([0.0, 0.05, 0.3, 0.7, 1.0]),
       kt=st.sampled_from([0.0, 0.2, 0.5, 0.9, 1.0]),
       filt=st.sampled_from(["object", "surface"]),
       min_weight=st.sampled_from([None, 0.0, 1e-3, 0.05]),
       color=st.sampled_from([1.0, 0.5]))
def test_the_bound_holds_on_renders(n, depth, kr, kt, filt, min_weight, color):
    scene = parse_scene(nested(n, depth, kr, kt, filt=filt, min_weight=min_weight,
                               color=color, size=(3, 2)))
    _, stats = render(scene, workers=1)
    traced = stats.camera_rays + stats.reflected_rays + stats.refracted_rays
    assert traced <= tree_bound(scene) * stats.camera_rays


def test_the_bound_is_not_trivially_loose():
    """Nested spheres really branch: the bound is within 10x of what is traced (so a
    bound that said 2^depth for every scene would fail the acceptance test below)."""
    scene = parse_scene(nested(20, 12, 0.1, 0.9))
    _, stats = render(scene, workers=1)
    traced = stats.camera_rays + stats.reflected_rays + stats.refracted_rays
    assert tree_bound(scene) * stats.camera_rays < 10 * traced
    assert tree_bound(scene) < 2 ** 12 - 1  # the weights prune it


def test_chains_cost_their_depth():
    assert tree_bound(parse_scene(nested(3, 200, 0.0, 0.9))) == 200
    assert tree_bound(parse_scene(nested(3, 200, 0.9, 0.0))) == 200
    assert tree_bound(parse_scene(nested(3, 10, 0.5, 0.5, min_weight=0.0))) == 2 ** 10 - 1


def test_growing_weights_disable_pruning():
    """kr + kt > 1: total internal reflection moves kt onto the reflected ray, which can
    then outweigh its parent; only the depth bounds the tree."""
    assert tree_bound(parse_scene(nested(2, 12, 0.6, 0.6))) == 2 ** 12 - 1


def _golden_scenes():
    return sorted((ROOT / "golden" / "scenes").glob("*.toml"))


@pytest.mark.parametrize("name", builtin_scenes())
def test_every_builtin_scene_is_accepted(name):
    check_ray_tree(load_scene(name))


@pytest.mark.parametrize("path", _golden_scenes(), ids=lambda p: p.stem)
def test_every_golden_scene_is_accepted(path):
    check_ray_tree(load_scene(path))


def test_the_nested_glass_case_is_refused_at_once():
    """Issue 29: 200 nested glass spheres, kr and kt > 0, max_depth 256, 4x3 pixels ran
    for more than 90 s; now render() refuses it before tracing a ray."""
    scene = parse_scene(nested(200, 256, 0.1, 0.9))
    t0 = time.perf_counter()
    with pytest.raises(SceneError) as err:
        render(scene, workers=1)
    assert time.perf_counter() - t0 < 5.0
    msg = str(err.value)
    for field in ("image.max_depth = 256", "image.min_weight", "materials.glass",
                  f"{limits.MAX_TREE_RAYS_PER_PIXEL:,} rays per pixel"):
        assert field in msg, msg


def test_the_cap_counts_pixels():
    """The same tree is accepted at 4x3 and refused at a size where pixels × bound pass
    the cap."""
    scene = parse_scene(nested(3, 16, 0.5, 0.5, min_weight=0.0))
    per = tree_bound(scene)
    assert per == 2 ** 16 - 1 <= limits.MAX_TREE_RAYS_PER_PIXEL
    check_ray_tree(scene)
    big = with_overrides(scene, width=1 + limits.MAX_TREE_RAYS // per, height=1)
    with pytest.raises(SceneError, match=f"over the limit of {limits.MAX_TREE_RAYS:,} rays"):
        check_ray_tree(big)


def test_the_cap_per_pixel():
    """One pixel may not hide an exponential tree: depth 17 without pruning is refused at
    1x1, depth 16 accepted."""
    deep = with_overrides(parse_scene(nested(3, 17, 0.5, 0.5, min_weight=0.0)), width=1,
                          height=1)
    with pytest.raises(SceneError, match="rays per pixel"):
        check_ray_tree(deep)
    check_ray_tree(with_overrides(deep, max_depth=16))


def test_the_command_line_refuses_it_with_one_line(tmp_path):
    import tomli_w

    (tmp_path / "n.toml").write_text(tomli_w.dumps(nested(200, 256, 0.1, 0.9)))
    exe = Path(sys.executable).with_name("reference-tracer")
    p = subprocess.run([str(exe), "render", "n.toml"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2
    assert len(p.stderr.splitlines()) == 1 and "ray tree" in p.stderr
    assert sorted(x.name for x in tmp_path.iterdir()) == ["n.toml"]
