"""Precision is a parameter: a float32 render computes in float32 from end to end."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer import precision
from reference_tracer.fields import SceneError
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import load_scene, parse_scene
from reference_tracer.shapes import SHAPES, build
from reference_tracer.world import World, _probe

#: One valid instance per registered shape kind (a new kind must add one here).
EXAMPLES = {
    "sphere": {"center": [0, 0, 0], "radius": 1.0},
    "plane": {"point": [0, 0, 0], "normal": [0, 0, 1]},
    "rectangle": {"corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0]},
    "box": {"center": [0, 0, 0], "size": [1, 2, 3]},
    "disk": {"center": [0, 0, 0], "normal": [0, 0, 1], "radius": 1.0},
    "cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 1.0},
    "cone": {"base": [0, 0, 0], "apex": [0, 0, 1], "radius": 1.0},
    "torus": {"center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 2.0,
              "minor_radius": 0.5},
    "half_cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 1.0,
                      "flat_normal": [1, 0, 0]},
}


@pytest.mark.parametrize("kind", sorted(SHAPES))
def test_every_registered_shape_computes_in_float32(kind):
    assert kind in EXAMPLES, f"add an example of shape {kind!r} to EXAMPLES"
    shape = precision.cast_attributes(build({"shape": kind, **EXAMPLES[kind]}), np.float32)
    _probe(shape, np.float32, kind)  # raises if any query returns float64
    o = np.array([[0.3, -0.2], [0.1, 0.4], [5.0, -6.0]], dtype=np.float32)
    d = np.array([[0.0, 0.0], [0.0, 0.0], [-1.0, 1.0]], dtype=np.float32)
    with np.errstate(all="ignore"):
        assert shape.roots(o, d).dtype == np.float32


def test_a_shape_left_in_float64_is_refused_by_name():
    class Leaky(SHAPES["sphere"]):
        def roots(self, o, d):
            return super().roots(o, d).astype(np.float64)

    with pytest.raises(TypeError, match=r"objects\[2\]: shape 'sphere' computes roots in float64"):
        _probe(precision.cast_attributes(Leaky([0, 0, 0], 1.0), np.float32), np.float32,
               "objects[2]")


def test_cast_is_identity_in_float64_and_deep_in_float32():
    s = build({"shape": "half_cylinder", **EXAMPLES["half_cylinder"]})
    assert precision.cast_attributes(s, np.float64) is s
    c = precision.cast_attributes(s, np.float32)
    parts = [v for v in vars(c).values() if hasattr(v, "__dict__")]
    assert parts and all(
        x.dtype == np.float32 for p in parts for x in vars(p).values() if isinstance(x, np.ndarray)
        and x.dtype.kind == "f")
    assert s.base.dtype == np.float64  # the original is untouched


def _small(name, **kw):
    return with_overrides(load_scene(name), 64, 48, **kw)


@pytest.mark.parametrize("name", ["reference", "prism-depth5", "reference-sphere-light-25"])
def test_float32_render_is_float32_close_to_float64_and_not_equal(name):
    a, _ = render(_small(name), workers=1)
    b, _ = render(_small(name, precision="float32"), workers=1)
    assert a.dtype == np.float64 and b.dtype == np.float32
    diff = np.abs(a - b)
    assert np.isfinite(b).all()
    assert np.median(diff) < 1e-5  # most pixels agree to float32 rounding
    assert diff.max() > 0  # it really ran in float32


def test_world_tables_follow_the_scene_precision():
    w = World(_small("prism-depth5", precision="float32"))
    assert w.dtype == np.float32 and w.table.kt.dtype == np.float32
    assert World(_small("prism-depth5")).table.kt.dtype == np.float64


def test_scene_precision_field_is_validated():
    data = {"camera": {"position": [0, -5, 1], "look_at": [0, 0, 0]},
            "image": {"precision": "float32"}}
    assert parse_scene(data).image.precision == "float32"
    data["image"]["precision"] = "float16"
    with pytest.raises(SceneError, match="image.precision"):
        parse_scene(data)


def test_cli_precision_flag(tmp_path):
    from reference_tracer.cli import main
    from reference_tracer.image import read_png

    out64, out32 = tmp_path / "a.png", tmp_path / "b.png"
    assert main(["render", "reference", "--width", "32", "--height", "24", "-q", "-o",
                 str(out64)]) == 0
    assert main(["render", "reference", "--width", "32", "--height", "24", "-q", "-o",
                 str(out32), "--precision", "float32"]) == 0
    a, b = read_png(out64), read_png(out32)
    assert a.shape == b.shape and not np.array_equal(a, b)
    assert np.median(np.abs(a - b)) <= 1 / 65535


def test_reference32_adapter_computes_in_float32():
    from optics_checks.adapters.reference import ReferenceAdapter
    from optics_checks.adapters.reference32 import Reference32Adapter

    v = np.array([[1.0, 2.0, 3.0], [1e-3, 1.0, 7.0]])
    a64, a32 = ReferenceAdapter().normalize(v), Reference32Adapter().normalize(v)
    assert a32.dtype == np.float64  # the protocol's
    assert np.array_equal(a32, a32.astype(np.float32))  # but float32 values
    assert 0 < np.abs(a64 - a32).max() < 1e-6
    assert Reference32Adapter().dtype == np.float32 and ReferenceAdapter().dtype == np.float64


@pytest.mark.parametrize("name", ["reference-sphere-light-5", "prism-depth7", "mirrors-30-depth10"])
def test_every_generation_of_a_float32_render_is_float32(name, monkeypatch):
    # secondary rays used to be spawned in float64 (np.where of two Python floats), so a
    # float32 render ran in float64 from its second generation on
    import reference_tracer.integrator as integrator
    from reference_tracer.render import render, with_overrides
    from reference_tracer.scene import load_scene

    seen = set()
    step = integrator.Integrator.step

    def spy(self, g, *args):
        seen.add((g.o.dtype, g.d.dtype, g.weight.dtype))
        return step(self, g, *args)

    monkeypatch.setattr(integrator.Integrator, "step", spy)
    render(with_overrides(load_scene(name), 24, 18, precision="float32"), workers=1)
    assert seen == {(np.dtype(np.float32),) * 3}
