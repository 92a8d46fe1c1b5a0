"""Photon mapping: the [photons] table, the map's flux bookkeeping, emission laws, determinism."""

from __future__ import annotations

import copy
import hashlib
import math

import numpy as np
import pytest

from optics_checks.checks import _ball_lens as lens
from reference_tracer import render
from reference_tracer.fields import SceneError
from reference_tracer.integrator import Integrator
from reference_tracer.photons.caustics import photon_map
from reference_tracer.photons.estimate import irradiance
from reference_tracer.scene import parse_scene
from reference_tracer.world import World


def ball(kr=1.0, kt=1.0, color=(1.0, 1.0, 1.0), fresnel=True, count=100_000, radius=0.01,
         gather=0, light=None) -> dict:
    """Glass ball at the origin, screen at z = 1.5, parallel light along +z."""
    photons = {"count": count, "targets": [0], "radius": radius, "fresnel": fresnel}
    if gather:
        photons["gather"] = gather
    return {
        "camera": {"position": [0, 0, 1.05], "look_at": [0, 0, 1.5], "up": [0, 1, 0], "fov": 60},
        "image": {"width": 24, "height": 24},
        "shading": {"filter": "surface"},
        "materials": {"glass": {"color": list(color), "ka": 0, "kd": 0, "ks": 0, "kr": kr,
                                "kt": kt, "ior": 1.5},
                      "screen": {"color": [1, 1, 1], "ka": 0, "kd": 1, "ks": 0}},
        "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"},
                    {"shape": "plane", "point": [0, 0, 1.5], "normal": [0, 0, -1],
                     "material": "screen"}],
        "lights": [light or {"type": "directional", "direction": [0, 0, 1]}],
        "photons": photons,
    }


def test_no_photons_table_no_map() -> None:
    sc = ball()
    del sc["photons"]
    scene = parse_scene(sc)
    assert scene.photons is None
    integ = Integrator(scene)
    assert integ.photons is None and integ.shadow_world is integ.world


@pytest.mark.parametrize(("change", "needle"), [
    (lambda p: p.pop("targets"), "photons.targets is required"),
    (lambda p: p.update(targets=[5]), "photons.targets[0] = 5 names no object"),
    (lambda p: p.update(targets=[1]), "objects[1] is unbounded"),
    (lambda p: p.update(targets=[0, 0]), "lists an object twice"),
    (lambda p: p.update(targets="0"), "must be a non-empty list"),
    (lambda p: p.update(count=0), "photons.count"),
    (lambda p: p.update(radius=-1.0), "photons.radius"),
    (lambda p: p.update(colour=1), "colour"),
])
def test_bad_photons_table(change, needle) -> None:
    sc = ball()
    change(sc["photons"])
    with pytest.raises(SceneError, match=None) as e:
        parse_scene(sc)
    assert needle in str(e.value)


def test_target_without_kr_or_kt_refused() -> None:
    with pytest.raises(SceneError, match="cannot cast a caustic"):
        parse_scene(ball(kr=0.0, kt=0.0))


def test_stored_flux_is_emitted_times_filter() -> None:
    """No Fresnel, kr = 0: every photon entering the ball leaves it once, so each stored
    photon carries its emitted power times the filter per surface crossing (S²); the
    photons stored are those whose exit direction points at the screen (near the rim the
    deviation 2(i − r) passes 90° and the photon leaves backward: the oracle's share)."""
    s = np.array([0.9, 0.7, 0.5])
    n = 40_000
    scene = parse_scene(ball(kr=0.0, color=tuple(s), fresnel=False, count=n))
    pm = photon_map(World(scene), scene)
    assert np.all(pm.bounces == 2)
    np.testing.assert_allclose(pm.emitted, math.pi, rtol=1e-8)  # E0 = 1 over the disc πR²
    np.testing.assert_allclose(pm.stored_flux(), pm.emitted / n * s * s * pm.size, rtol=1e-12)
    u = (np.arange(400_000) + 0.5) / 400_000
    forward = float(np.mean(np.isfinite(lens.landing(np.sqrt(u), 1.5, 1.5)[0])))
    assert 0.99 < forward < 1.0
    assert abs(pm.size / n - forward) < 4 * math.sqrt(forward * (1 - forward) / n)


