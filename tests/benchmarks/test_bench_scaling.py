"""benchmarks/bench_scaling.py: its scene is the one documented, seeded, and within the caps."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks.bench_scaling import spheres_scene, write_scene
from reference_tracer import limits
from reference_tracer.scene import load_scene


def test_n_objects_a_plane_and_resting_spheres_seeded(tmp_path):
    data = spheres_scene(300)
    assert len(data["objects"]) == 300 and data["objects"][0]["shape"] == "plane"
    centres = np.array([o["center"] for o in data["objects"][1:]])
    assert np.all(centres[:, 2] == 0.5) and {o["radius"] for o in data["objects"][1:]} == {0.5}
    side = 2 * np.sqrt(300)
    assert np.all(np.abs(centres[:, :2]) <= side / 2)
    assert spheres_scene(300) == data and spheres_scene(301)["objects"][1] != data["objects"][1]
    toml, pov = write_scene(300, tmp_path)
    scene = load_scene(str(toml))
    assert len(scene.objects) == 300 and scene.image.max_depth == 3
    assert "sphere" in pov.read_text()


@pytest.mark.slow  # the largest scene of the benchmark
def test_the_largest_n_fits_the_caps(tmp_path):
    data = spheres_scene(limits.MAX_OBJECTS)
    assert len(data["objects"]) == limits.MAX_OBJECTS
    toml, _ = write_scene(1000, tmp_path)  # ~130 bytes an object: N = 100,000 fits the file cap
    assert toml.stat().st_size / 1000 * limits.MAX_OBJECTS < limits.MAX_SCENE_BYTES
