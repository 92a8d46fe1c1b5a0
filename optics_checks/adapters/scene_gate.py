"""The peers' scene gate: a scene the format refuses raises ``ValueError`` before any
physically based peer (Mitsuba, Cycles, LuxCore) translates it, as the protocol's
``render`` promises (docs/optics-checks.md).

Why it restates the reference loader (``reference_tracer.scene.parse_scene``) instead of
calling it: ``optics_checks`` reaches the tracer only through its adapters
(tests/test_architecture.py), and these peers never load it. And why it restates *all* of
it: a translation reads camera, image, materials, objects and lights, each of which can be
malformed, and decides "not expressible" (a skip) from fields that may be illegal; a scene
the format refuses must be refused (a ``ValueError`` with the loader's message) whatever a
peer can express, and a malformed field must never reach the translation as a
``TypeError`` or ``KeyError``. So every table and field the loader reads is checked here
with the loader's rules, in its order and with its one-line messages:
``tests/optics_checks/adapters/test_scene_gate.py`` keeps the two in step (the same
acceptance and, on the hostile fuzzer's scenes, the same first message) and checks that
``translate`` on those scenes only returns, skips a scene the loader accepts, or raises
that ``ValueError``.

Not restated: the loader's fast path for plain spheres (``reference_tracer/bulk_objects.py``),
which applies the per-object rules column-wise and leaves a row it refuses to the per-object
path, so the first error is the same; and the cap on closed transparent solids, which the
loader's limits leave off (``MAX_TRANSPARENT_SOLIDS = None``). The limits and choices below
are the loader's, by its names; the test compares them with the tracer's.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from typing import Any

import numpy as np

from safe_io.text import key_name, one_line, show

#: The documented attenuation range (docs/scene-format.md, [[lights]]): each coefficient 0 or
#: in it, not all 0.
ATTENUATION_RANGE = (1e-12, 1e12)
#: The documented magnitudes of every other number (docs/hostile-input.md, "Values"): 0 or
#: in this range, finite.
MAGNITUDES = (1e-30, 1e30)
#: Relative threshold below which a rectangle's edges or a window light's axes are parallel.
PARALLEL = 1e-12

# The loader's limits (reference_tracer/limits.py and photons/settings.py), by its names.
MAX_COORDINATE_RATIO = 1e6
MIN_FOV_DEG, MAX_FOV_DEG = 1e-3, 179.0
MIN_SPOT_ANGLE_DEG = 1e-3
MAX_COLOR = 1e6
MIN_IOR, MAX_IOR = 1e-3, 1e3
MAX_EXPONENT = 1e6
MAX_LIGHT_POINTS = 1 << 16
MAX_TOTAL_LIGHT_POINTS = 1 << 18
MAX_IMAGE_SIDE = 16384
MAX_PIXELS = 1 << 24
MAX_OBJECTS = 100_000
MAX_LIGHTS = 64
MAX_DEPTH = 256
MAX_SEED = (1 << 64) - 1
MAX_PHOTON_COUNT, MAX_GATHER, MAX_BOUNCES = 4_000_000, 10_000, 64
#: A half cylinder's flat_normal must be perpendicular to its axis within this cosine.
PERPENDICULAR = 1e-9

# The loader's choices, as its messages list them (registries sorted, tuples as declared).
SHAPE_KINDS = ("box", "cone", "cylinder", "disk", "half_cylinder", "plane", "rectangle",
               "sphere", "torus")
LIGHT_KINDS = ("ambient", "directional", "point", "sphere", "spot", "tube", "window")
STRATEGIES = ("random", "stratified", "fibonacci", "grid", "seed-naive")
PRECISIONS = ("float64", "float32")
DEPTH_CONVENTIONS = ("chapter", "povray")
FILTER_MODES = ("object", "surface")
SPOT_PROFILES = ("chapter", "povray")


def _refuse(message: str) -> ValueError:
    """The one-line ``ValueError`` of a refused field (control characters escaped)."""
    return ValueError(one_line(message))


def _is_number(v: Any) -> bool:
    """A TOML number: an int or a float, not a bool (``true`` is not 1)."""
    return isinstance(v, int | float) and not isinstance(v, bool)


def _finite(v: int | float, name: str) -> float:
    """``v`` as a finite float; an integer past the float range is refused, not rounded."""
    try:
        x = float(v)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise _refuse(f"{name} must be finite (got {show(v)})")
    return x


def _magnitude(x: float, name: str) -> None:
    lo, hi = MAGNITUDES
    if abs(x) > hi:
        raise _refuse(f"{name} must be at most {hi:g} in magnitude (got {x:g})")
    if x != 0.0 and abs(x) < lo:
        raise _refuse(f"{name} must be 0 or at least {lo:g} in magnitude (got {x:g})")


def _length(v: Any) -> float:
    """``sqrt(x² + y² + z²)`` as the reference's shapes evaluate it (directly; ``hypot``
    where the squares would overflow or underflow)."""
    x, y, z = (float(c) for c in v)
    s2 = x * x + y * y + z * z
    return math.sqrt(s2) if 1e-280 < s2 < 1e280 else math.hypot(x, y, z)


def _cross(a: Any, b: Any) -> tuple[float, float, float]:
    a, b = [float(c) for c in a], [float(c) for c in b]
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


class _Table:
    """A table being checked, with its path: the reference's ``fields.Table``, restated
    (its readers, their order of checks and messages, and ``finish``'s unknown keys)."""

    def __init__(self, data: Any, path: str):
        if not isinstance(data, dict):
            raise _refuse(f"{path or 'the scene'} must be a table "
                          f"(got {type(data).__name__} {show(data)})")
        self.data, self.path, self.read = data, path, set()

    def name(self, key: str) -> str:
        return f"{self.path}.{key_name(key)}" if self.path else key_name(key)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = None) -> Any:
        self.read.add(key)
        return self.data.get(key, default)

    def _get(self, key: str, default: Any) -> Any:
        if default is None:
            if key not in self.data:
                raise _refuse(f"{self.name(key)} is required")
        return self.raw(key, default)

    def number(self, key: str, default: float | None = None, *, min: float | None = None,
               max: float | None = None, min_exclusive: bool = False) -> float:
        v = self._get(key, default)
        if not _is_number(v):
            raise _refuse(f"{self.name(key)} must be a number (got {show(v)})")
        x = _finite(v, self.name(key))
        if min is not None and (x <= min if min_exclusive else x < min):
            raise _refuse(f"{self.name(key)} must be {'>' if min_exclusive else '>='} "
                          f"{min:g} (got {x:g})")
        if max is not None and x > max:
            raise _refuse(f"{self.name(key)} must be <= {max:g} (got {x:g})")
        _magnitude(x, self.name(key))
        return x

    def integer(self, key: str, default: int | None = None, *, min: int | None = None,
                max: int | None = None) -> int:
        v = self._get(key, default)
        if not isinstance(v, int) or isinstance(v, bool):
            raise _refuse(f"{self.name(key)} must be an integer (got {show(v)})")
        if min is not None and v < min:
            raise _refuse(f"{self.name(key)} must be >= {min} (got {show(v)})")
        if max is not None and v > max:
            raise _refuse(f"{self.name(key)} must be <= {max} (got {show(v)})")
        return v

    def boolean(self, key: str, default: bool) -> bool:
        v = self.raw(key, default)
        if not isinstance(v, bool):
            raise _refuse(f"{self.name(key)} must be true or false (got {show(v)})")
        return v

    def string(self, key: str, default: str | None = None,
               choices: Collection[str] | None = None) -> str:
        v = self._get(key, default)
        if not isinstance(v, str):
            raise _refuse(f"{self.name(key)} must be a string (got {show(v)})")
        if choices is not None and v not in choices:
            raise _refuse(f"{self.name(key)} must be one of {', '.join(map(repr, choices))} "
                          f"(got {show(v)})")
        return v

    def _three(self, key: str, v: Any, what: str) -> np.ndarray:
        if not isinstance(v, list | tuple) or len(v) != 3 or not all(map(_is_number, v)):
            raise _refuse(f"{self.name(key)} must be {what} (got {show(v)})")
        return np.array([_finite(c, self.name(key)) for c in v], dtype=np.float64)

    def vector(self, key: str, default: Any = None, *, nonzero: bool = False,
               nonnegative: bool = False, max: float | None = None,
               magnitudes: bool = True) -> np.ndarray:
        v = self._get(key, default)
        a = self._three(key, v, "a list of 3 numbers")
        if nonzero and not np.any(a):
            raise _refuse(f"{self.name(key)} must not be the zero vector")
        if nonnegative and np.any(a < 0):
            raise _refuse(f"{self.name(key)} components must be >= 0 (got {show(v)})")
        if max is not None and np.any(np.abs(a) > max):
            raise _refuse(f"{self.name(key)} components must be <= {max:g} (got {show(v)})")
        if magnitudes:
            for c in a:
                _magnitude(float(c), self.name(key))
        return a

    def color(self, key: str, default: Any) -> np.ndarray:
        return self.vector(key, default, nonnegative=True, max=MAX_COLOR)

    def size3(self, key: str) -> np.ndarray:
        v = self._get(key, None)
        if _is_number(v):
            v = [v, v, v]  # and so in the messages, as the loader shows it
        a = self._three(key, v, "a number or a list of 3 numbers")
        if np.any(a <= 0):
            raise _refuse(f"{self.name(key)} must be > 0 (got {show(v)})")
        for c in a:
            _magnitude(float(c), self.name(key))
        return a

    def table(self, key: str) -> _Table:
        return _Table(self.raw(key, {}), self.name(key))

    def finish(self) -> None:
        unknown = sorted(set(self.data) - self.read, key=str)
        if unknown:
            known = ", ".join(sorted(self.read)) or "none"
            raise _refuse(f"{self.name(unknown[0])} is not a known key (known: {known})")


