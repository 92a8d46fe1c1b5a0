"""Hypothesis strategies for hostile input: scene files, command lines and lab CSVs.

Two families, for each kind of input:

* **mutations** of valid inputs (a built-in or golden scene, a valid lab CSV): one to
  four edits, each replacing a value by a hostile one (NaN, ±inf, subnormal, huge,
  values at and just past the documented limits, wrong types, long lists, strings with
  control characters), deleting a key, adding an unknown (possibly hostile) key,
  duplicating objects on top of each other (coincident transparent solids), nesting
  shells, or swapping in multi-point lights near the point limits;
* **hostile texts** built from scratch: bytes that are not UTF-8, arrays nested
  hundreds deep, integers with thousands of digits, truncated files, NUL bytes,
  oversized files.

``tomli_w`` writes the mutated tables, so every mutated scene is syntactically valid
TOML and the fuzzer tests validation, not only the parser.
"""

from __future__ import annotations

import copy
import functools
import math
import tomllib
from importlib import resources
from pathlib import Path

import tomli_w
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]

#: Scenes mutated by the fuzzer: built-in and golden scenes covering every shape, light,
#: strategy, filter mode and depth convention.
BASE_SCENES = (
    "builtin:reference", "builtin:prism-depth5", "builtin:mirrors-45-depth8",
    "builtin:reference-sphere-light-5", "builtin:reference-spot-120",
    "golden:area_grid_8", "golden:spot_povray", "golden:torus_tangent",
    "golden:filter_object", "golden:attenuation_general", "golden:directional_from_east",
)

#: Every shape kind once (plus a half cylinder and a disk), for mutating shape fields.
ALL_SHAPES_SCENE = {
    "camera": {"position": [0.0, -8.0, 5.0], "look_at": [0.0, 1.0, 0.0], "fov": 60.0},
    "image": {"width": 6, "height": 4, "max_depth": 4},
    "materials": {"m": {"color": [0.8, 0.6, 0.4]},
                  "glass": {"color": [1.0, 1.0, 1.0], "kt": 0.9, "ior": 1.5, "kr": 0.1}},
    "objects": [
        {"shape": "plane", "normal": [0, 0, 1], "material": "m"},
        {"shape": "sphere", "center": [0, 0, 1], "radius": 1.0, "material": "glass"},
        {"shape": "box", "center": [2, 0, 1], "size": [1, 2, 1], "material": "m"},
        {"shape": "cone", "base": [-2, 0, 0], "apex": [-2, 0, 2], "radius": 0.5,
         "material": "glass"},
        {"shape": "cylinder", "base": [0, 2, 0], "top": [0, 2, 2], "radius": 0.5,
         "material": "m"},
        {"shape": "torus", "center": [0, -2, 1], "axis": [0, 0, 1], "major_radius": 1.0,
         "minor_radius": 0.25, "material": "glass"},
        {"shape": "disk", "center": [3, 3, 1], "normal": [0, -1, 0], "radius": 1.0,
         "material": "m"},
        {"shape": "rectangle", "corner": [-3, 3, 0], "edge1": [1, 0, 0],
         "edge2": [0, 0, 1], "material": "m"},
        {"shape": "half_cylinder", "base": [1, -1, 0], "top": [1, -1, 1], "radius": 0.5,
         "flat_normal": [0, -1, 0], "material": "glass"},
    ],
    "lights": [
        {"type": "point", "position": [2, -3, 6], "attenuation": [1, 0.1, 0.01]},
        {"type": "directional", "direction": [-1, 1, -2], "color": [0.3, 0.3, 0.3]},
        {"type": "spot", "position": [0, 0, 8], "direction": [0, 0, -1], "angle": 40},
        {"type": "window", "center": [0, 0, 7], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
         "strategy": "grid", "grid": [2, 2]},
        {"type": "tube", "start": [-2, 0, 6], "end": [2, 0, 6], "samples": 3},
        {"type": "sphere", "center": [0, 3, 6], "radius": 0.5, "samples": 3},
        {"type": "ambient", "color": [0.1, 0.1, 0.1]},
    ],
}


