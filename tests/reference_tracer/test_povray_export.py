"""The POV-Ray exporter: exact mappings, refusals naming the feature, --approximate."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import tomli_w

from reference_tracer.cli import main
from reference_tracer.povray import ExportError, export_scene
from reference_tracer.scene import parse_scene

NO_POVRAY = "POV-Ray not installed: run `sudo apt-get install -y povray`"
needs_povray = pytest.mark.skipif(shutil.which("povray") is None, reason=NO_POVRAY)


def exact(d: dict) -> dict:
    d["image"].update(min_weight=0, depth_convention="povray")
    d["shading"] = {"filter": "surface"}
    return d


def refused(d: dict) -> str:
    with pytest.raises(ExportError) as e:
        export_scene(parse_scene(d))
    notes = export_scene(parse_scene(d), approximate=True).notes
    assert notes, "--approximate must say what it approximated"
    return str(e.value)


def test_base_scene_is_exact(scene_dict):
    exp = export_scene(parse_scene(exact(scene_dict)))
    assert exp.exact
    sdl = exp.sdl
    assert "#version 3.7;" in sdl and "assumed_gamma 1.0" in sdl and "adc_bailout 0" in sdl
    assert "right <-1.3333333333333333, 0, 0>" in sdl and "sky <0, 0, 1>" in sdl
    assert "specular 0.5 roughness 0.05" in sdl  # n = 20 -> roughness 1/20
    assert "max_trace_level 3" in sdl


def test_transparent_material_undoes_povray_opacity(scene_dict):
    d = exact(scene_dict)
    d["materials"]["glass"] = {"color": [1, 0.5, 0.25], "kt": 0.75, "kr": 0.25, "ior": 1.5,
                               "ka": 0.1, "kd": 0.2}
    d["objects"].append({"shape": "sphere", "center": [2, 0, 1], "radius": 1,
                         "material": "glass"})
    sdl = export_scene(parse_scene(d)).sdl
    assert "rgbf <1, 0.5, 0.25, 0.75>" in sdl
    assert "ambient 0.4 diffuse 0.8" in sdl  # ka/(1-kt), kd/(1-kt)
    assert "interior { ior 1.5 }" in sdl


@pytest.mark.parametrize("att, fade", [([0.2, 0, 0.05], "fade_distance 2 fade_power 2"),
                                       ([0.5, 0.25, 0], "fade_distance 2 fade_power 1")])
def test_attenuation_as_fade(scene_dict, att, fade):
    d = exact(scene_dict)
    d["lights"][1]["attenuation"] = att
    sdl = export_scene(parse_scene(d)).sdl
    assert fade in sdl
    assert f"color rgb <{1 / (2 * att[0]):g}, " in sdl


def test_refuses_both_linear_and_quadratic_attenuation(scene_dict):
    d = exact(scene_dict)
    d["lights"][1]["attenuation"] = [1, 0.1, 0.01]
    assert "both C_lin and C_quad" in refused(d)


def test_refuses_linear_spotlight(scene_dict):
    d = exact(scene_dict)
    d["lights"][1] = {"type": "spot", "position": [0, 0, 6], "direction": [0, 0, -1],
                      "angle": 40, "c_max": 1, "c_min": 0}
    assert "linear spotlight profile" in refused(d)


def test_hard_edged_chapter_spot_is_exact(scene_dict):
    d = exact(scene_dict)
    d["lights"][1] = {"type": "spot", "position": [0, 0, 6], "direction": [0, 0, -1],
                      "angle": 40, "c_max": 0.5, "c_min": 0.5}
    exp = export_scene(parse_scene(d))
    assert exp.exact and "radius 20 falloff 20 tightness 0" in exp.sdl


def test_refuses_filter_once_per_object(scene_dict):
    d = exact(scene_dict)
    d["shading"]["filter"] = "object"
    d["materials"]["ball"]["kt"] = 0.5
    assert 'filter = "object"' in refused(d)


def test_refuses_plasticity_below_one(scene_dict):
    d = exact(scene_dict)
    d["materials"]["ball"]["plasticity"] = 0.5
    assert "plasticity" in refused(d)


def test_refuses_tir_weight_when_kr_plus_kt_is_not_one(scene_dict):
    d = exact(scene_dict)
    d["materials"]["ball"].update(kt=0.8, ior=1.5)
    assert "kr + kt" in refused(d)


def test_refuses_shadowless_light_with_highlights(scene_dict):
    d = exact(scene_dict)
    d["lights"].append({"type": "point", "position": [-3, -4, 8], "shadows": False})
    assert "shadowless light with highlights" in refused(d)


def test_all_shadowless_lights_use_no_shadow_objects(scene_dict):
    d = exact(scene_dict)
    d["lights"][1]["shadows"] = False
    exp = export_scene(parse_scene(d))
    assert exp.exact and exp.sdl.count("no_shadow") == 2 and "shadowless" not in exp.sdl


def test_refuses_nonzero_min_weight_with_reflection(scene_dict):
    d = exact(scene_dict)
    d["image"]["min_weight"] = 1e-3
    d["materials"]["ball"]["kr"] = 0.5
    assert "min_weight" in refused(d)


def test_approximate_marks_the_sdl(scene_dict):
    d = exact(scene_dict)
    d["lights"][1]["attenuation"] = [1, 0.1, 0.01]
    exp = export_scene(parse_scene(d), approximate=True)
    assert "APPROXIMATE export" in exp.sdl and "fade_power" in exp.sdl
    assert "both C_lin and C_quad: approximated by fade_distance" in exp.notes[0]


def test_grid_light_becomes_area_light(scene_dict):
    d = exact(scene_dict)
    d["lights"][1] = {"type": "window", "strategy": "grid", "grid": [10, 4],
                      "center": [0, -2, 6], "axis1": [2, 0, 0], "axis2": [0, 1, 0]}
    exp = export_scene(parse_scene(d))
    assert "area_light <2, 0, 0>, <0, 1, 0>, 10, 4" in exp.sdl


def test_multipoint_light_becomes_point_lights(scene_dict):
    d = exact(scene_dict)
    d["lights"][1] = {"type": "sphere", "center": [0, -2, 6], "radius": 0.5, "samples": 4,
                      "strategy": "fibonacci"}
    exp = export_scene(parse_scene(d))
    assert exp.exact and exp.sdl.count("color rgb <0.25, 0.25, 0.25>") == 4


def test_cli_refusal_is_one_line_exit_2_and_writes_nothing(tmp_path, scene_dict, capsys):
    import tomllib  # noqa: F401  (the scene file below is plain TOML)

    scene = tmp_path / "s.toml"
    scene.write_text(
        '[camera]\nposition=[0,-8,5]\nlook_at=[0,1,0]\n[image]\nwidth=8\nheight=6\n'
        '[materials.m]\ncolor=[1,1,1]\n[[objects]]\nshape="sphere"\ncenter=[0,0,1]\nradius=1\n'
        'material="m"\n[[lights]]\ntype="spot"\nposition=[0,0,5]\ndirection=[0,0,-1]\n'
        'angle=30\n')
    out = tmp_path / "o.png"
    assert main(["povray", str(scene), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "linear spotlight profile" in err
    assert not out.exists() and not (tmp_path / "o.pov").exists()


@needs_povray
def test_cli_renders_with_povray_and_matches_tracer(tmp_path, scene_dict):
    from reference_tracer.compare import compare
    from reference_tracer.image import quantize, read_png
    from reference_tracer.render import render

    d = exact(scene_dict)
    d["materials"]["glass"] = {"color": [1, 1, 0.5], "kt": 0.7, "kr": 0.3, "ior": 1.5,
                               "ka": 0.1, "kd": 0.2}
    d["objects"].append({"shape": "sphere", "center": [1.5, -2, 1.2], "radius": 0.8,
                         "material": "glass"})
    toml = tomli_w.dumps(d)
    (tmp_path / "s.toml").write_text(toml)
    out = tmp_path / "p.png"
    assert main(["povray", str(tmp_path / "s.toml"), "-o", str(out), "-q"]) == 0
    ours = quantize(render(parse_scene(d))[0]) / 65535.0
    assert compare(ours, read_png(out)).passed


def test_torus_matrix_maps_y_to_axis(scene_dict):
    d = exact(scene_dict)
    d["objects"].append({"shape": "torus", "center": [1, 2, 3], "axis": [0, 0, 1],
                         "major_radius": 1, "minor_radius": 0.25, "material": "ball"})
    sdl = export_scene(parse_scene(d)).sdl
    line = next(ln for ln in sdl.splitlines() if ln.startswith("torus"))
    m = np.array([float(x) for x in line.split("matrix <")[1].rstrip(" }>").split(",")])
    assert np.allclose(m[3:6], [0, 0, 1]) and np.allclose(m[9:], [1, 2, 3])
