import tomllib

from optics_checks.scenes import (
    filter_ball,
    lit_floor_scene,
    point_light,
    to_toml,
    two_mirror_scene,
)


def test_scenes_are_valid_toml_with_the_expected_tables():
    scene = two_mirror_scene(60, 30, 10)
    data = tomllib.loads(to_toml(scene))
    assert data["camera"]["fov"] == 90.0
    assert [o["shape"] for o in data["objects"]] == ["plane", "plane", "sphere"]
    assert data["materials"]["mirror"]["kr"] == 1.0
    assert data["lights"] == [{"type": "ambient", "color": [1.0, 1.0, 1.0]}]


def test_lit_floor_scene_with_filter_and_attenuation():
    ball, mat = filter_ball([0, 0, 1], 0.5, [1, 0.5, 0.5])
    scene = lit_floor_scene([point_light([0, 0, 3], [1, 1, 1], [1, 0.1, 0.01])], [ball], mat)
    data = tomllib.loads(to_toml(scene))
    assert data["lights"][0]["attenuation"] == [1, 0.1, 0.01]
    assert data["materials"]["filter"]["ior"] == 1.0
