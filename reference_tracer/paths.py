"""Follow one ray through a scene: refractions, total internal reflections, mirrors.

:func:`trace_path` is the single-ray, single-branch counterpart of the integrator's
wavefront, with the very same media rules (:class:`reference_tracer.media.Media`: the
stack of transparent solids the ray is inside, touching solids included). At a
transparent surface the path takes the transmitted branch, or the reflected one under
total internal reflection; at an opaque mirror (``kr > 0``) it reflects; any other
surface absorbs it. Used by the lab bench simulation (:mod:`optics_checks.lab.simulate`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .media import Media
from .optics import reflect, refract
from .scene import Scene
from .vec import column, normalize
from .world import World

#: What happened at the end of a segment.
EVENTS = ("refract", "tir", "reflect", "absorb", "escape")


@dataclass(frozen=True)
class Segment:
    """One straight piece of a ray path and what happened where it ended.

    Attributes
    ----------
    origin, direction : ndarray, shape (3,)
        Start (a spawned origin after the first segment) and unit direction.
    obj : int
        Index of the object hit (``scene.objects[obj]``), -1 when the ray escapes.
    t : float
        Distance to the hit (inf on escape).
    point, normal : ndarray, shape (3,) or None
        Refined hit point and the unit geometric normal turned to face the ray
        (``normal·direction ≤ 0``); None on escape.
    n1, n2 : float
        Indices of refraction before and after the surface (``n2 = n1`` when the ray
        does not cross it: TIR, mirror, absorption, escape).
    tir : bool
        Total internal reflection occurred at the hit.
    event : str
        One of :data:`EVENTS`.
    """

    origin: np.ndarray
    direction: np.ndarray
    obj: int
    t: float
    point: np.ndarray | None
    normal: np.ndarray | None
    n1: float
    n2: float
    tir: bool
    event: str


def trace_path(scene: Scene, origin, direction, max_segments: int = 16) -> list[Segment]:
    """Follow one ray until it escapes, is absorbed, or ``max_segments`` are traced.

    Parameters
    ----------
    scene : Scene
        A parsed scene (:func:`reference_tracer.scene.parse_scene`).
    origin, direction : array_like, shape (3,)
        Ray start and direction (normalised here).
    max_segments : int
        Upper bound on the number of segments returned.

    Returns
    -------
    list of Segment
        In order; the last one has ``event == "escape"`` unless the path was absorbed
        or cut at ``max_segments``. The direction leaving a surface is the next
        segment's ``direction``.
    """
    world = World(scene)
    media = Media(world)
    o = column(origin).astype(np.float64)
    d = normalize(column(direction).astype(np.float64))
    stack, depth = media.starting(o, 1)
    path: list[Segment] = []
    while len(path) < max_segments:
        n_here = float(media.index(stack, depth)[0])
        hits = world.intersect(o, d)
        if hits.size == 0:
            path.append(Segment(o[:, 0], d[:, 0], -1, np.inf, None, None, n_here, n_here,
                                False, "escape"))
            break
        i, t = int(hits.obj[0]), float(hits.t[0])
        p, n_face, entering = hits.point, hits.facing, hits.front
        n1 = n2 = n_here
        tir = False
        if hits.kt[0] > 0.0:
            new_stack, new_depth, n1_a, n2_a = media.cross(stack, depth, hits.obj, entering,
                                                           p, n_face)
            n1, n2 = float(n1_a[0]), float(n2_a[0])
            if n1 == n2:
                d_new = d
            else:
                d_new, tir_arr = refract(d, n_face, n1 / n2)  # Snell, docs/chapter-formulas.md §11
                tir = bool(tir_arr[0])
            event = "tir" if tir else "refract"
            if tir:
                n2 = n1
            else:
                stack, depth = new_stack, new_depth
        elif hits.kr[0] > 0.0:
            d_new, event = reflect(d, n_face), "reflect"  # docs/chapter-formulas.md §11
        else:
            path.append(Segment(o[:, 0], d[:, 0], i, t, p[:, 0], n_face[:, 0], n1, n2, False,
                                "absorb"))
            break
        path.append(Segment(o[:, 0], d[:, 0], i, t, p[:, 0], n_face[:, 0], n1, n2, tir, event))
        d = normalize(d_new)
        o = hits.spawn(d)
    return path