@functools.cache
def base_scene(name: str) -> dict:
    """A base scene as a table, with its image reduced to a few pixels."""
    if name == "all-shapes":
        data = copy.deepcopy(ALL_SHAPES_SCENE)
    else:
        where, _, stem = name.partition(":")
        if where == "builtin":
            text = (resources.files("reference_tracer.scenes") / f"{stem}.toml").read_text()
        else:
            text = (ROOT / "golden" / "scenes" / f"{stem}.toml").read_text()
        data = tomllib.loads(text)
    data.setdefault("image", {}).update(width=6, height=4)
    return data


# Values ----------------------------------------------------------------------------------

#: Numbers chosen to break arithmetic: IEEE specials, subnormals, the float limits, and
#: integers beyond float range.
SPECIAL_FLOATS = (math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, -5e-324, 2.2e-308,
                  1e-300, 1e-30, 9.9e-31, 1e30, 1.1e30, 1e300, 1.7976931348623157e308,
                  -1.7976931348623157e308, 1e-3, 9.99e-4, 179.0, 179.0001, 1e6, 1.000001e6,
                  1e-12, 9e-13, 1e12, 1.1e12, 1.0 - 2**-53, 1.0 + 2**-52)
SPECIAL_INTS = (0, -1, 1, 2**31, 2**53 + 1, 2**63, 2**64, 10**30, 10**309, -(10**309),
                1 << 16, (1 << 16) + 1, 256, 257, 16384, 16385)


def hostile_strings() -> st.SearchStrategy[str]:
    """Strings that attack messages: newlines, ANSI escapes, NUL, long, non-ASCII."""
    return st.one_of(
        st.sampled_from(["", "\n", "a\nobjects[0].radius must be > 0", "\x1b[31mred\x1b[0m",
                         "\x00", "\u2028", "é", "sphere ", "x" * 10_000, "\r\n", "\t"]),
        st.text(max_size=30),
    )


def numbers() -> st.SearchStrategy:
    return st.one_of(st.sampled_from(SPECIAL_FLOATS), st.sampled_from(SPECIAL_INTS),
                     st.floats(allow_nan=True, allow_infinity=True),
                     st.integers(min_value=-(10**20), max_value=10**20))


def hostile_values() -> st.SearchStrategy:
    """Any TOML value, biased toward the nasty ones."""
    scalars = st.one_of(numbers(), st.booleans(), hostile_strings())
    return st.one_of(
        scalars,
        st.lists(numbers(), min_size=0, max_size=5),
        st.lists(numbers(), min_size=3, max_size=3),
        st.builds(lambda n, x: [x] * n, st.sampled_from([4, 100, 100_000]), numbers()),
        st.dictionaries(st.sampled_from(["a", "radius", "\n"]), scalars, max_size=2),
        st.recursive(scalars, lambda s: st.lists(s, max_size=2), max_leaves=6),
    )


def _scaled(x):
    """A numeric leaf scaled by a power of ten (a plausible value at an absurd scale)."""
    return st.integers(-330, 330).map(lambda k: x * 10.0**k if abs(k) < 308 else x * 1e300)


# Mutations -------------------------------------------------------------------------------

def _paths(node, prefix=()):
    """Every (path, value) in a nested table, lists included."""
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


def _set(root, path, value):
    node = root
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def _delete(root, path):
    node = root
    for p in path[:-1]:
        node = node[p]
    if isinstance(node, dict):
        del node[path[-1]]
    else:
        node.pop(path[-1])