@pytest.mark.slow  # a large photon map
def test_direct_path_flux_is_two_fresnel_transmissions() -> None:
    """With Fresnel: the two-refraction photons carry the disc-averaged T² (oracle 0.8355)."""
    n = 200_000
    scene = parse_scene(ball(count=n))
    pm = photon_map(World(scene), scene)
    direct = pm.power[pm.bounces == 2, 0]
    mean = direct.sum() / pm.emitted[0]
    sigma = math.sqrt(np.mean((direct / (pm.emitted[0] / n)) ** 2) / n)
    expected = lens.direct_transmittance(1.5)
    assert abs(mean - expected) < 4 * sigma, (mean, expected, sigma)
    assert abs(expected - 0.8355) < 5e-5


def test_same_seed_same_map_other_seed_other_map() -> None:
    sc = ball(count=5_000)
    a = photon_map(World(parse_scene(sc)), parse_scene(sc))
    b = photon_map(World(parse_scene(sc)), parse_scene(sc))
    assert np.array_equal(a.position, b.position) and np.array_equal(a.power, b.power)
    sc2 = copy.deepcopy(sc)
    sc2["photons"]["seed"] = 1
    c = photon_map(World(parse_scene(sc2)), parse_scene(sc2))
    assert not np.array_equal(a.position[:10], c.position[:10])


@pytest.mark.parametrize("gather", [0, 20])
def test_image_same_bits_under_any_tiling(gather) -> None:
    scene = parse_scene(ball(count=20_000, radius=0.02, gather=gather))
    one, _ = render(scene, workers=1)
    tiles, _ = render(scene, workers=1, tile_pixels=37)
    pooled, _ = render(scene, workers=2, tile_pixels=100)
    assert one.max() > 1.0  # a caustic is there
    assert np.array_equal(one, tiles) and np.array_equal(one, pooled)


