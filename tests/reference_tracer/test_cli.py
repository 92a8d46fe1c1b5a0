"""The command line: exit codes, messages without tracebacks, no partial output."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from reference_tracer.cli import main
from reference_tracer.image import read_png

SCENE = """
[camera]
position = [0, -8, 5]
look_at = [0, 1, 0]
[image]
width = 16
height = 12
[materials.m]
color = [1, 0.5, 0.25]
[[objects]]
shape = "sphere"
center = [0, 0, 1]
radius = 1
material = "m"
[[lights]]
type = "point"
position = [3, -4, 8]
"""


@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(SCENE)
    return f


def test_render_writes_16bit_png_and_preview(tmp_path, scene_file, capsys):
    out, prev = tmp_path / "o.png", tmp_path / "p.png"
    assert main(["render", str(scene_file), "-o", str(out), "--preview", str(prev),
                 "--width", "20", "--height", "10"]) == 0
    img = read_png(out)
    assert img.shape == (10, 20, 3) and img.max() > 0
    assert prev.exists()
    text = capsys.readouterr().out
    assert "Camera rays" in text and "200" in text and "Rays per second" in text


def test_bad_scene_exits_2_with_field_and_no_output(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(SCENE.replace("radius = 1", "radius = -1"))
    out = tmp_path / "o.png"
    assert main(["render", str(f), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "objects[0].radius must be > 0 (got -1)" in err
    assert "Traceback" not in err
    assert not out.exists()


def test_missing_output_directory_exits_2(scene_file, tmp_path, capsys):
    assert main(["render", str(scene_file), "-o", str(tmp_path / "nope" / "o.png")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_bad_option_value_exits_2(scene_file):
    with pytest.raises(SystemExit) as e:
        main(["render", str(scene_file), "--width", "-3"])
    assert e.value.code == 2


def test_scenes_lists_reference(capsys):
    assert main(["scenes"]) == 0
    assert "reference" in capsys.readouterr().out


def test_console_script_runs_as_module(scene_file, tmp_path):
    out = tmp_path / "m.png"
    r = subprocess.run([sys.executable, "-m", "reference_tracer", "render", str(scene_file),
                        "-o", str(out), "-q"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert np.isfinite(read_png(out)).all()
    r = subprocess.run([sys.executable, "-m", "reference_tracer", "render", "no-such-scene"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "no-such-scene" in r.stderr


def test_output_png_has_ordinary_permissions(scene_file, tmp_path):
    import os
    import stat

    out = tmp_path / "perm.png"
    assert main(["render", str(scene_file), "-o", str(out), "-q"]) == 0
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~mask


def test_closed_pipe_is_not_an_error_message(tmp_path):
    # `reference-tracer scenes | head -1`: the reader leaves early
    r = subprocess.run(f"{sys.executable} -m reference_tracer scenes | head -1", shell=True,
                       capture_output=True, text=True, timeout=120)
    assert "error" not in r.stderr and r.stdout.count("\n") == 1


@pytest.mark.parametrize("scene, loaded", [("reference", False),
                                           ("reference-sphere-light-5", True)])
def test_a_render_imports_the_light_samplers_only_for_area_lights(tmp_path, scene, loaded):
    # model only what the scene needs: a point-light render never loads the samplers
    import json
    import subprocess
    import sys

    probe = ("import json, sys\nfrom reference_tracer.cli import main\n"
             f"main(['render', {scene!r}, '--width', '4', '--height', '3', '-q', "
             f"'-o', {str(tmp_path / 'x.png')!r}])\n"
             "print(json.dumps('reference_tracer.sampling' in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) is loaded