@st.composite
def mutation(draw, data: dict) -> None:
    """Apply one hostile edit to ``data`` in place."""
    paths = [p for p, _ in _paths(data) if p]
    kind = draw(st.sampled_from(["value", "value", "scale", "delete", "unknown_key",
                                 "coincident", "shells", "big_light", "type", "value",
                                 "value", "scale", "delete", "unknown_key", "coincident",
                                 "shells", "big_light", "type", "branching"]))
    if kind in ("value", "scale", "delete", "type") and paths:
        path = draw(st.sampled_from(paths))
        node = data
        for p in path:
            node = node[p]
        if kind == "delete":
            _delete(data, path)
        elif kind == "scale" and isinstance(node, int | float) and not isinstance(node, bool):
            try:
                x = float(node) or 1.0
            except OverflowError:  # an integer past the float range, from an earlier edit
                x = 1.0
            _set(data, path, draw(_scaled(x)))
        elif kind == "type":
            _set(data, path, draw(st.sampled_from([[], {}, "x", True, [node], {"v": node}])))
        else:
            _set(data, path, draw(hostile_values()))
    elif kind == "unknown_key":
        tables = [p for p, v in _paths(data) if isinstance(v, dict)]
        path = draw(st.sampled_from(tables))
        node = data
        for p in path:
            node = node[p]
        node[draw(hostile_strings())] = draw(hostile_values())
    elif kind == "coincident":
        objs = data.get("objects")
        if isinstance(objs, list) and objs:
            i = draw(st.integers(0, len(objs) - 1))
            data["objects"] = objs + [copy.deepcopy(objs[i])
                                      for _ in range(draw(st.integers(1, 24)))]
    elif kind == "shells":  # concentric transparent spheres around the camera's target
        if not isinstance(data.get("materials", {}), dict):
            return
        data.setdefault("materials", {})["glass_fuzz"] = {
            "color": [1, 1, 1], "kt": 0.95, "ior": draw(st.sampled_from([1.0, 1.33, 1.5]))}
        cam = data.get("camera", {})
        c = cam.get("look_at", [0, 0, 0]) if isinstance(cam, dict) else [0, 0, 0]
        n = draw(st.integers(2, 20))
        shells = [{"shape": "sphere", "center": c, "radius": 0.1 * (k + 1),
                   "material": "glass_fuzz"} for k in range(n)]
        objs = data.get("objects")
        data["objects"] = (objs if isinstance(objs, list) else []) + shells
    elif kind == "branching":  # kr and kt both > 0: the ray tree doubles at every hit
        if not isinstance(data.get("materials", {}), dict):
            return
        data.setdefault("materials", {})["branch_fuzz"] = {
            "color": [1, 1, 1], "kt": draw(st.sampled_from([0.5, 0.9, 1.0])),
            "kr": draw(st.sampled_from([0.1, 0.5, 1.0])), "ior": 1.5}
        image = data.get("image")
        if isinstance(image, dict):
            image["max_depth"] = draw(st.sampled_from([4, 8, 16, 64, 256]))
            if draw(st.booleans()):
                image["min_weight"] = draw(st.sampled_from([0.0, 1 / 255, 1e-6]))
        cam = data.get("camera", {})
        c = cam.get("look_at", [0, 0, 0]) if isinstance(cam, dict) else [0, 0, 0]
        n = draw(st.sampled_from([2, 10, 50, 200]))
        objs = data.get("objects")
        data["objects"] = (objs if isinstance(objs, list) else []) + [
            {"shape": "sphere", "center": c, "radius": 0.1 * (k + 1), "material": "branch_fuzz"}
            for k in range(n)]
    elif kind == "big_light":
        n = draw(st.sampled_from([1, 2, 1000, (1 << 16) - 1, 1 << 16, (1 << 16) + 1, 10**9]))
        light = draw(st.sampled_from([
            {"type": "sphere", "center": [0, 0, 10], "radius": 1.0, "samples": n},
            {"type": "window", "center": [0, 0, 10], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
             "strategy": "grid", "grid": [n, draw(st.sampled_from([1, 2, n]))]},
            {"type": "tube", "start": [0, 0, 10], "end": [1, 0, 10], "samples": n},
        ]))
        lights = data.get("lights")
        data["lights"] = (lights if isinstance(lights, list) else []) + [light]


@st.composite
def mutated_scene(draw) -> str:
    """A valid scene with one to four hostile edits, as TOML text."""
    data = copy.deepcopy(base_scene(draw(st.sampled_from((*BASE_SCENES, "all-shapes")))))
    for _ in range(draw(st.integers(1, 4))):
        draw(mutation(data))
    try:
        return tomli_w.dumps(data)
    except (TypeError, ValueError):  # not representable in TOML (e.g. a key "" nested)
        return tomli_w.dumps(base_scene("all-shapes"))


#: A comment that takes a text past the size from which the compiled parser reads it first
#: (``safe_io.read``), so the hostile kinds reach both parsers.
BIG_PREFIX = b"# " + b"x" * (1 << 14) + b"\n"


@st.composite
def hostile_scene_bytes(draw) -> bytes:
    """Scene files built to break the reader: encodings, nesting, digits, sizes; each one
    also behind a 16 KiB comment, which sends it to the compiled parser first."""
    raw = draw(_hostile_scene_bytes())
    return BIG_PREFIX + raw if draw(st.booleans()) else raw


