"""Many shapes of one kind queried as one: a shape whose parameters are arrays.

A sphere's queries (roots, normal, refine) are elementwise in its centre and radius, so
the spheres met by a batch of (ray, object) pairs can be queried in one call: a
:class:`~reference_tracer.shapes.sphere.Sphere` whose ``centre`` is ``(3, P)`` and whose
``radius`` is ``(P,)``, one column per pair. Each element is computed by the same
operations on the same numbers as a call on that one sphere, so the bits are the same.
Shapes of other kinds are queried one object at a time.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from .shapes.base import Shape
from .shapes.sphere import Sphere

#: Shape classes whose queries are elementwise in these parameters (exact classes: a
#: subclass may compute differently).
STACKABLE: dict[type, tuple[str, ...]] = {Sphere: ("centre", "radius")}
_FLOAT64 = np.dtype(np.float64)  # a Python float's, without an array per value


class Stacks:
    """The objects of a scene grouped for batched queries (see module doc)."""

    def __init__(self, shapes: Sequence[Shape], plain=None):
        """``plain``: a :class:`~reference_tracer.bulk_objects.PlainSpheres` of these
        shapes; when its rows are all the spheres, their stack is its arrays."""
        self.shapes = shapes
        k = len(shapes)
        self.group = np.full(k, -1, dtype=np.int64)  # stack of each object, -1: none
        self.pos = np.zeros(k, dtype=np.int64)  # its column in the stack
        self.stacks: list[tuple[Shape, dict[str, np.ndarray]]] = []
        for cls, params in STACKABLE.items():
            members = [i for i, s in enumerate(shapes) if type(s) is cls]
            if not members:
                continue
            if cls is Sphere and plain is not None and len(members) == plain.index.size:
                arrays = {"centre": plain.centres.T.copy(), "radius": plain.radii}
                self._add(members, shapes[members[0]], arrays)
                continue
            arrays = {}
            for name in params:
                vals = [getattr(shapes[i], name) for i in members]
                if len({_FLOAT64 if type(v) is float else np.asarray(v).dtype
                        for v in vals}) != 1:
                    continue  # mixed precisions: a stack would change the arithmetic
                arrays[name] = (np.concatenate(vals, axis=1) if np.ndim(vals[0]) == 2
                                else np.array(vals))
            if len(arrays) == len(params):
                self._add(members, shapes[members[0]], arrays)

    def _add(self, members: list[int], model: Shape, arrays: dict[str, np.ndarray]) -> None:
        self.group[members] = len(self.stacks)
        self.pos[members] = np.arange(len(members))
        self.stacks.append((model, arrays))

    def groups(self, obj: np.ndarray) -> Iterator[tuple[np.ndarray, Shape]]:
        """Split pairs by object ``obj`` (P,) into ``(selection, shape)``: one stacked
        shape per stackable kind (a column per selected pair), one shape per other object."""
        g = self.group[obj]
        for gid, (model, arrays) in enumerate(self.stacks):
            sel = np.flatnonzero(g == gid)
            if sel.size:
                yield sel, _stacked(model, arrays, self.pos[obj[sel]])
        rest = np.flatnonzero(g < 0)
        if rest.size:
            rest = rest[np.argsort(obj[rest], kind="stable")]
            ids = obj[rest]
            cut = np.flatnonzero(ids[1:] != ids[:-1]) + 1
            for sel in np.split(rest, cut):
                yield sel, self.shapes[int(obj[sel[0]])]


def _stacked(model: Shape, arrays: dict[str, np.ndarray], cols: np.ndarray) -> Shape:
    """A copy of ``model`` whose stacked parameters are the columns ``cols``."""
    out = object.__new__(type(model))
    out.__dict__.update(model.__dict__)
    for name, a in arrays.items():
        setattr(out, name, np.take(a, cols, axis=-1))
    return out