def _camera(t: _Table) -> tuple[np.ndarray, np.ndarray]:
    pos, look = t.vector("position"), t.vector("look_at")
    up = t.vector("up", [0.0, 0.0, 1.0], nonzero=True)
    t.number("fov", 60.0, min=MIN_FOV_DEG, max=MAX_FOV_DEG)
    t.finish()
    view = look - pos
    if not np.any(view) or not np.linalg.norm(view) > 0.0:
        raise _refuse(f"{t.name('look_at')} must differ from camera.position")
    view_n, up_n = view / np.linalg.norm(view), up / np.linalg.norm(up)
    if np.linalg.norm(np.cross(view_n, up_n)) < 1e-9:
        raise _refuse(f"{t.name('up')} must not be parallel to the view direction "
                      f"(look_at - position = {show(list(view))})")
    return pos, look


def _image(t: _Table) -> None:
    width = t.integer("width", 640, min=1, max=MAX_IMAGE_SIDE)
    height = t.integer("height", 480, min=1, max=MAX_IMAGE_SIDE)
    t.color("background", [0.0, 0.0, 0.0])
    t.integer("max_depth", 5, min=1, max=MAX_DEPTH)
    t.string("depth_convention", "chapter", DEPTH_CONVENTIONS)
    t.number("min_weight", 0.5 / 65535.0, min=0.0, max=1.0)
    t.string("precision", "float64", PRECISIONS)
    t.finish()
    if width * height > MAX_PIXELS:
        raise _refuse(f"image: {width}x{height} = {width * height:,} pixels is over the limit "
                      f"of {MAX_PIXELS:,} (about 24 bytes a pixel in memory)")