@st.composite
def _hostile_scene_bytes(draw) -> bytes:
    valid = tomli_w.dumps(base_scene(draw(st.sampled_from(BASE_SCENES)))).encode()
    kind = draw(st.sampled_from(["bytes", "latin1", "deep_array", "deep_table", "digits",
                                 "float_digits", "truncate", "nul", "huge", "bom", "crlf",
                                 "random_text", "big_array", "dup_key"]))
    if kind == "bytes":
        return draw(st.binary(max_size=200))
    if kind == "latin1":
        at = draw(st.integers(0, len(valid)))
        return valid[:at] + draw(st.sampled_from([b"\xff", b"\xe9", b"\xc3", b"\x80\x80"])) \
            + valid[at:]
    if kind == "deep_array":
        n = draw(st.sampled_from([31, 32, 33, 100, 1000, 100_000]))
        return valid + b"\nzz = " + b"[" * n + b"1" + b"]" * n + b"\n"
    if kind == "deep_table":
        n = draw(st.sampled_from([31, 33, 500, 5000]))
        return valid + b"\nzz = " + b"{a = " * n + b"1" + b"}" * n + b"\n"
    if kind == "digits":
        n = draw(st.sampled_from([19, 20, 309, 4300, 4301, 100_000]))
        return valid.replace(b"width = 6", b"width = " + b"9" * n, 1)
    if kind == "float_digits":
        return valid.replace(b"width = 6", b"width = 1" + b"0" * 400 + b".0", 1)
    if kind == "truncate":
        return valid[: draw(st.integers(0, len(valid)))]
    if kind == "nul":
        at = draw(st.integers(0, len(valid)))
        return valid[:at] + b"\x00" + valid[at:]
    if kind == "huge":
        return valid + b"\n# " + b"x" * ((1 << 20) + draw(st.integers(0, 10))) + b"\n"
    if kind == "bom":
        return b"\xef\xbb\xbf" + valid
    if kind == "crlf":
        return valid.replace(b"\n", b"\r\n")
    if kind == "big_array":
        return valid + b"\nzz = [" + b"1," * 200_000 + b"]\n"
    if kind == "dup_key":
        return valid + b"\n[camera]\nfov = 30\n"
    return draw(st.text(max_size=300)).encode("utf-8", "surrogatepass")


def scene_inputs() -> st.SearchStrategy[bytes | str]:
    """The fuzzer's scene files: mostly mutations of valid scenes, some hostile bytes; a
    quarter of the mutations behind a 16 KiB comment (the compiled parser's path)."""
    big_mutated = mutated_scene().map(lambda text: BIG_PREFIX.decode() + text)
    return st.one_of(mutated_scene(), mutated_scene(), big_mutated, hostile_scene_bytes())


# Command lines ---------------------------------------------------------------------------

OPTION_VALUES = ("0", "-1", "1", "2", "4", "16384", "16385", "256", "257", "1000000",
                 "9" * 5000, "nan", "1e3", "0x10", "", " 3", "\n", "\x1b[2J", "abc")


@st.composite
def render_argv(draw, workdir_files: tuple[str, ...]) -> list[str]:
    """A ``reference-tracer render`` command line with odd options and output paths.

    ``workdir_files`` names special entries the caller has created in the working
    directory (a FIFO, a symlink, a directory, an existing file...).
    """
    argv = ["render", draw(st.sampled_from(["tiny.toml", "missing.toml", "reference",
                                            "no-such-scene", "dir", "fifo", "bad.toml",
                                            "\x1b[31m.toml"]))]
    outputs = st.sampled_from([*workdir_files, "out.png", "sub/out.png", "nodir/out.png",
                               "x" * 251 + ".png", "x" * 300 + ".png", "/dev/null",
                               "out\n.png", "."])
    opts = draw(st.lists(st.sampled_from(["-o", "--preview", "--stats-json", "--width",
                                          "--height", "--depth", "--workers", "-q",
                                          "--bogus", "--width="]), max_size=5))
    for o in opts:
        if o in ("-o", "--preview", "--stats-json"):
            argv += [o, draw(outputs)]
        elif o in ("--width", "--height"):
            argv += [o, draw(st.sampled_from(("1", "3", "8", *OPTION_VALUES)))]
        elif o == "--depth":
            argv += [o, draw(st.sampled_from(("1", "3", *OPTION_VALUES)))]
        elif o == "--workers":
            argv += [o, draw(st.sampled_from(("1", "0", "257", "abc")))]
        else:
            argv.append(o)
    if "--width" not in argv:
        argv += ["--width", "4"]
    if "--height" not in argv:
        argv += ["--height", "3"]
    if "--workers" not in argv:
        argv += ["--workers", "1"]
    return argv


