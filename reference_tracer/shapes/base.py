"""The contract every shape satisfies, and the registry that finds them.

A shape module declares, on its class, everything the rest of the tracer needs:

``kind``
    Its name in scene files (``shape = "sphere"``).
``fields``
    Its scene keys, in order, as :class:`Field` readers built from the validators of
    :class:`reference_tracer.fields.Table`; the keys are the constructor's keyword
    arguments. Declaring ``fields`` registers the class in :data:`SHAPES`.
``max_roots``, ``closed``, ``convex``, ``flat``
    Its capabilities (below); ``bounding_sphere`` gives its bounds.
``povray(params, sdl)``
    Its POV-Ray 3.7 SDL (``None``: no POV-Ray counterpart).

A shape answers three questions for a batch of rays or points, all as ``(3, N)``
float64 structure-of-arrays batches (see :mod:`reference_tracer.vec`):

``roots(o, d)``
    Every ray parameter ``t`` at which the ray ``o + t d`` (``d`` unit) crosses the
    surface, as a ``(K, N)`` array sorted ascending along axis 0 and padded with
    ``+inf`` (``K = max_roots``). Negative roots are included; callers keep the ones
    in their own ``(t_min, t_max)`` window. Nearest-hit search and the crossing count
    of coloured shadows (one filter per surface crossing) both come from this one query.
``normal(p)``
    The unit outward geometric normal at points ``p`` on the surface.
``refine(p)``
    ``p`` moved onto the surface (a projection), so that the hit point's error is a
    few ulps of ``max |p_i|`` whatever the ray's origin distance; the ray-spawning
    offset of :func:`reference_tracer.rays.spawn` is sized for that error.

``closed`` shapes bound a solid and answer ``contains(p)``; that is what carries a
medium (an index of refraction) and what lets a transparent blocker filter once per
object. ``convex`` shapes are never re-hit by a ray leaving them outward (``flat``
ones from either side): the pbrt "reintersect" property, which the tests check.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .. import precision
from ..registry import Registry, register
from ..vec import cols, dot, norm

if TYPE_CHECKING:
    from ..fields import Table
    from ..povray.export import SdlWriter

#: kind -> shape class; filled by :meth:`Shape.__init_subclass__` for every class that
#: declares ``fields``. Each shape lives in the module named by its kind, imported when
#: the kind is first looked up (:class:`reference_tracer.registry.Registry`).
SHAPES: Registry = Registry("reference_tracer.shapes", skip={"base"})


@dataclass(frozen=True)
class Field:
    """One scene key of a shape: its value kind and how a
    :class:`~reference_tracer.fields.Table` reads it (``default`` None: required).

    ``kind`` is one of ``point`` (a position), ``vector`` (a displacement whose length
    matters), ``direction`` (only its direction matters), ``length``, ``size`` (one or
    three lengths) and ``flag``: the value kinds the checks' shape oracles declare too.
    """

    kind: str
    read: Callable[[Table, str, Any], Any]
    default: Any = None

    def __call__(self, t: Table, key: str) -> Any:
        return self.read(t, key, self.default)


def point(default: Any = None) -> Field:
    """A finite 3-vector (a position)."""
    return Field("point", lambda t, k, d: t.vector(k, d), default)


def vector(default: Any = None) -> Field:
    """A finite, non-zero 3-vector whose length matters (an edge)."""
    return Field("vector", lambda t, k, d: t.vector(k, d, nonzero=True), default)


def direction(default: Any = None) -> Field:
    """A finite, non-zero 3-vector (normalised by the shape)."""
    return Field("direction", lambda t, k, d: t.vector(k, d, nonzero=True), default)


def length(default: Any = None) -> Field:
    """A finite number > 0."""
    return Field("length", lambda t, k, d: t.number(k, d, min=0.0, min_exclusive=True), default)


def size3(default: Any = None) -> Field:
    """A number > 0, or three (per-axis sizes)."""
    return Field("size", lambda t, k, d: t.size3(k, d), default)


def flag(default: bool) -> Field:
    """A TOML boolean."""
    return Field("flag", lambda t, k, d: t.boolean(k, d), default)


class ShapeParameterError(ValueError):
    """A shape parameter that passed type checks but is geometrically invalid.

    ``field`` names the parameter, so the scene loader can report
    ``objects[3].apex must differ from base``.
    """

    def __init__(self, field: str, message: str):
        super().__init__(f"{field} {message}")
        self.field = field
        self.message = message


@dataclass(frozen=True)
class BoundingSphere:
    """Centre ``(3, 1)`` column and radius of a sphere that encloses a bounded shape."""

    centre: np.ndarray
    radius: float


class Shape:
    """Base class; subclasses set ``kind``, ``fields``, ``max_roots`` and ``closed``."""

    kind: str = "shape"
    #: Scene keys in order (see the module docstring); the constructor's keywords.
    fields: ClassVar[Mapping[str, Field]] = {}
    max_roots: int = 2
    closed: bool = True
    #: A ray leaving the surface into the outside never meets it again: closed convex
    #: solids (from outside) and flat shapes (from either side). Lets shadow rays skip
    #: testing a shape against its own lit points.
    convex: bool = False
    flat: bool = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "fields" in vars(cls):
            register(SHAPES, cls, "shape kind")

    @classmethod
    def read(cls, t: Table) -> dict[str, Any]:
        """The validated constructor arguments given by the scene table ``t``."""
        return {key: f(t, key) for key, f in cls.fields.items()}

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Shape:
        """The shape built from a parameter mapping (keys outside ``fields`` ignored)."""
        return cls(**{k: params[k] for k in cls.fields if k in params})

    @classmethod
    def povray(cls, p: Mapping[str, Any], sdl: SdlWriter) -> tuple[str, str] | None:
        """The opening of the POV-Ray object for parameters ``p`` and its trailing
        transform (docs/povray-semantics.md §7); None when POV-Ray has no such shape."""
        return None

    def roots(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def normal(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def refine(self, p: np.ndarray) -> np.ndarray:
        """Default: the hit point as computed (shapes with a cheap projection override)."""
        return p

    def contains(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError(f"{self.kind} is not a closed shape")

    def bounding_sphere(self) -> BoundingSphere | None:
        """A sphere enclosing the shape, or None when it is unbounded (plane)."""
        return None

    def may_shadow(self, p: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray | None:
        """For an unbounded shape: which points ``p`` (3, N) it may shadow from a light
        inside the sphere (centre, radius); None when it cannot tell (test every ray).
        Bounded shapes are culled by their bounding sphere instead."""
        return None

    def supports(self, p: np.ndarray) -> np.ndarray | None:
        """Which points ``p`` (3, N) of the surface have a tangent plane that supports the
        solid (all of it on the inner side), so that a ray leaving them outward never
        meets the shape again; None when the shape cannot tell. Convex shapes need no
        such test (``convex``); a torus is supported on its outer half."""
        return None

    def occludes(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray) -> np.ndarray | None:
        """Which segments ``o + t·d``, ``0 < t < t_max``, surely cross the surface of this
        closed solid, decided without the roots (None: the shape offers no such test).

        A ``True`` must be certain, with a margin far above the roots' rounding: then
        :meth:`roots` finds a crossing in ``(0, t_max)`` too, and an opaque solid's
        shadow ray is blocked either way (the image cannot change). ``False`` only
        means "ask :meth:`roots`". Worth it only where the roots are costly (a quartic).
        """
        return None

    def clears(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray) -> np.ndarray | None:
        """Which segments ``o + t·d``, ``0 < t < t_max``, surely miss this closed solid,
        decided without the roots (None: the shape offers no such test).

        The mirror of :meth:`occludes`: a ``True`` must be certain, with a margin far
        above the roots' rounding, so that :meth:`roots` finds no crossing in
        ``(0, t_max)`` either; ``False`` only means "ask :meth:`roots`".
        """
        return None

    def separated(self, o: np.ndarray, p: np.ndarray, centre: np.ndarray,
                  radius: float) -> np.ndarray | None:
        """Which hits' shadow segments surely miss this flat shape, decided by its plane:
        the segments of hit ``p[:, j]`` start at the spawned origin ``o[:, j]`` and go
        along directions computed from ``p[:, j]`` toward points of the light's sphere
        (centre, radius). None: the shape offers no such test.

        A ``True`` must be certain for the roots as computed, so that skipping the shape
        for those segments cannot change a shadow (docs/architecture.md, "Flat shapes
        behind their plane"). ``False`` only means "ask :meth:`roots`".
        """
        return None

    def magnitude(self) -> float:
        """Size of the numbers the shape's roots are computed from (its bounding sphere's
        farthest coordinate); the spawn offset covers rounding at that magnitude, not
        only at the hit point's (a point near the middle of a cylinder 1e7 long carries
        the error of coordinates near 1e7)."""
        bs = self.bounding_sphere()
        if bs is None:
            return 0.0
        return float(np.max(np.abs(bs.centre))) + bs.radius


def plane_side(n: np.ndarray, p: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """Per point ``p`` (3, M), the sign every computed ``n̂·ω`` has for the unit directions
    ω from the point to any point of the sphere (centre, radius): +1 or −1 where all are
    strictly of that sign, 0 where that is not certain.

    The sphere's side of the plane through p with unit normal ``n``, with the margin of
    ``shadows._light_side``: ``max(1e-9, 64ε)`` of the distance plus 64ε of the
    coordinates, far above the rounding of a light point, of ``q − p``, of its
    normalisation and of the dot product (about 10ε of |q − p| in all;
    docs/architecture.md, "Flat shapes behind their plane").
    """
    eps = precision.of(p).eps
    v = centre - p
    height = dot(n, v)
    scale = np.max(np.abs(p), axis=0) + float(np.max(np.abs(centre)))
    margin = radius + max(1e-9, 64.0 * eps) * (norm(v) + radius) + 64.0 * eps * scale
    return np.where(height > margin, 1, np.where(height < -margin, -1, 0)).astype(np.int8)


def clear_separated(shapes: list[Shape], masks: list[np.ndarray | None], hits,
                    origin: np.ndarray | None, side: np.ndarray | None, centre: np.ndarray,
                    radius: float) -> None:
    """Clear, in the occluder ``masks`` of ``hits`` (one per shape, as
    ``World.occluder_masks`` gives them), the hits whose every shadow segment a flat shape's
    plane keeps off it (:meth:`Shape.separated`), where the hit's spawned origin is known:
    ``origin`` (3, M), one per hit, or ``side`` (+1, −1 where POV-Ray's grid leaves on one
    side, 0 unknown). The bounding-sphere cone test cannot do it: a ground disk's bounding
    sphere holds the points above it (docs/architecture.md, "Flat shapes behind their
    plane"). Called by ``shadows.Visibility``; the masks are replaced, never edited.
    """
    known = None
    if origin is None:
        if side is None:
            return
        origin = cols(hits.origins, np.arange(hits.size) + hits.size * (side < 0))
        known = side != 0
    for i, shape in enumerate(shapes):
        mk = masks[i]
        if mk is None or not shape.flat:
            continue
        idx = np.flatnonzero(mk if known is None else mk & known)
        if idx.size == 0:
            continue
        sep = shape.separated(cols(origin, idx), cols(hits.point, idx), centre, radius)
        if sep is not None and sep.any():
            mk = mk.copy()
            mk[idx[sep]] = False
            masks[i] = mk
