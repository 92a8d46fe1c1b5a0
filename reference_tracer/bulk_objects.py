"""Many plain spheres validated column-wise: the fast path of :func:`scene.parse_scene`.

A scene of many objects spends most of its loading time reading them one table at a
time (:class:`~reference_tracer.fields.Table`, a few dozen Python calls per number).
Most such scenes are spheres written the plain way: exactly the keys ``shape``,
``center``, ``radius`` and ``material``, numbers that are TOML floats or integers, a
known material. :func:`plain_spheres` finds those rows, checks all their numbers at
once by the rules the per-object path applies (finite, in the documented magnitudes,
radius > 0, within the scene's coordinate range), and gives them as one block of
arrays (:class:`PlainSpheres`): the centres ``(n, 3)`` and radii ``(n,)``, from which
the World builds its bounds and stacks without a pass per object, and the spheres
themselves, whose ``centre`` is a view of their row of the block (the same numbers
:class:`~reference_tracer.shapes.sphere.Sphere`'s constructor would store).

The rows are told plain by passes that run in C (``map``, ``set``) when every sphere
row of the scene is plain, the usual case; otherwise row by row (:func:`_plain`).
A row that is not such a sphere, or that a check refuses, is left to the per-object
path, which reads it as before: a refused row raises there, with the same message, and
rows before it are all valid either way, so the first error is the same.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import chain, repeat
from typing import Any

import numpy as np

from .limits import MAX_MAGNITUDE, MIN_MAGNITUDE
from .shapes import SHAPES
from .shapes.sphere import Sphere

#: The keys of a plain sphere row (the sphere's fields, its kind and its material).
KEYS = frozenset({"shape", "center", "radius", "material"})
_NUMBER = (float, int)  # exact types: bool is not a number here, as in fields.Table
_NUMBER_TYPES = frozenset(_NUMBER)


@dataclass
class PlainSpheres:
    """The plain sphere rows of a scene's ``objects`` array, as one block.

    Attributes
    ----------
    index : ndarray
        ``(n,)`` int64, their rows in the objects array (ascending).
    centres, radii : ndarray
        ``(n, 3)`` and ``(n,)`` float64, the validated numbers.
    shapes : list of Sphere
        One sphere per row; ``shapes[j].centre`` is a ``(3, 1)`` view of ``centres[j]``.
    materials, params : list
        Per row its material and its validated parameters (as the per-object path
        records them).

    Notes
    -----
    The World reads the arrays instead of the spheres while :meth:`matches` holds; a
    sphere's attributes are never reassigned after parsing (a change in place shows in
    both, the arrays being the spheres' own memory).
    """

    index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    centres: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    shapes: list = field(default_factory=list)
    materials: list = field(default_factory=list)
    params: list = field(default_factory=list)

    def per_row(self, n: int, make) -> list:
        """``make(shape, material, row, params)`` at each of this block's rows of an
        objects array of ``n`` rows, None at the others."""
        out: list = [None] * n
        rows = self.index.tolist()
        for i, obj in zip(rows, map(make, self.shapes, self.materials, rows, self.params),
                          strict=True):
            out[i] = obj
        return out

    def matches(self, objects: Sequence) -> bool:
        """Whether ``objects`` (SceneObject-like: ``.shape``) still hold this block's
        spheres at its rows (a scene rebuilt with other objects, e.g. by
        ``dataclasses.replace``, does not)."""
        rows = self.index.tolist()
        if rows and rows[-1] >= len(objects):
            return False
        got = map(operator.attrgetter("shape"), map(objects.__getitem__, rows))
        return all(map(operator.is_, got, self.shapes))


def _plain(row: Any, materials: dict) -> bool:
    """A row of exactly the plain sphere keys, with number types and a known material."""
    if type(row) is not dict or len(row) != 4 or row.keys() != KEYS:
        return False
    c, m = row["center"], row["material"]
    return (row["shape"] == "sphere" and type(m) is str and m in materials
            and type(c) is list and len(c) == 3 and type(c[0]) in _NUMBER
            and type(c[1]) in _NUMBER and type(c[2]) in _NUMBER
            and type(row["radius"]) in _NUMBER)


def _all_plain(rows: list, materials: dict) -> bool:
    """Whether every row of ``rows`` (dicts whose ``shape`` is the string "sphere") is
    :func:`_plain`, by passes over all of them at once."""
    if not all(map(operator.eq, repeat(KEYS), map(dict.keys, rows))):
        return False
    centres = list(map(operator.itemgetter("center"), rows))
    if set(map(type, centres)) != {list} or set(map(len, centres)) != {3}:
        return False
    numbers = set(map(type, chain.from_iterable(centres)))
    numbers.update(map(type, map(operator.itemgetter("radius"), rows)))
    if not numbers <= _NUMBER_TYPES:
        return False
    names = list(map(operator.itemgetter("material"), rows))
    return set(map(type, names)) == {str} and materials.keys() >= set(names)


def _sphere(centre: np.ndarray, radius: float) -> Sphere:
    """``Sphere(centre, radius)`` for a ``(3, 1)`` float64 centre and a float radius:
    the attributes its constructor stores, without the conversions they no longer need."""
    s = object.__new__(Sphere)
    s.centre, s.radius = centre, radius
    return s


def _params(centre: np.ndarray, radius: float) -> dict:
    return {"shape": "sphere", "center": centre, "radius": radius}


def plain_spheres(rows: Sequence[Any], materials: dict, cap: float) -> PlainSpheres:
    """The rows of ``rows`` that are plain spheres passing every check of the
    per-object path (coordinates within ``cap``), as one block; the others (read them
    per object) are not in it."""
    none = PlainSpheres()
    if SHAPES["sphere"] is not Sphere or tuple(Sphere.fields) != ("center", "radius"):
        return none  # the sphere is read otherwise than this module assumes
    probe = Sphere(np.zeros(3), 1.0)
    if set(vars(probe)) != {"centre", "radius"}:
        return none  # its constructor stores more than _sphere does
    if set(map(type, rows)) <= {dict}:
        kinds = map(dict.get, rows, repeat("shape"))
        idx = [i for i, s in enumerate(kinds) if type(s) is str and s == "sphere"]
        sub = [rows[i] for i in idx]
        if not _all_plain(sub, materials):
            keep = [j for j, row in enumerate(sub) if _plain(row, materials)]
            idx, sub = [idx[j] for j in keep], [sub[j] for j in keep]
    else:
        idx = [i for i, row in enumerate(rows) if _plain(row, materials)]
        sub = [rows[i] for i in idx]
    if not idx:
        return none
    try:  # float(), as fields.to_float converts: an integer past the float range raises
        centres = np.array(list(map(float, chain.from_iterable(
            map(operator.itemgetter("center"), sub)))), dtype=np.float64).reshape(-1, 3)
        radii = np.array(list(map(float, map(operator.itemgetter("radius"), sub))),
                         dtype=np.float64)
    except OverflowError:
        return none
    vals = np.concatenate([centres, radii[:, None]], axis=1)
    mag = np.abs(vals)
    with np.errstate(invalid="ignore"):  # NaN fails every comparison, as it should
        ok = np.all(np.isfinite(vals) & (mag <= MAX_MAGNITUDE)
                    & ((vals == 0.0) | (mag >= MIN_MAGNITUDE)) & (mag <= cap), axis=1)
        ok &= radii > 0.0
    keep = np.flatnonzero(ok)
    if keep.size < len(idx):
        centres, radii = centres[keep], radii[keep]
        idx, sub = [idx[j] for j in keep.tolist()], [sub[j] for j in keep.tolist()]
    if not idx:
        return none
    centres = np.ascontiguousarray(centres)
    r = radii.tolist()
    return PlainSpheres(
        index=np.array(idx, dtype=np.int64), centres=centres, radii=radii,
        shapes=list(map(_sphere, centres.reshape(-1, 3, 1), r)),
        materials=list(map(materials.__getitem__, map(operator.itemgetter("material"), sub))),
        params=list(map(_params, centres, r)))