#: Spellings of one file: how a command line can name an input again as an output.
SPELLINGS = ("{}", "./{}", "{abs}", "sub/../{}", "alias/{}", "hard-{}")


@st.composite
def clash_argv(draw) -> tuple[str, list[str], str]:
    """A command line whose output names an input (or another output) under some
    spelling: ``(tool, argv, the file that must survive)``. Every one must be refused.

    The working directory is :func:`hostile.harness.prepare_clash_workdir`'s.
    """
    how = draw(st.sampled_from(SPELLINGS))

    def spell(name: str) -> str:
        return how.replace("{abs}", "{}").format(name) if how != "{abs}" else "{abs}/" + name

    case = draw(st.sampled_from([
        ("reference-tracer", ["render", "s.toml", "-o", "{X}"], "s.toml"),
        ("reference-tracer", ["render", "s.toml", "-o", "o.png", "--stats-json", "{X}"], "s.toml"),
        ("reference-tracer", ["render", "s.toml", "-o", "o.png", "--preview", "{X}"], "s.toml"),
        ("reference-tracer", ["render", "{X}"], "scene.png"),
        ("reference-tracer", ["povray", "s.toml", "--export-only", "--pov", "{X}"], "s.toml"),
        ("reference-tracer", ["povray", "s.toml", "-o", "{X}"], "s.toml"),
        ("reference-tracer", ["compare", "a.png", "b.png", "--heatmap", "{X}"], "a.png"),
        ("reference-tracer", ["compare", "a.png", "b.png", "--heatmap", "{X}"], "b.png"),
        ("optics-checks", ["lab", "snell", "d.csv", "--json-file", "{X}"], "d.csv"),
        ("optics-checks", ["lab", "snell", "d.csv", "--plot", "{X}"], "d.csv"),
        ("optics-checks", ["lab", "snell", "{X}"], "d.png"),
        ("optics-checks", ["lab", "snell", "d.csv", "--plot", "p.png", "--json-file", "{X}"],
         "p.png"),
        ("optics-checks", ["run", "--impl", "reference", "--only", "snell", "--json", "j.json",
                           "--junit", "{X}"], "j.json"),
        ("optics-checks", ["campaign", "{X}", "--out", "."], "summary.csv"),
        ("reference-tracer", ["render", "s.toml", "-o", "o.png", "--preview", "{X}"], "o.png"),
    ]))
    tool, argv, target = case
    extra = draw(st.sampled_from([[], ["-q"], ["--width", "4", "--height", "3"]])) \
        if argv[0] in ("render", "povray") else []
    return tool, [a.replace("{X}", spell(target)) for a in argv] + extra, target


CAMPAIGN_BASE = {
    "campaign": {"name": "fuzz", "only": ["reflection"], "seeds": [[1, 2, 3, 4]],
                 "timeout": 30, "memory_limit": "1 GiB"},
    "implementation": [{"name": "ref",
                        "impl": "optics_checks.adapters.reference:ReferenceAdapter"}],
}