def _material(t: _Table) -> tuple[float, float]:
    """The material's ``(kr, kt)`` (what the photon targets are judged by)."""
    color = t.color("color", [1.0, 1.0, 1.0])
    for key, default in (("ka", 0.2), ("kd", 0.8), ("ks", 0.5)):
        t.number(key, default, min=0.0, max=MAX_COLOR)
    t.number("n", 20.0, min=0.0, min_exclusive=True, max=MAX_EXPONENT)
    kr = t.number("kr", 0.0, min=0.0, max=1.0)
    kt = t.number("kt", 0.0, min=0.0, max=1.0)
    t.number("ior", 1.0, min=MIN_IOR, max=MAX_IOR)
    t.number("plasticity", 1.0, min=0.0, max=1.0)
    t.finish()
    if np.any(kt * color > 1.0):
        raise _refuse(f"{t.name('kt')} times color must be <= 1 in every channel "
                      f"(kt = {kt:g}, color = {show(color.tolist())})")
    return kr, kt


def _point(t: _Table, key: str, default: Any = None) -> np.ndarray:
    return t.vector(key, default)


def _direction(t: _Table, key: str) -> np.ndarray:
    return t.vector(key, nonzero=True)


def _positive(t: _Table, key: str) -> float:
    """A shape's ``length`` field: a finite number > 0."""
    return t.number(key, min=0.0, min_exclusive=True)


def _unit(v: np.ndarray) -> np.ndarray:
    """``v / |v|`` with ``|v|`` summed as the reference's ``vec.dot`` sums it."""
    return v / math.sqrt((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2])


