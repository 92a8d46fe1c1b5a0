"""Scene helpers, the camera model and the exactness of every check scene's POV-Ray export."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import scenes
from optics_checks.adapters.povray import PovrayAdapter
from optics_checks.checks import render_energy_bound, render_penumbra, render_spot, render_tir
from optics_checks.checks._imaging import View
from optics_checks.protocol import Subject
from optics_checks.registry import SkipCheck


def _load(sc, tmp_path, name="s"):
    from reference_tracer.scene import load_scene

    return load_scene(scenes.write_scene(tmp_path / f"{name}.toml", sc))


def test_every_check_scene_exports_to_povray_exactly_but_the_linear_spot(tmp_path):
    from reference_tracer.povray.export import ExportError, export_scene

    named = render_energy_bound.all_check_scenes(Subject(PovrayAdapter()))
    refused = {}
    for name, sc in named.items():
        try:
            assert export_scene(_load(sc, tmp_path, name)).exact
        except ExportError as exc:
            refused[name] = str(exc)
    assert set(refused) == {"spot_chapter_linear"}
    assert "linear spotlight profile" in refused["spot_chapter_linear"]


def test_adapter_skips_a_scene_it_cannot_export(tmp_path):
    from reference_tracer.povray.run import povray_available

    sc = render_spot.check_scenes(None)["spot_chapter_linear"]
    path = scenes.write_scene(tmp_path / "lin.toml", sc)
    with pytest.raises(SkipCheck, match="linear spotlight profile" if povray_available()
                       else "apt-get install"):
        PovrayAdapter().render(str(path), 32, 24)


def test_shading_table_round_trips(tmp_path):
    sc = scenes.scene(scenes.camera([0, 0, 5], [0, 0, 0], [0, 1, 0], 40), scenes.image(8, 6),
                      {"m": scenes.material(kd=1.0)}, [], [], filter_convention="surface")
    path = scenes.write_scene(tmp_path / "a.toml", sc)
    assert scenes.read_scene(path)["shading"] == {"filter": "surface"}
    assert _load(sc, tmp_path).filter_mode == "surface"


def test_scene_edits_for_the_controls():
    sc = render_tir.scene(1.66, "object")
    assert scenes.with_max_depth_change(sc, -1)["image"]["max_depth"] == render_tir.MAX_DEPTH - 1
    assert scenes.with_max_depth_change({"image": {}}, -10)["image"]["max_depth"] == 1
    lin = scenes.with_inverse_linear(scenes.scene(
        scenes.camera([0, 0, 5], [3, 4, 0], [0, 0, 1], 40), scenes.image(8, 6), {}, [],
        [scenes.point_light([0, 0, 0], [1, 1, 1], [1.0, 0.0, 0.5])]))
    assert lin["lights"][0]["attenuation"] == [1.0, 2.5, 0.0]  # equal at d_ref = 5
    top = scenes.with_inverse_linear(scenes.scene(  # render_oracle's range-end attenuation
        scenes.camera([0, 0, 5], [3, 4, 0], [0, 0, 1], 40), scenes.image(8, 6), {}, [],
        [scenes.point_light([0, 0, 0], [1, 1, 1], [1e12, 1e12, 1e12])]))
    assert top["lights"][0]["attenuation"] == [1e12, scenes.ATTENUATION_MAX, 0.0]  # legal
    from reference_tracer.limits import MAX_ATTENUATION

    assert scenes.ATTENUATION_MAX == MAX_ATTENUATION  # the documented limit, kept in step
    off = scenes.with_lights_off(render_tir.scene(1.3, "object"))
    assert all(li["color"] == [0.0, 0.0, 0.0] for li in off["lights"])


def test_brightness_bound():
    mats = {"a": scenes.material([1.0, 0.5, 0.2], ka=0.5, kd=0.8, ks=0.3)}
    lights = [scenes.point_light([0, 0, 1], [1, 1, 1], [0.5, 0, 1]),
              scenes.ambient_light([0.2, 0.2, 0.2])]
    sc = scenes.scene(scenes.camera([0, 0, 5], [0, 0, 0], [0, 1, 0], 40), scenes.image(8, 6),
                      mats, [], lights)
    # ka·P·amb + colour/C_const·(kd·P + ks), no continuation (w = 0)
    expect = [0.5 * p * 0.2 + 2.0 * (0.8 * p + 0.3) for p in (1.0, 0.5, 0.2)]
    assert scenes.brightness_bound(sc) == pytest.approx(expect)
    mirror = dict(sc, materials={**mats, "m": scenes.material(kr=1.0)})
    assert scenes.brightness_bound(mirror) == pytest.approx([6 * e for e in expect])  # depth 5


def test_view_projection_inverts_the_pixel_rays():
    v = View((0.3, -0.2, 4.0), (0.5, 0.4, 0.0), (0.0, 0.0, 1.0), 55.0)
    pts = v.floor_points(16, 12).reshape(-1, 3)
    cr = v.project(pts, 16, 12)
    cols, rows = np.meshgrid(np.arange(16), np.arange(12))
    assert np.allclose(cr[:, 0], cols.ravel()) and np.allclose(cr[:, 1], rows.ravel())


def test_view_rays_match_the_reference_camera():
    from reference_tracer.camera import primary_rays
    from reference_tracer.scene import Camera

    v = View((1.0, -2.0, 3.0), (0.0, 0.5, 0.2), (0.0, 0.0, 1.0), 70.0)
    cam = Camera(*(np.array(x, dtype=float) for x in (v.position, v.look_at, v.up)), v.fov)
    _, d = primary_rays(cam, 20, 10, np.arange(200))
    assert np.allclose(v.rays(20, 10).reshape(-1, 3), d.T, rtol=0, atol=1e-15)


def test_grid_weights_match_the_semantics_table():
    w = render_penumbra.grid_weights
    assert np.allclose(w(8), 1 / 8) and np.allclose(w(5) * 5, [.625, 1.25, 1.25, 1.25, .625])
    assert np.allclose(w(10) * 10, [.625, 1.25, 1.25, 1.25, .625] * 2)
    assert render_penumbra.stated_error((8, 2)) == pytest.approx(1 / 8)


def test_spot_profiles():
    c = np.cos(np.radians([0.0, 10.0, 24.9, 25.1]))
    lin = render_spot.profile("chapter", {"angle": 50.0, "c_max": 1.0, "c_min": 0.3}, c)
    assert lin[0] == 1.0 and lin[2] == pytest.approx(0.3, abs=0.01) and lin[3] == 0.0
    hard = render_spot.profile("povray", {"radius": 25.0, "falloff": 25.0, "tightness": 2}, c)
    assert hard[1] == pytest.approx(c[1] ** 2) and hard[3] == 0.0


def test_tir_prediction_crosses_at_the_critical_angle():
    for n in render_tir.INDICES:
        margin, _ = render_tir.predict_row(n)
        cols = render_tir._transition(margin)
        assert len(cols) == 1 and 5 < cols[0] < render_tir.W - 5