@st.composite
def campaign_text(draw) -> bytes:
    """A campaign file: the base with hostile edits (empty ``only``, seed sets of the
    wrong length, wrong types, unknown keys…), or hostile bytes."""
    data = copy.deepcopy(CAMPAIGN_BASE)
    op = draw(st.sampled_from(["empty_only", "blank_only", "seeds_length", "seeds_huge",
                               "mutate", "mutate", "mutate", "bytes"]))
    if op == "empty_only":
        data["campaign"]["only"] = []
    elif op == "blank_only":
        data["campaign"]["only"] = draw(st.sampled_from([[""], " ", ["", " "], ","]))
    elif op == "seeds_length":
        data["campaign"]["only"] = ["sampling"]
        data["campaign"]["seeds"] = draw(st.sampled_from([[[1]], [[1, 2, 3]], [[1, 2, 3, 4, 5]],
                                                          [[1, 2, 3, 4], [1]]]))
    elif op == "seeds_huge":
        data["campaign"]["seeds"] = [[1 << 64, 2, 3, 4]]
    elif op == "mutate":
        for _ in range(draw(st.integers(1, 3))):
            draw(mutation(data))
    else:
        valid = tomli_w.dumps(data).encode()
        kind = draw(st.sampled_from(["nul", "deep", "digits", "latin1", "truncate"]))
        if kind == "nul":
            return valid + b"\x00"
        if kind == "deep":
            return valid + b"\nzz = " + b"[" * 100_000 + b"]" * 100_000 + b"\n"
        if kind == "digits":
            return valid.replace(b"timeout = 30", b"timeout = " + b"9" * 5000)
        if kind == "latin1":
            return valid + b"\xff"
        return valid[: draw(st.integers(0, len(valid)))]
    try:
        return tomli_w.dumps(data).encode()
    except (TypeError, ValueError):
        return tomli_w.dumps(CAMPAIGN_BASE).encode()


# Lab CSVs --------------------------------------------------------------------------------

VALID_CSV = {
    "snell": "incidence_deg,refraction_deg,incidence_err_deg,refraction_err_deg,direction\n"
             "10,6.6,0.5,0.5,in\n20,13.2,0.5,0.5,in\n30,19.5,0.5,0.5,in\n"
             "45,28.1,0.5,0.5,in\n20,31.0,0.5,0.5,out\n50,,0.5,0.5,out\n",
    "critical": "critical_deg,critical_err_deg\n41.5,0.5\n42.0,0.5\n41.8,0.4\n",
    "mirrors": "angle_deg,images,object_angle_deg\n90,3,45\n60,5,\n45,7,20\n72,4,\n",
}

CSV_CELLS = ("1e-200", "1e-307", "1e-300", "1e20", "1e308", "1e309", "-1e308", "nan", "inf",
             "-inf", "5e-324", "0", "-0", "90", "90.0000001", "180", "1e-6", "1e-7", "abc",
             "", " ", "1,5", "9" * 400, "1" + "0" * 5000, "\x1b[31m", "\x00", '"',
             "0x10", "1_000", "in", "out", "IN", "1e5", "2.5", "360", "0.001")


@st.composite
def lab_csv(draw) -> tuple[str, bytes]:
    """A lab command and a CSV: a valid file with cells replaced, rows repeated or cut,
    or hostile bytes."""
    cmd = draw(st.sampled_from(sorted(VALID_CSV)))
    lines = VALID_CSV[cmd].splitlines()
    for _ in range(draw(st.integers(0, 4))):
        op = draw(st.sampled_from(["cell", "cell", "cell", "drop", "dup", "header",
                                   "extra_field", "bytes", "semicolon"]))
        k = draw(st.integers(0, len(lines) - 1)) if lines else 0
        if not lines:
            break
        cells = lines[k].split(",")
        if op == "cell":
            j = draw(st.integers(0, len(cells) - 1))
            cells[j] = draw(st.one_of(st.sampled_from(CSV_CELLS),
                                      st.floats().map(repr), st.text(max_size=8)))
            lines[k] = ",".join(cells)
        elif op == "drop":
            lines.pop(k)
        elif op == "dup":
            lines += [lines[-1]] * draw(st.sampled_from([1, 10, 1000]))
        elif op == "header":
            lines[0] = draw(st.sampled_from(["", "a,b", lines[0].upper(), lines[0] + ",x",
                                             lines[0].replace(",", ";")]))
        elif op == "extra_field":
            lines[k] += ",1"
        elif op == "semicolon":
            lines = [ln.replace(",", ";").replace(".", ",") for ln in lines]
    data = ("\n".join(lines) + "\n").encode("utf-8", "surrogatepass")
    if draw(st.integers(0, 9)) == 0:
        data = draw(st.sampled_from([b"\xff\xfe", b"", b"\x00" * 10, data + b"\xff",
                                     b"\xef\xbb\xbf" + data, data.replace(b"\n", b"\r")]))
    return cmd, data