def _shape(t: _Table) -> str:
    """Check the shape of an ``[[objects]]`` row (its declared fields in order, then its
    constructor's rules); its kind."""
    kind = t.string("shape", choices=SHAPE_KINDS)
    if kind == "sphere":
        _point(t, "center"), _positive(t, "radius")
    elif kind == "plane":
        _point(t, "point", (0.0, 0.0, 0.0)), _direction(t, "normal")
    elif kind == "box":
        _point(t, "center"), t.size3("size")
    elif kind == "disk":
        _point(t, "center"), _direction(t, "normal"), _positive(t, "radius")
    elif kind in ("cylinder", "cone", "half_cylinder"):
        end = "apex" if kind == "cone" else "top"
        base, top = _point(t, "base"), _point(t, end)
        _positive(t, "radius")
        flat = _direction(t, "flat_normal") if kind == "half_cylinder" else None
        if kind != "half_cylinder":
            t.boolean("capped", True)
        if not np.any(top - base):
            raise _refuse(f"{t.name(end)} must differ from base")
        if flat is not None:
            cos = float(np.dot(_unit(flat), _unit(top - base)))
            if abs(cos) > PERPENDICULAR:
                raise _refuse(f"{t.name('flat_normal')} must be perpendicular to the axis "
                              f"top - base (cos = {cos:.3g})")
    elif kind == "rectangle":
        _point(t, "corner")
        e1, e2 = t.vector("edge1", nonzero=True), t.vector("edge2", nonzero=True)
        if _length(_cross(e1, e2)) <= PARALLEL * (_length(e1) * _length(e2)):
            raise _refuse(f"{t.name('edge2')} must not be parallel to edge1")
    elif kind == "torus":
        _point(t, "center"), _direction(t, "axis")
        major, minor = _positive(t, "major_radius"), _positive(t, "minor_radius")
        if not minor < major:
            raise _refuse(f"{t.name('minor_radius')} must be < major_radius (got "
                          f"{minor} >= {major})")
    return kind


def _attenuation(t: _Table) -> None:
    v = t.vector("attenuation", [1.0, 0.0, 0.0], nonnegative=True, magnitudes=False)
    if not np.any(v):
        raise _refuse(f"{t.name('attenuation')} must not be all zero")
    lo, hi = ATTENUATION_RANGE
    if np.any((v != 0) & ((v < lo) | (v > hi))):
        raise _refuse(f"{t.name('attenuation')} coefficients must each be 0 or in "
                      f"[{lo:g}, {hi:g}] (got {show(v.tolist())})")


def _area_common(t: _Table, kind: str) -> tuple[str, int]:
    """The multi-point lights' common fields; the strategy and the sample count."""
    strategy = t.string("strategy", "stratified", STRATEGIES)
    if strategy == "seed-naive" and kind != "sphere":
        raise _refuse(f"{t.name('strategy')} 'seed-naive' is the chapter's sphere recipe; "
                      f"a {kind} light cannot use it")
    if strategy == "grid" and kind == "sphere":
        raise _refuse(f"{t.name('strategy')} 'grid' is POV-Ray's rectangular area_light; "
                      "use a window or tube light for it")
    if strategy == "grid":
        if t.has("samples"):
            raise _refuse(f"{t.name('samples')} does not apply to strategy 'grid' "
                          "(give grid = [n1, n2])")
        n = 0
    else:
        n = t.integer("samples", 16, min=1, max=MAX_LIGHT_POINTS)
    t.integer("seed", 0, min=0, max=MAX_SEED)
    t.color("color", [1.0, 1.0, 1.0])
    _attenuation(t)
    t.boolean("shadows", True)
    return strategy, n


def _grid(t: _Table, default: list[int]) -> int:
    """A grid strategy's ``[n1, n2]``; its point count."""
    raw = t.raw("grid", default)
    if (not isinstance(raw, list) or len(raw) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in raw)):
        raise _refuse(f"{t.name('grid')} must be two integers >= 1 (got {show(raw)})")
    n1, n2 = raw
    if n1 * n2 > MAX_LIGHT_POINTS:
        raise _refuse(f"{t.name('grid')} {show(raw)} gives {show(n1 * n2)} light points, "
                      f"over the limit of {MAX_LIGHT_POINTS:,}")
    return n1 * n2


