"""``scene_gate.refuse_forbidden``, the peers' scene gate, and ``translate`` behind it,
against hostile scenes.

Mutations of valid scenes in the fields of the gate's geometric rules (a torus's radii, a
rectangle's edges, a window light's axes, every light's attenuation, the ``objects`` and
``lights`` arrays and their rows), on their own and mixed with the hostile fuzzer's
whole-scene edits (``tests/hostile/strategies.py``), must give one of two outcomes:
``None``, or a ``ValueError`` of one line that names the field; never another exception (a
peer's render would then be reported "crashed" by ``render_refuses_forbidden_scenes``, not
refusing).

And against the reference's loader (``reference_tracer.scene.parse_scene``; the tests may
import the tracer, ``optics_checks`` may not), on the same scenes read back from TOML as the
peers read them: where the loader accepts, the gate does not refuse; where it refuses, the
gate raises the same message. On the hostile fuzzer's scenes (:func:`hostile_scene`, also
``benchmarks/translate_hostile.py``), ``translate`` returns or skips (``Inexpressible``)
only a scene the loader accepts, and otherwise raises the loader's one-line
``ValueError``; never another exception. Derandomized, so the suite is deterministic; the
long runs are marked slow.
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest
import tomli_w
from hostile import strategies as hs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from optics_checks.adapters import scene_gate as tr
from optics_checks.adapters.scene_translation import Inexpressible, translate
from optics_checks.checks import render_caustics as rc
from reference_tracer.scene import parse_scene
from safe_io.read import parse_toml


def fuzz(n: int) -> settings:
    return settings(max_examples=n, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))


#: Scenes with every field the gate reads: a torus, rectangles, a window light, lights with
#: and without an attenuation.
BASES = ("all-shapes", "golden:torus_tangent", "golden:attenuation_general",
         "golden:area_grid_8", "builtin:mirrors-45-depth8", "builtin:reference-sphere-light-5")

#: A loader message about a field the gate reads (not an unknown key, not the coordinate
#: range ``objects[k].edge1 = … is over 1e+06 times the scene's scale``, which needs the
#: camera).
READ_FIELD = re.compile(
    r"(objects|lights) must be an array of tables"
    r"|(objects|lights)\[\d+\] must be a table"
    r"|(objects\[\d+\]\.(major_radius|minor_radius|edge1|edge2)"
    r"|lights\[\d+\]\.(attenuation|axis1|axis2)) (?!is not a known key)(?!= )")

#: The caustic check's scenes (a glass ball and a mirror cup), the ones with ``[photons]``.
CAUSTIC_SCENES = (rc.ball_scene(1.5, 0.3, 8, 1e-3, 100), rc.cup_scene())

#: What a refusal of the gate starts with: the table, field, row or array it names (a
#: section and its path, or an unknown top-level key), or the scene itself.
NAMES_A_FIELD = re.compile(r"the scene |(camera|image|shading|materials|objects|lights|photons)"
                           r"[.\[: ]|.+ is not a known key \(known: ")

LO, HI = tr.ATTENUATION_RANGE
#: Values at and just past each rule's edges, for coefficients, radii and components.
EDGE_VALUES = (LO, math.nextafter(LO, 0.0), HI, math.nextafter(HI, math.inf), 0.0, -0.0,
               -5e-324, 1e-30, 9.9e-31, 1e30, 1.1e30, 1.0, math.nextafter(1.0, 0.0))


def field_values(toml_only: bool) -> st.SearchStrategy:
    """Any value for a read field, biased toward the nasty ones (``None`` and tuples, which
    only a Python caller can pass, unless ``toml_only``)."""
    out = st.one_of(hs.hostile_values(), st.sampled_from(EDGE_VALUES),
                    st.lists(st.one_of(st.sampled_from(EDGE_VALUES), hs.numbers(),
                                       st.booleans()), min_size=3, max_size=3),
                    st.sampled_from([[[1], 0, 0], [True, 0, 0], ["1", 0, 0], [1, 0], True]))
    if toml_only:
        return out
    return st.one_of(out, st.none(), st.tuples(hs.numbers(), hs.numbers(), hs.numbers()))


def _read_paths(data: dict) -> list[tuple]:
    """Every path the gate reads in ``data``: fields, their components, then rows and
    arrays (last, so that the simplest draw edits a field, not a whole array)."""
    fields_, parts, rows_ = [], [], []
    for key, fields in (("objects", {"torus": ("major_radius", "minor_radius"),
                                     "rectangle": ("edge1", "edge2")}),
                        ("lights", {"window": ("axis1", "axis2")})):
        rows = data.get(key)
        rows_.append((key,))
        if not isinstance(rows, list):
            continue
        for k, row in enumerate(rows):
            rows_.append((key, k))
            if not isinstance(row, dict):
                continue
            kind = row.get("shape" if key == "objects" else "type")
            names = fields.get(kind, ()) if isinstance(kind, str) else ()
            for name in (*names, *(("attenuation",) if key == "lights" else ())):
                fields_.append((key, k, name))
                v = row.get(name)
                parts += [(key, k, name, i) for i in range(len(v))] if isinstance(v, list) else []
    return fields_ + parts + rows_


def _node(data, path):
    for p in path:
        data = data[p]
    return data


def _near_parallel(draw) -> tuple[list[float], list[float]]:
    """Two vectors whose relative cross product is near the 1e-12 threshold."""
    comp = st.floats(-10.0, 10.0, allow_nan=False).filter(lambda x: abs(x) > 1e-3)
    e1 = [draw(comp), draw(comp), 0.0]
    c = draw(comp)
    d = c * 10.0 ** draw(st.floats(-12.5, -11.5)) * draw(st.sampled_from([1.0, -1.0]))
    return e1, [c * e1[0] - d * e1[1], c * e1[1] + d * e1[0], 0.0]


@st.composite
def gate_edit(draw, data: dict, toml_only: bool) -> None:
    """One edit of ``data`` in place, in a field the gate reads (or, now and then, one of
    the hostile fuzzer's edits anywhere in the scene)."""
    kind = draw(st.sampled_from(["value", "edge", "value", "delete", "edge", "retype",
                                 "value", "anywhere"]))
    paths = _read_paths(data)
    if kind == "anywhere":
        draw(hs.mutation(data))
    elif kind == "retype":  # a sphere made a torus, a point light a window: fields missing
        rows = [p for p in paths if len(p) == 2]
        if rows:
            row = _node(data, draw(st.sampled_from(rows)))
            if isinstance(row, dict):
                if draw(st.booleans()):
                    row["shape" if "shape" in row else "type"] = draw(
                        st.sampled_from(["torus", "rectangle", "window"]))
                else:
                    row.pop("shape" if "shape" in row else "type", None)
    elif kind == "edge":  # at the edges of the rules themselves
        rows = [p for p in paths if len(p) == 3]
        if rows:
            path = draw(st.sampled_from(rows))
            row = _node(data, path[:2])
            if path[2] in ("edge1", "edge2", "axis1", "axis2"):
                a, b = ("edge1", "edge2") if path[2].startswith("edge") else ("axis1", "axis2")
                row[a], row[b] = _near_parallel(draw)
            elif path[2].endswith("radius"):
                major = draw(st.sampled_from([1.0, 1e-29, 3e29, 2.5]))
                row["major_radius"] = major
                row["minor_radius"] = draw(st.sampled_from(
                    [major, math.nextafter(major, 0.0), math.nextafter(major, math.inf)]))
            else:
                row["attenuation"] = draw(st.lists(st.sampled_from(EDGE_VALUES), min_size=3,
                                                   max_size=3))
    elif paths:
        path = draw(st.sampled_from(paths))
        if kind == "delete":
            parent = _node(data, path[:-1])
            if isinstance(parent, dict):
                parent.pop(path[-1], None)
            elif isinstance(parent, list) and path[-1] < len(parent):
                parent.pop(path[-1])
        else:
            parent = _node(data, path[:-1])
            if isinstance(parent, dict) or (isinstance(parent, list)
                                            and path[-1] < len(parent)):
                parent[path[-1]] = draw(field_values(toml_only))


@st.composite
def mutated(draw, toml_only: bool = True) -> dict:
    """A valid scene with one to four edits (:func:`gate_edit`); with ``toml_only`` written
    as TOML and read back as a peer's ``render`` reads it."""
    data = copy.deepcopy(hs.base_scene(draw(st.sampled_from(BASES))))
    for _ in range(draw(st.integers(1, 4))):
        draw(gate_edit(data, toml_only))
    if not toml_only:
        return data
    try:  # the parser of a peer's read_scene (optics_checks/scenes.py), on the text
        return parse_toml(tomli_w.dumps(data), "scene")
    except (TypeError, ValueError):  # not representable in TOML (e.g. a key "" nested)
        return copy.deepcopy(hs.base_scene("all-shapes"))


def gate(scene) -> str | None:
    """The gate's refusal message, ``None`` if it accepts; any other exception propagates."""
    try:
        tr.refuse_forbidden(scene)
    except ValueError as e:
        assert type(e) is ValueError, f"{type(e).__name__}: {e}"
        return str(e)
    return None


def loader(scene: dict) -> str | None:
    """The reference loader's refusal message, ``None`` if it accepts."""
    try:
        parse_scene(scene)
    except ValueError as e:
        return str(e)
    return None


def assert_clean_refusal(msg: str | None) -> None:
    if msg is not None:
        assert "\n" not in msg and "\r" not in msg and len(msg) <= 400, msg
        assert NAMES_A_FIELD.match(msg), msg


# The inputs that raised something else than a one-line ValueError naming the field before,
# and the loader's message for each (the gate now raises the same).

def _torus_rect_window() -> dict:
    return {"camera": {"position": [0, -5, 1], "look_at": [0, 0, 0]}, "materials": {"m": {}},
            "objects": [{"shape": "torus", "center": [0, 0, 0], "axis": [0, 0, 1],
                         "major_radius": 1.0, "minor_radius": 0.25, "material": "m"},
                        {"shape": "rectangle", "corner": [0, 0, 0], "edge1": [1, 0, 0],
                         "edge2": [0, 1, 0], "material": "m"}],
            "lights": [{"type": "point", "position": [0, 0, 5], "attenuation": [1, 0, 0]},
                       {"type": "window", "center": [0, 0, 5], "axis1": [1, 0, 0],
                        "axis2": [0, 1, 0]}]}


_DELETE = object()
#: (array, row, field, value): what used to escape, or was accepted where the loader refuses.
REGRESSIONS = [
    ("lights", 0, "attenuation", [[1], 0, 0]),       # TypeError (float of a list)
    ("lights", 0, "attenuation", "abc"),             # float('a'): a message naming no field
    ("lights", 0, "attenuation", True),              # TypeError (bool not iterable)
    ("lights", 0, "attenuation", 5),                 # TypeError
    ("lights", 0, "attenuation", {"a": 1}),          # float('a')
    ("lights", 0, "attenuation", [1, 0]),            # a different message
    ("lights", 0, "attenuation", [10**400, 0, 0]),   # OverflowError
    ("lights", 0, "attenuation", [True, 0, 0]),      # accepted (True as 1)
    ("lights", 0, "attenuation", ["1", 0, 0]),       # accepted (float('1'))
    ("lights", 0, "attenuation", [math.nan, 0, 0]),  # accepted
    ("lights", 0, "attenuation", [math.inf, 0, 0]),  # refused as out of range, not infinite
    ("objects", 0, "minor_radius", _DELETE),         # KeyError
    ("objects", 0, "major_radius", _DELETE),         # KeyError
    ("objects", 0, "minor_radius", [0.5]),           # TypeError
    ("objects", 0, "minor_radius", 10**400),         # OverflowError
    ("objects", 0, "minor_radius", "0.5"),           # accepted
    ("objects", 0, "minor_radius", True),            # refused as True >= 1.0
    ("objects", 0, "minor_radius", math.nan),        # refused as nan >= 1.0
    ("objects", 0, "minor_radius", -1.0),            # accepted
    ("objects", 1, "edge1", [1, 0]),                 # IndexError
    ("objects", 1, "edge1", [1, 0, 0, 0]),           # "too many values to unpack"
    ("objects", 1, "edge1", _DELETE),                # KeyError
    ("objects", 1, "edge1", 5),                      # TypeError
    ("objects", 1, "edge1", "abc"),                  # float('a')
    ("objects", 1, "edge1", [True, 0, 0]),           # accepted
    ("objects", 1, "edge1", [math.nan, 0, 0]),       # accepted
    ("objects", 1, "edge1", [1e300, 0, 0]),          # accepted
    ("objects", 1, "edge1", [1e-40, 0, 0]),          # accepted
    ("objects", 1, "edge1", [0, 0, 0]),              # refused as parallel, not zero
    ("lights", 1, "axis1", _DELETE),                 # refused as parallel, not missing
    ("lights", 1, "axis1", [1, 0]),                  # IndexError
    ("lights", 1, "axis1", 5),                       # TypeError
    ("lights", 1, "axis1", [[1], 0, 0]),             # TypeError
    ("lights", 1, "axis1", [math.inf, 0, 0]),        # refused as parallel, not infinite
    ("lights", 1, "axis1", [10**400, 0, 0]),         # OverflowError
    ("lights", None, None, "x"),                     # AttributeError
    ("lights", None, None, [5]),                     # TypeError
    ("lights", None, None, ["ab"]),                  # AttributeError
    ("objects", None, None, "x"),                    # AttributeError
    ("objects", None, None, [5]),                    # AttributeError
]


@pytest.mark.parametrize("where, row, key, value", REGRESSIONS,
                         ids=lambda v: repr(v)[:24] if v is not _DELETE else "deleted")
def test_a_malformed_read_field_is_refused_with_the_loaders_message(where, row, key, value):
    sc = _torus_rect_window()
    if row is None:
        sc[where] = value
    elif value is _DELETE:
        del sc[where][row][key]
    else:
        sc[where][row][key] = value
    expected = loader(sc)
    assert expected is not None and READ_FIELD.match(expected), expected
    assert gate(sc) == expected


def test_the_base_scenes_pass_and_a_scene_that_is_not_a_table_is_named():
    for name in BASES:
        assert gate(hs.base_scene(name)) is None, name
    assert gate(["objects"]) == "the scene must be a table (got list ['objects'])"


def test_objects_are_judged_before_lights_as_the_loader_reads_them():
    sc = _torus_rect_window()
    sc["lights"][0]["attenuation"] = [0, 0, 0]
    sc["objects"][0]["minor_radius"] = 1.0
    assert gate(sc) == loader(sc) == ("objects[0].minor_radius must be < major_radius "
                                      "(got 1.0 >= 1.0)")


def _never_another_exception(scene) -> None:
    assert_clean_refusal(gate(scene))


@fuzz(60)
@given(mutated(toml_only=False))
def test_the_gate_returns_none_or_one_line_value_error(scene):
    _never_another_exception(scene)


def _agrees_with_the_loader(scene: dict) -> None:
    got, expected = gate(scene), loader(scene)
    assert_clean_refusal(got)
    if expected is None:
        assert got is None, f"the loader accepts; the gate refused: {got}"
    else:
        assert got == expected


@fuzz(60)
@given(mutated())
def test_the_gate_refuses_where_the_loader_does_in_its_fields_and_only_there(scene):
    _agrees_with_the_loader(scene)


@pytest.mark.slow
@fuzz(2000)
@given(mutated(toml_only=False))
def test_the_gate_never_raises_another_exception_long_run(scene):
    _never_another_exception(scene)


@pytest.mark.slow
@fuzz(1500)
@given(mutated())
def test_the_gate_agrees_with_the_loader_long_run(scene):
    _agrees_with_the_loader(scene)


@st.composite
def hostile_scene(draw, sources: tuple[str, ...] = ("hostile", "gate")) -> dict:
    """A scene with the hostile fuzzer's edits (``"hostile"``:
    :func:`hostile.strategies.mutation`, one to four, anywhere, on every base scene; or
    ``"caustic"``: on the caustic check's scenes, which have a ``[photons]`` table) or this
    file's (``"gate"``: :func:`mutated`, mostly the fields of the gate's rules), one of
    ``sources`` drawn; read back from TOML as a peer reads it."""
    source = draw(st.sampled_from(sources))
    if source == "gate":
        return draw(mutated())
    if source == "caustic":  # the caustic check's scenes, with a [photons] table
        data = copy.deepcopy(draw(st.sampled_from(CAUSTIC_SCENES)))
    else:
        data = copy.deepcopy(hs.base_scene(draw(st.sampled_from((*hs.BASE_SCENES,
                                                                  "all-shapes")))))
    for _ in range(draw(st.integers(1, 4))):
        draw(hs.mutation(data))
    try:
        return parse_toml(tomli_w.dumps(data), "scene")
    except (TypeError, ValueError):  # not representable in TOML (e.g. a key "" nested)
        return copy.deepcopy(hs.base_scene("all-shapes"))


@fuzz(40)
@given(hostile_scene(("caustic",)))
def test_the_gate_agrees_with_the_loader_on_scenes_with_photons(scene):
    _agrees_with_the_loader(scene)


@pytest.mark.slow
@fuzz(800)
@given(hostile_scene(("caustic",)))
def test_the_gate_agrees_with_the_loader_on_scenes_with_photons_long_run(scene):
    _agrees_with_the_loader(scene)


def outcome(scene, physical: bool = False) -> tuple[str, str]:
    """``(kind, message)`` of ``translate(scene, 6, 4, physical)``: ``returned``,
    ``inexpressible``, ``value_error`` (one line) or the type of what else escaped."""
    try:
        translate(scene, 6, 4, physical)
    except Inexpressible as e:
        return "inexpressible", str(e)
    except ValueError as e:
        if type(e) is ValueError and "\n" not in str(e) and "\r" not in str(e):
            return "value_error", str(e)
        return type(e).__name__, str(e)
    except Exception as e:  # noqa: BLE001  (what escapes is the finding)
        return type(e).__name__, str(e)
    return "returned", ""


def _translate_refuses_what_the_loader_refuses(scene: dict, physical: bool) -> None:
    expected = loader(scene)
    kind, msg = outcome(scene, physical)
    if expected is None:
        assert kind in ("returned", "inexpressible"), f"the loader accepts; {kind}: {msg}"
    else:
        assert (kind, msg) == ("value_error", expected), (
            f"the loader refuses ({expected}); translate: {kind}: {msg}")


@fuzz(60)
@given(hostile_scene(), st.booleans())
def test_translate_skips_only_legal_scenes_and_refuses_the_others_as_the_loader(scene,
                                                                                physical):
    _translate_refuses_what_the_loader_refuses(scene, physical)


@pytest.mark.slow
@fuzz(1000)
@given(hostile_scene(), st.booleans())
def test_translate_refuses_as_the_loader_long_run(scene, physical):
    _translate_refuses_what_the_loader_refuses(scene, physical)


def test_a_malformed_section_translate_reads_is_the_loaders_refusal_not_a_crash():
    """The shapes of the crashes and skips of refused scenes found before the gate read
    every field (benchmarks/translate_hostile.py: a missing camera, a section not a table,
    a light without a type, a skip decided on a scene with an unknown key)."""
    cases = []
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    del sc["camera"]
    cases.append(sc)
    for section, value in (("camera", float("nan")), ("materials", "x"), ("image", [1]),
                           ("lights", [{"color": [1, 1, 1]}]), ("fog", True)):
        sc = copy.deepcopy(hs.base_scene("builtin:reference"))
        sc[section] = value
        cases.append(sc)
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    sc["image"]["sphere "] = 1
    cases.append(sc)
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    sc["camera"]["up"] = [10**400, 0, 0]
    cases.append(sc)
    sc = copy.deepcopy(hs.base_scene("all-shapes"))
    sc["objects"][2]["size"] = 0  # shown as the loader shows it, [0, 0, 0]
    cases.append(sc)
    for sc in cases:
        assert loader(sc) is not None
        for physical in (False, True):
            _translate_refuses_what_the_loader_refuses(sc, physical)


def test_translate_refuses_a_missing_camera_rather_than_skipping_or_crashing():
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    del sc["camera"]
    assert outcome(sc) == ("value_error", "camera.position is required")


def test_the_translate_property_sees_a_gate_that_misses_a_check(monkeypatch):
    """Negative control: a gate without its camera check lets ``translate`` crash on a
    missing camera (KeyError), and one without the unknown-key check lets it skip a scene
    the format refuses; the property fails on both."""
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    del sc["camera"]
    monkeypatch.setattr(tr, "_camera", lambda t: (np.zeros(3), np.ones(3)))
    assert outcome(sc)[0] == "KeyError"
    with pytest.raises(AssertionError):
        _translate_refuses_what_the_loader_refuses(sc, False)
    monkeypatch.undo()
    sc = copy.deepcopy(hs.base_scene("builtin:reference"))
    sc["image"]["sphere "] = 1
    monkeypatch.setattr(tr._Table, "finish", lambda self: None)
    assert outcome(sc)[0] == "inexpressible"
    with pytest.raises(AssertionError):
        _translate_refuses_what_the_loader_refuses(sc, False)


def test_the_properties_see_a_gate_that_misses_a_rule(monkeypatch):
    """Negative control: a gate that forgets the torus rule fails the differential on a
    horn torus, and one that lets ``float()`` raise fails the first property."""
    sc = _torus_rect_window()
    sc["objects"][0]["minor_radius"] = 1.0
    positive = tr._positive
    monkeypatch.setattr(tr, "_positive", lambda t, key: min(positive(t, key), 0.5)
                        if key == "minor_radius" else positive(t, key))
    with pytest.raises(AssertionError):
        _agrees_with_the_loader(sc)
    monkeypatch.setattr(tr, "_finite", lambda v, name: float(v))
    sc = _torus_rect_window()
    sc["objects"][1]["edge1"] = [10**400, 0, 0]
    with pytest.raises(OverflowError):
        _never_another_exception(sc)


def test_the_gates_restated_limits_and_choices_are_the_loaders():
    """The gate restates the loader's limits and choices by name: a limit changed or a
    shape, light, strategy or precision added in the tracer must be changed here too."""
    from reference_tracer import limits, precision, sampling, scene
    from reference_tracer.lights import LIGHTS
    from reference_tracer.photons import settings as photons
    from reference_tracer.shapes import SHAPES

    assert tr.SHAPE_KINDS == tuple(sorted(SHAPES))
    assert tr.LIGHT_KINDS == tuple(sorted(LIGHTS))
    assert (tr.STRATEGIES, tr.PRECISIONS) == (sampling.STRATEGIES, precision.NAMES)
    assert (tr.DEPTH_CONVENTIONS, tr.FILTER_MODES) == (scene.DEPTH_CONVENTIONS,
                                                       scene.FILTER_MODES)
    assert tr.MAGNITUDES == (limits.MIN_MAGNITUDE, limits.MAX_MAGNITUDE)
    assert tr.ATTENUATION_RANGE == (limits.MIN_ATTENUATION, limits.MAX_ATTENUATION)
    for name in ("MAX_COORDINATE_RATIO", "MIN_FOV_DEG", "MAX_FOV_DEG", "MIN_SPOT_ANGLE_DEG",
                 "MAX_COLOR", "MIN_IOR", "MAX_IOR", "MAX_EXPONENT", "MAX_LIGHT_POINTS",
                 "MAX_TOTAL_LIGHT_POINTS", "MAX_IMAGE_SIDE", "MAX_PIXELS", "MAX_OBJECTS",
                 "MAX_LIGHTS", "MAX_DEPTH", "MAX_SEED"):
        assert getattr(tr, name) == getattr(limits, name), name
    assert limits.MAX_TRANSPARENT_SOLIDS is None  # the one limit the gate does not restate
    assert (tr.MAX_PHOTON_COUNT, tr.MAX_GATHER, tr.MAX_BOUNCES) == (
        photons.MAX_COUNT, photons.MAX_GATHER, photons.MAX_BOUNCES)
