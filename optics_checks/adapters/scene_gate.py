"""The peers' scene gate: a scene the format refuses raises ``ValueError`` before any
physically based peer (Mitsuba, Cycles, LuxCore) translates it, as the protocol's
``render`` promises (docs/optics-checks.md).

It restates the reference loader's rules on purpose: ``optics_checks`` reaches the tracer
only through its adapters, and these peers never load it.
``tests/optics_checks/adapters/test_scene_gate.py`` keeps the two in step (the same
acceptance, and the same message where the loader's first error is a field read here).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from safe_io.text import one_line, show

#: The documented attenuation range (docs/scene-format.md, [[lights]]): each coefficient 0 or
#: in it, not all 0.
ATTENUATION_RANGE = (1e-12, 1e12)
#: The documented magnitudes of every other number (docs/hostile-input.md, "Values"): 0 or
#: in this range, finite.
MAGNITUDES = (1e-30, 1e30)
#: Relative threshold below which a rectangle's edges or a window light's axes are parallel.
PARALLEL = 1e-12


def _length(v: Any) -> float:
    """``sqrt(x² + y² + z²)`` as the reference evaluates it (directly; ``hypot`` where the
    squares would overflow or underflow)."""
    x, y, z = (float(c) for c in v)
    s2 = x * x + y * y + z * z
    return math.sqrt(s2) if 1e-280 < s2 < 1e280 else math.hypot(x, y, z)


def _cross(a: Any, b: Any) -> tuple[float, float, float]:
    a, b = [float(c) for c in a], [float(c) for c in b]
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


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


def _required(t: Mapping[str, Any], key: str, name: str) -> Any:
    if key not in t:
        raise _refuse(f"{name} is required")
    return t[key]


def _vector(t: Mapping[str, Any], key: str, path: str, default: Any = None, *,
            nonzero: bool = False, nonnegative: bool = False,
            magnitudes: bool = True) -> tuple[float, float, float]:
    """Three finite numbers (the reference's ``Table.vector``, in its order of checks)."""
    name = f"{path}.{key}"
    v = _required(t, key, name) if default is None else t.get(key, default)
    if not isinstance(v, list | tuple) or len(v) != 3 or not all(map(_is_number, v)):
        raise _refuse(f"{name} must be a list of 3 numbers (got {show(v)})")
    x, y, z = (_finite(c, name) for c in v)
    if nonzero and not (x or y or z):
        raise _refuse(f"{name} must not be the zero vector")
    if nonnegative and (x < 0.0 or y < 0.0 or z < 0.0):
        raise _refuse(f"{name} components must be >= 0 (got {show(v)})")
    if magnitudes:
        for c in (x, y, z):
            _magnitude(c, name)
    return x, y, z


def _length_field(t: Mapping[str, Any], key: str, path: str) -> float:
    """A required finite number > 0 in the documented magnitudes (a shape's ``length``)."""
    name = f"{path}.{key}"
    v = _required(t, key, name)
    if not _is_number(v):
        raise _refuse(f"{name} must be a number (got {show(v)})")
    x = _finite(v, name)
    if x <= 0.0:
        raise _refuse(f"{name} must be > 0 (got {x:g})")
    _magnitude(x, name)
    return x


def _rows(scene: Mapping[str, Any], key: str) -> list:
    rows = scene.get(key, [])
    if not isinstance(rows, list):
        raise _refuse(f"{key} must be an array of tables ([[{key}]])")
    return rows


def _row(row: Any, path: str) -> Mapping[str, Any]:
    if not isinstance(row, Mapping):
        raise _refuse(f"{path} must be a table (got {type(row).__name__} {show(row)})")
    return row


def _attenuation(light: Mapping[str, Any], path: str) -> None:
    name = f"{path}.attenuation"
    v = _vector(light, "attenuation", path, [1.0, 0.0, 0.0], nonnegative=True,
                magnitudes=False)
    if not any(v):
        raise _refuse(f"{name} must not be all zero")
    lo, hi = ATTENUATION_RANGE
    if any(c != 0.0 and (c < lo or c > hi) for c in v):
        raise _refuse(f"{name} coefficients must each be 0 or in [{lo:g}, {hi:g}] "
                      f"(got {show(list(v))})")


def refuse_forbidden(scene: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` for a scene the format refuses (docs/scene-format.md), as the
    protocol's ``render`` promises, before anything is translated: the rules the peers'
    translation would otherwise pass over silently (a light it does not translate, a shape
    it approximates). Applied exactly as the reference applies them, in float64:

    * a light's ``attenuation``: three numbers, each 0 or in [1e-12, 1e12], not all 0
      (a negative one is refused);
    * a torus: ``minor_radius < major_radius``;
    * a rectangle: ``|edge1 × edge2| > 1e-12·(|edge1|·|edge2|)``;
    * a window light: ``|axis1 × axis2| > 1e-12·|axis1|·|axis2|``.

    The fields these rules read are first checked as the reference's loader checks them,
    with its messages (one line naming the field, e.g. ``lights[2].attenuation must be a
    list of 3 numbers (got [[1], 0, 0])``): ``objects`` and ``lights`` arrays of tables;
    a torus's radii and a rectangle's edges and a window's axes present, numbers (a bool is
    not one), finite, in the documented magnitudes (docs/hostile-input.md, "Values"), radii
    > 0 and edges and axes nonzero; an attenuation three finite numbers. Objects before
    lights and each table's fields in the reference's order, so that where the reference's
    first error is one of these, this raises the same message
    (tests/optics_checks/adapters/test_scene_gate.py). Every other field is
    left to the translation, which reads only the subset it expresses.

    Raises
    ------
    ValueError
        One line naming the first field refused.
    """
    if not isinstance(scene, Mapping):
        raise _refuse(f"the scene must be a table (got {type(scene).__name__} {show(scene)})")
    for k, raw in enumerate(_rows(scene, "objects")):
        path = f"objects[{k}]"
        obj = _row(raw, path)
        kind = obj.get("shape")
        if kind == "torus":
            major = _length_field(obj, "major_radius", path)
            minor = _length_field(obj, "minor_radius", path)
            if not minor < major:
                raise _refuse(f"{path}.minor_radius must be < major_radius (got "
                              f"{minor} >= {major})")
        elif kind == "rectangle":
            e1 = _vector(obj, "edge1", path, nonzero=True)
            e2 = _vector(obj, "edge2", path, nonzero=True)
            if _length(_cross(e1, e2)) <= PARALLEL * (_length(e1) * _length(e2)):
                raise _refuse(f"{path}.edge2 must not be parallel to edge1")
    for k, raw in enumerate(_rows(scene, "lights")):
        path = f"lights[{k}]"
        light = _row(raw, path)
        if light.get("type") == "window":
            a1 = _vector(light, "axis1", path, nonzero=True)
            a2 = _vector(light, "axis2", path, nonzero=True)
            if _length(_cross(a1, a2)) <= PARALLEL * _length(a1) * _length(a2):
                raise _refuse(f"{path}.axis2 must not be parallel to axis1")
        if "attenuation" in light:
            _attenuation(light, path)