def _light(t: _Table) -> int | None:
    """Check a ``[[lights]]`` row; its light points (``None``: an ambient term)."""
    kind = t.string("type", choices=LIGHT_KINDS)
    points: int | None = 1
    if kind == "ambient":
        t.color("color", [1.0, 1.0, 1.0])
        points = None
    elif kind == "point":
        t.vector("position"), t.color("color", [1.0, 1.0, 1.0])
        _attenuation(t)
        t.boolean("shadows", True)
    elif kind == "directional":
        t.vector("direction", nonzero=True), t.color("color", [1.0, 1.0, 1.0])
        t.boolean("shadows", True)
    elif kind == "spot":
        if t.string("profile", "chapter", SPOT_PROFILES) == "chapter":
            t.number("angle", min=MIN_SPOT_ANGLE_DEG, max=180.0)
            t.number("c_max", 1.0, min=0.0, max=1.0)
            t.number("c_min", 0.0, min=0.0, max=1.0)
        else:
            radius = t.number("radius", 30.0, min=0.0, max=90.0)
            falloff = t.number("falloff", 45.0, min=0.0, max=90.0)
            t.number("tightness", 0.0, min=0.0, max=MAX_EXPONENT)
            if falloff < radius:
                raise _refuse(f"{t.name('falloff')} must be >= radius "
                              f"(got {falloff:g} < {radius:g})")
        t.vector("position"), t.vector("direction", nonzero=True)
        t.color("color", [1.0, 1.0, 1.0])
        _attenuation(t)
        t.boolean("shadows", True)
    elif kind == "sphere":
        t.vector("center"), t.number("radius", min=0.0, min_exclusive=True)
        points = _area_common(t, "sphere")[1]
    elif kind == "tube":
        a, b = t.vector("start"), t.vector("end")
        if np.array_equal(a, b):
            raise _refuse(f"{t.name('end')} must differ from start")
        strategy, points = _area_common(t, "tube")
        if strategy == "grid":
            points = _grid(t, [16, 1])
    else:  # window
        t.vector("center")
        a1, a2 = t.vector("axis1", nonzero=True), t.vector("axis2", nonzero=True)
        if np.linalg.norm(np.cross(a1, a2)) <= PARALLEL * np.linalg.norm(a1) * np.linalg.norm(a2):
            raise _refuse(f"{t.name('axis2')} must not be parallel to axis1")
        strategy, points = _area_common(t, "window")
        if strategy == "grid":
            points = _grid(t, [8, 8])
    t.finish()
    return points


def _coordinates(path: str, raw: Mapping[str, Any], scale: float) -> None:
    """Every number of a table within ``MAX_COORDINATE_RATIO`` times the scene's scale."""
    cap = MAX_COORDINATE_RATIO * scale
    for key, v in raw.items():
        for x in v if isinstance(v, list) else [v]:
            if _is_number(x) and not abs(x) <= cap:
                raise _refuse(f"{path}.{key_name(key)} = {show(v)} is over "
                              f"{MAX_COORDINATE_RATIO:g} times the scene's scale "
                              f"(|look_at - position| = {scale:.3g}); keep the scene "
                              "within that distance of the origin")


def _photons(t: _Table, objects: list[tuple[str, tuple[float, float]]]) -> tuple[int, int]:
    """Check the ``[photons]`` table against the objects' ``(kind, (kr, kt))``; its count
    and number of targets."""
    raw = t.raw("targets")
    if raw is None:
        raise _refuse(f"{t.name('targets')} is required (a list of object indices)")
    if not isinstance(raw, list) or not raw or not all(
            isinstance(i, int) and not isinstance(i, bool) for i in raw):
        raise _refuse(f"{t.name('targets')} must be a non-empty list of object indices "
                      f"(got {show(raw)})")
    for k, i in enumerate(raw):
        where = f"{t.name('targets')}[{k}]"
        if not 0 <= i < len(objects):
            raise _refuse(f"{where} = {i} names no object (there are {len(objects)})")
        kind, (kr, kt) = objects[i]
        if kind == "plane":
            raise _refuse(f"{where} = {i}: objects[{i}] is unbounded; photons are shot at "
                          "a target's bounding sphere")
        if kr <= 0.0 and kt <= 0.0:
            raise _refuse(f"{where} = {i}: objects[{i}] has kr = kt = 0 and cannot cast "
                          "a caustic")
    if len(set(raw)) != len(raw):
        raise _refuse(f"{t.name('targets')} lists an object twice (got {show(raw)})")
    count = t.integer("count", min=1, max=MAX_PHOTON_COUNT)
    t.number("radius", min=0.0, min_exclusive=True)
    t.integer("gather", 0, min=0, max=MAX_GATHER)
    t.boolean("fresnel", False)
    t.integer("seed", 0, min=0, max=2**63 - 1)
    t.integer("max_bounces", 10, min=1, max=MAX_BOUNCES)
    t.number("min_weight", 1e-4, min=0.0, max=1.0)
    t.finish()
    return count, len(raw)


