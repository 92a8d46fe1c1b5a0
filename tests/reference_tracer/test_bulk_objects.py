"""The column-wise sphere path of parse_scene (bulk_objects.py) changes nothing a scene gives.

Every scene is parsed twice, with the fast path and with it switched off (every row
read per object by fields.Table): both must give the same objects, parameter for
parameter and bit for bit, or the same one-line error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference_tracer import bulk_objects, scene
from reference_tracer.fields import SceneError

BASE = {
    "camera": {"position": [0.0, -10.0, 4.0], "look_at": [0.0, 0.0, 0.0]},
    "image": {"width": 4, "height": 3},
    "materials": {"m": {"color": [0.9, 0.4, 0.2]}, "glass": {"kt": 0.5}},
}

GOOD = {"shape": "sphere", "center": [1.0, -2, 0.5], "radius": 0.5, "material": "m"}

#: one edit per entry: (key, value), or ("+key", value) to add, ("-key", None) to drop
BREAKS = [
    ("radius", 0.0), ("radius", -1.0), ("radius", 0), ("radius", math.nan),
    ("radius", math.inf), ("radius", True), ("radius", "1"), ("radius", 1e-31),
    ("radius", 1e31), ("radius", 2e7), ("radius", 10**400), ("radius", 3),
    ("center", [0.0, 0.0]), ("center", [0.0, 0.0, 0.0, 0.0]), ("center", (0.0, 1.0, 2.0)),
    ("center", [0.0, math.nan, 0.0]), ("center", [-math.inf, 0.0, 0.0]),
    ("center", [0.0, 0.0, False]), ("center", [1e-40, 0.0, 0.0]), ("center", [0, 0, 10**400]),
    ("center", [0.0, 2e7, 0.0]), ("center", [-1e31, 0.0, 0.0]), ("center", "0 0 0"),
    ("center", [0, 0, 0]), ("center", [9007199254740993, 0, 0]),
    ("material", "nope"), ("material", 3), ("material", "glass"), ("shape", "box"),
    ("shape", "Sphere"), ("+colour", [1, 1, 1]), ("-material", None), ("-radius", None),
    ("-center", None),
]


def _row(edits) -> dict:
    row = dict(GOOD)
    for key, value in edits:
        if key.startswith("+"):
            row[key[1:]] = value
        elif key.startswith("-"):
            row.pop(key[1:], None)
        else:
            row[key] = value
    return row


def _outcome(data: dict, fast: bool, monkeypatch):
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(scene, "plain_spheres", lambda rows, *a: bulk_objects.PlainSpheres())
        try:
            sc = scene.parse_scene(data)
        except SceneError as e:
            return "error", str(e)
    return "ok", [(o.index, o.material.name, type(o.shape).__name__,
                   {k: (v.tobytes(), v.dtype, v.shape) if isinstance(v, np.ndarray) else
                    (type(v), repr(v)) for k, v in o.params.items()},
                   {k: (v.tobytes(), v.dtype, v.shape) if isinstance(v, np.ndarray) else
                    (type(v), repr(v)) for k, v in vars(o.shape).items()})
                  for o in sc.objects]


rows = st.lists(st.lists(st.sampled_from(BREAKS), max_size=2).map(_row), max_size=8)


@pytest.mark.slow  # 300 hypothesis scenes, each loaded both ways
@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rows, st.sampled_from([None, {"shape": "plane", "normal": [0, 0, 1], "material": "m"},
                              {"shape": "box", "center": [0, 0, 0], "size": 1, "material": "m"}]),
       st.integers(0, 8))
def test_fast_and_per_object_paths_agree(monkeypatch, objs, other, at):
    objs = list(objs)
    if other is not None:
        objs.insert(min(at, len(objs)), other)
    data = {**BASE, "objects": objs}
    assert _outcome(data, True, monkeypatch) == _outcome(data, False, monkeypatch)


def test_plain_rows_take_the_fast_path_and_others_do_not():
    objs = [GOOD, _row([("radius", -1.0)]), _row([("+colour", 1)]), _row([("center", [0, 0, 2])])]
    got = bulk_objects.plain_spheres(objs, {"m": object()}, cap=1e6)
    assert got.index.tolist() == [0, 3]
    shape, params = got.shapes[1], got.params[1]
    assert params == {"shape": "sphere", "center": pytest.approx([0.0, 0.0, 2.0]), "radius": 0.5}
    assert shape.centre.shape == (3, 1) and shape.centre.dtype == np.float64


def test_an_integer_past_the_float_range_leaves_every_row_to_the_per_object_path():
    objs = [GOOD, _row([("radius", 10**400)])]
    assert bulk_objects.plain_spheres(objs, {"m": object()}, cap=1e6).index.size == 0
    with pytest.raises(SceneError, match=r"objects\[1\]\.radius must be finite"):
        scene.parse_scene({**BASE, "objects": objs})


def test_the_first_error_is_the_first_bad_rows_even_after_many_plain_rows():
    objs = [dict(GOOD, center=[float(i), 0.0, 0.5]) for i in range(500)]
    objs[321] = _row([("center", [0.0, math.nan, 0.0])])
    objs[400] = _row([("radius", -2.0)])
    with pytest.raises(SceneError, match=r"^objects\[321\]\.center must be finite"):
        scene.parse_scene({**BASE, "objects": objs})
