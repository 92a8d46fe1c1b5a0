"""Tiling and workers never change the image; camera conventions match POV-Ray's."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.camera import primary_rays
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import load_scene, parse_scene


def _glass_scene(scene_dict):
    scene_dict["materials"]["glass"] = {"color": [1, 1, 0.5], "kt": 0.7, "kr": 0.2, "ior": 1.5}
    scene_dict["objects"].append(
        {"shape": "sphere", "center": [1.5, -2, 1], "radius": 0.8, "material": "glass"})
    scene_dict["image"].update(width=48, height=36, max_depth=5)
    return parse_scene(scene_dict)


@pytest.mark.parametrize("n_pix, tile, workers", [(76800, 4096, 2), (100, 7, 3), (5, 1, 2),
                                                    (16384, 16384, 1), (1, 4096, 8)])
def test_tiles_cover_the_image_once_with_a_finer_tail(n_pix, tile, workers):
    from reference_tracer.render import _tiles

    tiles = _tiles(n_pix, tile, workers)
    assert tiles[0][0] == 0 and tiles[-1][1] == n_pix
    assert all(b0 == a1 for (_, b0), (a1, _) in zip(tiles, tiles[1:], strict=False))
    sizes = [b - a for a, b in tiles]
    assert max(sizes) <= tile and min(sizes) >= 1
    # the last workers·tile pixels go in half tiles
    tail = [b - a for a, b in tiles if n_pix - a <= workers * tile]
    assert all(s <= max(1, tile // 2) for s in tail)


@pytest.mark.slow
def test_image_is_bit_identical_for_any_workers_and_tiles(scene_dict):
    s = _glass_scene(scene_dict)
    ref, st1 = render(s, workers=1, tile_pixels=48 * 36)
    for workers, tile in [(2, 97), (2, 512), (1, 1)]:
        img, st = render(s, workers=workers, tile_pixels=tile)
        assert np.array_equal(img, ref), (workers, tile)
        assert st.total_rays == st1.total_rays


def test_same_scene_renders_bit_identically_twice(scene_dict):
    s = _glass_scene(scene_dict)
    assert np.array_equal(render(s, workers=2, tile_pixels=300)[0],
                          render(s, workers=2, tile_pixels=300)[0])


def test_centre_ray_points_at_look_at_and_fov_spans_pixel_edges(scene_dict):
    scene_dict["image"].update(width=4, height=2)
    cam = parse_scene(scene_dict).camera
    w, h = 3, 1  # odd sizes put a pixel centre on the optical axis
    _, d = primary_rays(cam, w, h, np.arange(w * h))
    view = (cam.look_at - cam.position) / np.linalg.norm(cam.look_at - cam.position)
    np.testing.assert_allclose(d[:, 1], view, atol=1e-15)
    # Pixel centres at x0 = ±1/3 of the half-width: tan(angle) = (1/3)·(W/H)/dl
    dl = (w / h) / (2 * np.tan(np.radians(cam.fov) / 2))
    cos_expected = dl / np.hypot(dl, w / h / 3)
    np.testing.assert_allclose(d[:, 0] @ view, cos_expected, rtol=1e-14)


def test_image_is_right_handed(scene_dict):
    # A ball at +x must appear in the right half of the image (docs/povray-semantics.md §1).
    scene_dict["objects"][1]["center"] = [2.5, 0, 1]
    scene_dict["objects"][1]["radius"] = 0.7
    scene_dict["image"].update(width=40, height=30)
    img, _ = render(parse_scene(scene_dict), workers=1)
    blue = img[:, :, 2] - img[:, :, 0]
    cols = np.nonzero(blue.max(axis=0) > 0.3)[0]
    assert cols.min() > 20


@pytest.mark.parametrize("name", ["prism-depth5", "mirrors-45-depth8", "reference-sphere-light-5"])
@pytest.mark.slow  # renders each scene twice
def test_generations_split_at_the_ray_cap_give_the_same_image(name, monkeypatch):
    # Memory is bounded by splitting generations over the cap by pixel ranges: each
    # pixel's sums are exact (pixel_sums.py), so a cap of 32 rays (above any one pixel's
    # rays in a generation of these scenes, 2^(depth-1) at most) renders the very same
    # bits. Below that, one pixel's rays are halved: same rays, the same exact sums.
    from reference_tracer import integrator
    from reference_tracer.scene import load_scene

    scene = with_overrides(load_scene(name), 24, 18)
    whole, st_whole = render(scene, workers=1)
    splits = []
    real_split = integrator.split
    monkeypatch.setattr(integrator, "split", lambda g: splits.append(g.size) or real_split(g))
    monkeypatch.setattr(integrator, "ray_cap", lambda scene, **kw: 32)
    capped, st_capped = render(scene, workers=1)
    assert splits and np.array_equal(whole, capped)
    assert st_whole.total_rays == st_capped.total_rays
    monkeypatch.setattr(integrator, "ray_cap", lambda scene, **kw: 1)
    one, st_one = render(scene, workers=1)
    assert np.array_equal(one, whole)
    assert st_one.total_rays == st_whole.total_rays


def test_ray_cap_follows_the_budget_and_the_scene():
    from reference_tracer.integrator import MEMORY_BUDGET, ray_cap
    from reference_tracer.scene import load_scene

    point, area = load_scene("reference"), load_scene("reference-sphere-light-100")
    assert ray_cap(point) > ray_cap(area) >= 1024  # 16 samples per hit cost more
    assert ray_cap(point, MEMORY_BUDGET // 2) < ray_cap(point)


def test_mixed_shininess_scene_is_bit_identical_under_any_tiling():
    # The prism and the floor have different Blinn exponents; a batch holding hits of
    # both once took pow for all and a batch of one kind exact squaring, so the bits
    # depended on the tiling.
    from reference_tracer.scene import load_scene

    scene = with_overrides(load_scene("prism-depth5"), 40, 30)
    assert len({o.material.n for o in scene.objects}) > 1
    whole, _ = render(scene, workers=1)
    for tiles in (7, 128):
        assert np.array_equal(render(scene, workers=1, tile_pixels=tiles)[0], whole)


@pytest.mark.parametrize("n", [0.5, 2.5])
def test_a_non_integer_shininess_is_bit_identical_under_any_tiling(n):
    # numpy's power with an array exponent takes a fast path for 0.5 (sqrt) when the
    # exponent is broadcast (a batch of one hit) and a SIMD pow otherwise (AVX-512: not
    # correctly rounded), so with n = 0.5 a one-pixel tiling once changed 24 values by an
    # ulp. The exponent is now always one broadcast value (docs/architecture.md).
    scene = parse_scene({
        "camera": {"position": [0, -6, 2], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 40},
        "image": {"width": 20, "height": 15},
        "materials": {"m": {"color": [0.8, 0.8, 0.8], "ks": 0.6, "n": n}},
        "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "m"}],
        "lights": [{"type": "point", "position": [3, -4, 5], "color": [1, 1, 1]}]})
    whole, _ = render(scene, workers=1)
    for tiles in (1, 2, 7):
        assert render(scene, workers=1, tile_pixels=tiles)[0].tobytes() == whole.tobytes()


def test_occlusion_certificates_do_not_change_an_image(monkeypatch):
    # Shape.occludes and Shape.clears only skip roots whose verdict they already know:
    # the soft-shadowed reference scene (torus self-shadows, shadow rays through the
    # tube and through its hole) renders the same bits without them
    from reference_tracer.shapes.base import Shape
    from reference_tracer.shapes.torus import Torus

    scene = with_overrides(load_scene("reference-sphere-light-25"), width=80, height=60)
    with_cert = render(scene, workers=1)[0]
    monkeypatch.setattr(Torus, "occludes", Shape.occludes)
    monkeypatch.setattr(Torus, "clears", Shape.clears)
    without = render(scene, workers=1)[0]
    assert np.array_equal(with_cert.view(np.uint64), without.view(np.uint64))


@pytest.mark.slow
@pytest.mark.parametrize("light", [
    {"type": "window", "center": [0, 0, 10], "axis1": [2, 0, 0], "axis2": [0, 2, 0],
     "strategy": "grid", "grid": [4, 4]},
    {"type": "sphere", "center": [0, 0, 10], "radius": 2, "samples": 20, "strategy": "fibonacci"},
])
def test_soft_shadows_are_bit_identical_under_any_tiling(light):
    # Per-pixel sums over light points and shadow rays must not depend on how many other
    # samples share the batch (numpy sums an axis pairwise when it is the only one left,
    # as in a one-pixel tile)
    import tomllib

    from reference_tracer.scene import scene_text

    data = tomllib.loads(scene_text("reference")[0])
    data["lights"][-1] = light
    scene = with_overrides(parse_scene(data), 24, 18)
    whole, _ = render(scene, workers=1)
    for tiles in (1, 7):
        assert np.array_equal(render(scene, workers=1, tile_pixels=tiles)[0], whole), tiles
