"""The tracer core stays readable (short functions in the integrator and the world, issue 15)
and a render loads only what its scene needs (issue 17)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import reference_tracer

PKG = Path(reference_tracer.__file__).parent
MAX_LINES = 60


@pytest.mark.parametrize("module", ["integrator.py", "world.py", "shadows.py", "hits.py"])
def test_no_function_over_60_lines(module):
    tree = ast.parse((PKG / module).read_text(encoding="utf-8"))
    long = {n.name: n.end_lineno - n.lineno + 1 for n in ast.walk(tree)
            if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)
            and n.end_lineno - n.lineno + 1 > MAX_LINES}
    assert not long, long



def test_every_kind_is_found_in_the_module_its_registry_names():
    # a lookup imports only the module named by the kind (Registry.module_of otherwise);
    # a kind declared elsewhere would still be found, by importing every module
    from reference_tracer.lights import LIGHTS
    from reference_tracer.shapes import SHAPES

    for registry in (SHAPES, LIGHTS):
        for kind, cls in registry.items():
            assert registry.module_of.get(kind, kind) == cls.__module__.rsplit(".", 1)[1], kind


def test_a_render_imports_only_its_scenes_shapes_and_lights(tmp_path):
    import json
    import subprocess
    import sys

    probe = ("import json, sys\nfrom reference_tracer.cli import main\n"
             f"main(['render', 'reference', '--width', '4', '--height', '3', '-q', "
             f"'-o', {str(tmp_path / 'x.png')!r}])\n"
             "print(json.dumps(sorted(m for m in sys.modules if m.startswith("
             "('reference_tracer.shapes.', 'reference_tracer.lights.')))))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    loaded = {m.rsplit(".", 1)[1] for m in json.loads(out.stdout.strip().splitlines()[-1])}
    # the reference scene: plane, box, cone, cylinder, torus, spheres; ambient + point
    assert loaded == {"base", "plane", "box", "cone", "cylinder", "torus", "sphere", "ambient",
                      "attenuation", "point"}
