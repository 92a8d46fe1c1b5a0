"""The cone's and cylinder's SDL exporter mutants 1035 and 1242 (``p.get("capped", True)``
read ``p.get("capped", False)``), classed equivalent in benchmarks/mutation.py's VERDICTS
(docs/function-checks.md §4, "Thirteenth stop: the POV-Ray exporters"): the exporter's
parameters are the scene loader's, ``{"shape": kind, **cls.read(table)}``, and ``read``
evaluates every declared field with its default, so ``capped`` is always present and the
``get`` default is never read. Here: every shape's loaded parameters hold every declared
field when the scene gives only the required ones, ``capped`` among them as True; the
cone's and cylinder's ``povray()`` read no default (a mapping whose ``get`` refuses a
missing key gives the same SDL); and the exported scene is the capped solid when
``capped`` is left out, an open one (``open``) only when it is false."""

from __future__ import annotations

import pytest

from reference_tracer.povray.export import SdlWriter, export_scene
from reference_tracer.scene import parse_scene
from reference_tracer.shapes import SHAPES

#: Each shape kind with its required fields only (no optional one given).
REQUIRED = {
    "plane": {"normal": [0, 0, 1]},
    "sphere": {"center": [0, 0, 0], "radius": 1},
    "box": {"center": [0, 0, 0], "size": 1},
    "disk": {"center": [0, 0, 0], "normal": [0, 0, 1], "radius": 1},
    "rectangle": {"corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0]},
    "cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 1},
    "cone": {"base": [0, 0, 0], "apex": [0, 0, 1], "radius": 1},
    "torus": {"center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 2, "minor_radius": 1},
    "half_cylinder": {"base": [0, 0, 0], "top": [0, 0, 1], "radius": 1,
                      "flat_normal": [1, 0, 0]},
}


def _scene(kind: str, **extra):
    obj = {"shape": kind, **REQUIRED[kind], **extra, "material": "m"}
    return parse_scene({"camera": {"position": [0, -5, 1], "look_at": [0, 0, 1]},
                        "materials": {"m": {"kd": 0.5}}, "objects": [obj]})


class _Strict(dict):
    """Parameters whose ``get`` refuses to fall back to its default."""

    def get(self, key, default=None):
        assert key in self, f"povray() read the default of {key!r}"
        return self[key]


def test_every_shape_is_sampled():
    assert set(REQUIRED) == set(SHAPES)


@pytest.mark.parametrize("kind", sorted(REQUIRED))
def test_loaded_parameters_hold_every_declared_field(kind):
    params = _scene(kind).objects[0].params
    assert set(params) == {"shape", *SHAPES[kind].fields}


@pytest.mark.parametrize("kind", ["cone", "cylinder"])
def test_the_exporter_reads_no_default_of_capped(kind):
    scene = _scene(kind)
    params = scene.objects[0].params
    assert params["capped"] is True
    sdl = SdlWriter(scene, False)
    assert SHAPES[kind].povray(_Strict(params), sdl) == SHAPES[kind].povray(params, sdl)
    left_out = export_scene(scene).sdl
    assert left_out == export_scene(_scene(kind, capped=True)).sdl
    assert " open" not in left_out and " open" in export_scene(_scene(kind, capped=False)).sdl


@pytest.mark.parametrize(("mid", "file"), [(1035, "shapes/cone.py"),
                                           (1242, "shapes/cylinder.py")])
def test_the_mutants_are_the_capped_default_and_classed_equivalent(mid, file):
    from benchmarks import mutation as M

    (m,) = [m for m in M.enumerate_mutants() if m.id == mid]
    assert (m.file, m.function, m.kind, m.before, m.after) == (
        file, "povray", "constant", "True", "False")
    assert 'p.get("capped", False)' in M.mutated_source(m).replace("'", '"')
    assert M.VERDICTS[m.key()][0] == "equivalent"
