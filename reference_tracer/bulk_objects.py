"""Many plain spheres validated column-wise: the fast path of :func:`scene.parse_scene`.

A scene of many objects spends most of its loading time reading them one table at a
time (:class:`~reference_tracer.fields.Table`, a few dozen Python calls per number).
Most such scenes are spheres written the plain way: exactly the keys ``shape``,
``center``, ``radius`` and ``material``, numbers that are TOML floats or integers, a
known material. :func:`plain_spheres` finds those rows, checks all their numbers at
once by the rules the per-object path applies (finite, in the documented magnitudes,
radius > 0, within the scene's coordinate range), and builds their objects with the
same constructor and the same parameters.

A row that is not such a sphere, or that a check refuses, is left to the per-object
path, which reads it as before: a refused row raises there, with the same message, and
rows before it are all valid either way, so the first error is the same.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .limits import MAX_MAGNITUDE, MIN_MAGNITUDE
from .shapes import SHAPES
from .shapes.sphere import Sphere

#: The keys of a plain sphere row (the sphere's fields, its kind and its material).
KEYS = frozenset({"shape", "center", "radius", "material"})
_NUMBER = (float, int)  # exact types: bool is not a number here, as in fields.Table


def _plain(row: Any, materials: dict) -> bool:
    """A row of exactly the plain sphere keys, with number types and a known material."""
    if type(row) is not dict or len(row) != 4 or row.keys() != KEYS:
        return False
    c, m = row["center"], row["material"]
    return (row["shape"] == "sphere" and type(m) is str and m in materials
            and type(c) is list and len(c) == 3 and type(c[0]) in _NUMBER
            and type(c[1]) in _NUMBER and type(c[2]) in _NUMBER
            and type(row["radius"]) in _NUMBER)


def plain_spheres(rows: Sequence[Any], materials: dict, cap: float) -> list[tuple | None]:
    """Per row, ``(shape, material, params)`` of a plain sphere that passes every check
    of the per-object path (coordinates within ``cap``), else None (read it per object).
    """
    out: list[tuple | None] = [None] * len(rows)
    if SHAPES["sphere"] is not Sphere or tuple(Sphere.fields) != ("center", "radius"):
        return out  # the sphere is read otherwise than this module assumes
    idx = [i for i, row in enumerate(rows) if _plain(row, materials)]
    if not idx:
        return out
    try:  # float(), as fields.to_float converts: an integer past the float range raises
        vals = np.array([[float(x) for x in rows[i]["center"]] + [float(rows[i]["radius"])]
                         for i in idx], dtype=np.float64)
    except OverflowError:
        return out
    mag = np.abs(vals)
    with np.errstate(invalid="ignore"):  # NaN fails every comparison, as it should
        ok = np.all(np.isfinite(vals) & (mag <= MAX_MAGNITUDE)
                    & ((vals == 0.0) | (mag >= MIN_MAGNITUDE)) & (mag <= cap), axis=1)
        ok &= vals[:, 3] > 0.0
    for j in np.flatnonzero(ok).tolist():
        i = idx[j]
        center, radius = vals[j, :3].copy(), float(vals[j, 3])
        params = {"center": center, "radius": radius}
        out[i] = (Sphere(**params), materials[rows[i]["material"]], {"shape": "sphere", **params})
    return out