def _mirror_scene(light: dict) -> dict:
    """A flat mirror above a floor, lit from above: the floor under the mirror gets the
    light's mirror image."""
    return {
        "camera": {"position": [0, -3, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 60},
        "image": {"width": 8, "height": 8},
        "materials": {"mirror": {"color": [1, 1, 1], "ka": 0, "kd": 0, "ks": 0, "kr": 1},
                      "floor": {"color": [1, 1, 1], "ka": 0, "kd": 1, "ks": 0}},
        "objects": [{"shape": "rectangle", "corner": [-1, -1, 2], "edge1": [2, 0, 0],
                     "edge2": [0, 2, 0], "material": "mirror"},
                    {"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
                     "material": "floor"}],
        "lights": [light],
        "photons": {"count": 400_000, "targets": [0], "radius": 0.3},
    }


@pytest.mark.parametrize("light", [
    {"type": "point", "position": [0.2, 0.1, 1.0]},
    {"type": "point", "position": [0.2, 0.1, 1.0], "attenuation": [0.5, 0.3, 0.2]},
    {"type": "spot", "position": [0.2, 0.1, 1.0], "direction": [0, 0, 1], "angle": 120.0,
     "c_max": 1.0, "c_min": 0.4},
])
def test_point_like_photons_match_the_image_source(light) -> None:
    """Under a mirror at z = 2, the floor sees the light's image at z' = 4 − z: the photon
    irradiance equals the direct term of that image source, C·F(ℓ)·profile·cos θ."""
    scene = parse_scene(_mirror_scene(light))
    pm = photon_map(World(scene), scene)
    pts = np.array([[0.0, 0.0, 0.0], [0.3, -0.2, 0.0], [-0.4, 0.3, 0.0]]).T
    e = irradiance(pm, pts, np.tile([[0.0], [0.0], [1.0]], (1, 3)))[0]
    src = np.array(light["position"], dtype=float)
    image = np.array([src[0], src[1], 4.0 - src[2]])
    v = image[:, None] - pts
    ell = np.linalg.norm(v, axis=0)
    cos_t = v[2] / ell
    c, lin, q = light.get("attenuation", [1.0, 0.0, 0.0])
    expected = cos_t / (c + lin * ell + q * ell * ell)
    if light["type"] == "spot":
        cos_a = cos_t  # the spot axis (0, 0, 1) is mirrored to (0, 0, −1): the same angle
        t = (1 - cos_a) / (1 - math.cos(math.radians(60.0)))
        expected = expected * ((1 - t) * 1.0 + t * 0.4)
    # 4σ of the k photons in each kernel (relative σ = 1/√k), plus 2 % for the curvature
    # of cos θ·F over the kernel of radius 0.3 (ℓ ≈ 3)
    k = np.array([len(x) for x in pm.tree.query_ball_point(pts.T, 0.3)])
    assert k.min() > 500
    np.testing.assert_allclose(e, expected, rtol=float(4 / np.sqrt(k.min()) + 0.02))


def test_photon_totals_are_bounded(monkeypatch) -> None:
    sc = ball(count=3_000_000)
    sc["lights"].append({"type": "directional", "direction": [0, 0, 1]})
    with pytest.raises(SceneError, match="over the limit of 4,000,000"):
        parse_scene(sc)
    from reference_tracer.photons import storage

    monkeypatch.setattr(storage, "MAX_STORED", 1000)
    scene = parse_scene(ball(count=5_000))
    with pytest.raises(SceneError, match="more than 1,000 photons stored"):
        photon_map(World(scene), scene)


def test_povray_export_of_photons_is_approximate_and_complete() -> None:
    from reference_tracer.povray.export import ExportError, export_scene

    sc = ball()
    sc["image"]["min_weight"] = 0.0
    scene = parse_scene(sc)
    with pytest.raises(ExportError, match=r"\[photons\]"):
        export_scene(scene)
    sdl = export_scene(scene, approximate=True).sdl
    assert "photons { spacing" in sdl and "photons { target reflection on refraction on }" in sdl
    assert "parallel" in sdl and "photons { refraction on reflection on } }" in sdl
    assert "reflection { 0, 1 fresnel on } conserve_energy" in sdl
    del sc["photons"]
    assert "photons" not in export_scene(parse_scene(sc), approximate=True).sdl


def _map_digest(pm) -> str:
    h = hashlib.sha256()
    for a in (pm.position, pm.direction, pm.power, pm.bounces, pm.emitted):
        h.update(str((a.dtype, a.shape)).encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


@pytest.mark.parametrize(("kwargs", "size", "digest"), [
    # 40,000 photons: generations of 80,000 are split in halves (tracing.MAX_BATCH)
    ({"count": 40_000}, 117_146,
     "1db36e3a578dc1b8c8e2cbaf0af3c371ee0023bbdb09aed54dd0a0262d4448e9"),
    ({"count": 4_000, "light": {"type": "point", "position": [0.3, -0.2, -4.0]}}, 10_337,
     "6357f96b5f33b6c93a54762b5a94f126f8c3a17e243d8eb74f16c3cb85571357"),
    ({"count": 4_000, "fresnel": False, "kr": 0.3, "kt": 0.6, "color": (1.0, 0.8, 0.6)},
     17_291, "5b851d23aeb9eb4fd21e406786d0cb75a1923d78a093e6548f52de98153382e7"),
], ids=["directional-split", "point", "filtered"])
def test_photon_map_digest(kwargs, size, digest) -> None:
    """The map's arrays (positions, directions, powers, bounces, emitted flux), bit for bit,
    as recorded before the tracer's structure-of-arrays rework (main at aff477b): a change
    of any photon's bits, or of their order, fails here. Re-record deliberately and say why
    (float64 bits of numpy on x86-64, as tests/test_image_hashes.py's strict digests)."""
    sc = parse_scene(ball(**kwargs))
    pm = photon_map(World(sc), sc)
    assert pm.size == size
    assert _map_digest(pm) == digest


def test_map_is_the_same_whatever_the_camera_size_and_gather() -> None:
    """A map is traced from the objects, lights, photon count, seed and weights only: the
    camera, the image size and the gather (radius, k) leave its arrays bit for bit the same
    (so tests/optics_checks/render/test_caustics.py may share it between such scenes)."""
    sc = ball(count=5_000, radius=0.01)
    other = copy.deepcopy(sc)
    other["camera"] = {"position": [0.1, 0.2, 0.9], "look_at": [0, 0, 1.5], "up": [1, 0, 0],
                       "fov": 25}
    other["image"] = {"width": 37, "height": 11}
    other["photons"] = {**other["photons"], "radius": 0.003, "gather": 7}
    a, b = (photon_map(World(parse_scene(s)), parse_scene(s)) for s in (sc, other))
    assert a.settings != b.settings
    assert _map_digest(a) == _map_digest(b) and a.size > 0