def refuse_forbidden(scene: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` for a scene the format refuses (docs/scene-format.md), as the
    protocol's ``render`` promises, before anything is translated.

    Every table and field the reference's loader reads, checked as it checks them, in its
    order, with its one-line messages (e.g. ``lights[2].attenuation must be a list of 3
    numbers (got [[1], 0, 0])``): ``camera``, ``image``, ``shading``, each material, the
    ``objects`` array and each row's shape fields, its shape's rules (a torus's
    ``minor_radius < major_radius``, a rectangle's ``|edge1 × edge2| > 1e-12·|edge1|·|edge2|``,
    a cylinder's or cone's distinct ends, a half cylinder's perpendicular ``flat_normal``),
    its material and its coordinates within 10⁶ times the scene's scale; the ``lights``
    array and each light's fields (an attenuation's three coefficients each 0 or in
    [1e-12, 1e12], not all 0; a window's axes not parallel; area lights' strategies and
    point counts), ``[photons]``, unknown keys everywhere and the scene's limits (objects,
    lights, light points, photons). Numbers are finite and in the documented magnitudes
    (docs/hostile-input.md, "Values"), a bool is not a number. Applied in float64, so
    that a scene the loader accepts passes and a scene it refuses raises its first error
    (tests/optics_checks/adapters/test_scene_gate.py).

    Raises
    ------
    ValueError
        One line naming the first field refused.
    """
    root = _Table(scene, "")
    pos, look = _camera(root.table("camera"))
    _image(root.table("image"))
    shading = root.table("shading")
    shading.string("filter", "object", FILTER_MODES)
    shading.finish()
    mats_table = root.table("materials")
    materials = {name: _material(mats_table.table(name)) for name in list(mats_table.data)}
    rows = root.raw("objects", [])
    if not isinstance(rows, list):
        raise _refuse("objects must be an array of tables ([[objects]])")
    scale = float(np.linalg.norm(look - pos))
    _coordinates("camera", {"position": pos.tolist(), "look_at": look.tolist()}, scale)
    if len(rows) > MAX_OBJECTS:
        raise _refuse(f"objects: {len(rows):,} objects, over the limit of {MAX_OBJECTS:,}")
    objects = []
    for k, raw in enumerate(rows):
        t = _Table(raw, f"objects[{k}]")
        kind = _shape(t)
        name = t.string("material")
        if name not in materials:
            known = ", ".join(map(key_name, sorted(materials))) or "none defined"
            raise _refuse(f"{t.name('material')} names an unknown material {show(name)} "
                          f"(known: {known})")
        t.finish()
        _coordinates(f"objects[{k}]", raw, scale)
        objects.append((kind, materials[name]))
    lights = root.raw("lights", [])
    if not isinstance(lights, list):
        raise _refuse("lights must be an array of tables ([[lights]])")
    points = [_light(_Table(raw, f"lights[{k}]")) for k, raw in enumerate(lights)]
    points = [n for n in points if n is not None]  # ambient terms are not lights
    photons = _photons(root.table("photons"), objects) if root.has("photons") else None
    root.finish()
    if len(points) > MAX_LIGHTS:
        raise _refuse(f"lights: {len(points)} lights (ambient terms not counted), over the "
                      f"limit of {MAX_LIGHTS}")
    if sum(points) > MAX_TOTAL_LIGHT_POINTS:
        raise _refuse(f"lights: {sum(points):,} light points in all, over the limit of "
                      f"{MAX_TOTAL_LIGHT_POINTS:,}")
    if photons is not None:
        count, targets = photons
        total = count * len(points) * targets
        if total > MAX_PHOTON_COUNT:
            raise _refuse(f"photons.count: {count:,} photons × {len(points)} lights × "
                          f"{targets} targets = {total:,}, over the limit of "
                          f"{MAX_PHOTON_COUNT:,}")
