"""This project's TOML scenes as renderer-neutral parts: the shared half of every peer's ``render``.

A physically based renderer (Mitsuba 3, Cycles, LuxCore) reproduces the chapter's images
only for scenes whose appearance does not depend on the chapter's shading model. This
module decides that subset once, for every such adapter, and hands each a neutral
description (:class:`Translation`) that the adapter maps to its native scene:

=====================================  ==================================================
project                                neutral part
=====================================  ==================================================
camera (pinhole, horizontal fov)       :class:`Camera` (position, look_at, up, fov)
``max_depth`` (camera rays level 1)    ``max_depth``: an emitter seen after k bounces
                                       needs k + 1 (the peers' path length)
background colour                      ``background`` (a constant environment)
ambient-only material (ka > 0 only)    ``emitter``: black surface emitting radiance
                                       ka·P·(Σ ambient), on the side of the normal
mirror (kr > 0 only)                   ``mirror``, perfect, reflectance kr, two-sided
clear glass (kt = 1, colour white)     ``glass`` of index ior: **with Fresnel** in every
                                       peer (partial reflection at every crossing)
black (all zero)                       ``black``
sphere                                 ``sphere`` (centre, radius)
rectangle, disk, box, plane            ``rectangle`` / ``disk`` / ``cube``: the canonical
                                       [-1, 1]² square, unit disk, [-1, 1]³ cube placed
                                       by a 4×4 ``to_world``; a plane is a rectangle
                                       10⁴ units across centred under the camera
cylinder                               ``cylinder`` (open, p0, p1, radius) + two disks
                                       when capped
=====================================  ==================================================

Everything else raises :class:`Inexpressible` (a :class:`~optics_checks.protocol.SkipCheck`,
so a check meeting it is reported as skipped with the reason): the chapter's Lambert and
Blinn terms, lights lighting them, tinted or partial transparency, kr with kt, cone, torus
and half-cylinder shapes. :data:`RENDER_LIMITS` names the properties of the translated
scenes that differ from the chapter, for checks that depend on them.

``physical=True`` (the speed-error study's opt-in, never used by ``optics-checks run``)
also accepts a ``kd``-only material as a Lambertian surface of albedo kd·P, and point and
``window`` lights as the renderer's point and area lights (:class:`Light`). That is the
*renderer's* light transport, not the chapter's (a window light there has no cosine at
the emitter); :mod:`optics_checks.speed_error` predicts it with its own closed form.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..protocol import SkipCheck
from .scene_gate import refuse_forbidden

#: Half-size of the rectangle standing in for an infinite plane.
PLANE_HALF = 5e3

#: What the translation cannot reproduce, by the name checks ask for.
RENDER_LIMITS = {
    "chapter_shading": "a physically based renderer has no chapter shading model (Lambert "
                       "without 1/π, Blinn highlights, ambient term, lights without "
                       "radiometric falloff)",
    "fresnel_free_glass": "a physically based dielectric always applies Fresnel: the "
                          "transmitted share fades continuously to 0 at the critical angle, "
                          "so a kt = 1, kr = 0 glass's sharp TIR switch is not expressible",
}


class Inexpressible(SkipCheck):
    """A scene feature a physically based renderer cannot express (message = which)."""


@dataclass(frozen=True)
class Camera:
    """Pinhole camera: ``fov`` is the horizontal field of view in degrees."""

    position: np.ndarray
    look_at: np.ndarray
    up: np.ndarray
    fov: float

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Unit ``right, up, forward`` (3,) of the image plane (right-handed, up ⟂ forward)."""
        fwd = self.look_at - self.position
        fwd = fwd / np.linalg.norm(fwd)
        right = np.cross(fwd, self.up)
        right = right / np.linalg.norm(right)
        return right, np.cross(right, fwd), fwd


@dataclass(frozen=True)
class Material:
    """One translated material: ``kind`` in black, emitter, mirror, glass, lambert.

    ``rgb`` is the emitter's radiance, the mirror's reflectance or the Lambertian albedo;
    ``ior`` the glass index.
    """

    kind: str
    rgb: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ior: float = 1.0


@dataclass(frozen=True)
class Primitive:
    """One renderer primitive: ``kind`` in sphere, rectangle, disk, cube, cylinder.

    ``sphere``: ``center``, ``radius``; ``cylinder``: ``p0``, ``p1``, ``radius`` (open);
    the others: ``to_world`` (4, 4) placing the canonical [-1, 1]² square (normal +z),
    unit disk (normal +z) or [-1, 1]³ cube. ``plane``: the rectangle stands in for an
    infinite plane (:data:`PLANE_HALF`, centred under the camera).
    """

    kind: str
    center: np.ndarray | None = None
    radius: float = 0.0
    p0: np.ndarray | None = None
    p1: np.ndarray | None = None
    to_world: np.ndarray | None = None
    plane: bool = False


@dataclass(frozen=True)
class Light:
    """A light of ``physical=True`` translations: ``point`` (radiant intensity ``rgb`` in
    W/sr, at ``position``) or ``area`` (a one-sided emitting rectangle ``to_world`` of
    radiance ``rgb``, emitting toward its +z)."""

    kind: str
    rgb: tuple[float, float, float]
    position: np.ndarray | None = None
    to_world: np.ndarray | None = None


@dataclass
class Translation:
    """A scene in neutral parts, for an adapter to map one to one."""

    camera: Camera
    width: int
    height: int
    max_depth: int
    background: np.ndarray
    #: ``(k, j, primitive, material)``: primitive j of ``objects[k]``.
    objects: list[tuple[int, int, Primitive, Material]] = field(default_factory=list)
    lights: list[Light] = field(default_factory=list)


def frame_matrix(origin, x, y, z) -> np.ndarray:
    """The 4×4 affine matrix with columns ``x, y, z`` and translation ``origin``."""
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, origin
    return m


def basis(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A right-handed orthonormal ``s, t, n`` around ``normal`` (Duff et al. 2017)."""
    from .mitsuba import orthonormal_frame  # numpy only; Mitsuba is imported lazily there

    nz = np.asarray(normal, dtype=np.float64)
    nz = nz / np.linalg.norm(nz)
    s, t = orthonormal_frame(nz[None])
    return s[0], t[0], nz


def material(name: str, m: Mapping[str, Any], ambient: np.ndarray,
             physical: bool = False) -> Material:
    """The translated material, or :class:`Inexpressible` (see the module docstring)."""
    get = lambda k, d=0.0: float(m.get(k, d))  # noqa: E731
    color = np.asarray(m.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
    ka, kd, ks = get("ka", 0.2), get("kd", 0.8), get("ks", 0.5)
    kr, kt = get("kr"), get("kt")
    glow = ka * color * ambient
    if physical and kd > 0.0 and ks == 0.0 and kr == 0.0 and kt == 0.0 \
            and not np.any(glow > 0.0):
        albedo = kd * color
        if np.any(albedo > 1.0):
            raise Inexpressible(f"material {name!r}: albedo kd·P > 1 ({albedo.tolist()})")
        return Material("lambert", tuple(albedo.tolist()))
    if kd > 0.0 or ks > 0.0:
        raise Inexpressible(f"material {name!r}: kd/ks shading "
                            f"({RENDER_LIMITS['chapter_shading']})")
    if kr > 0.0 or kt > 0.0:
        if np.any(glow > 0.0):
            raise Inexpressible(f"material {name!r}: an emitting mirror or glass")
        if kr > 0.0 and kt > 0.0:
            raise Inexpressible(f"material {name!r}: kr and kt together")
        if kr > 0.0:
            return Material("mirror", (kr, kr, kr))
        if kt != 1.0 or np.any(color != 1.0):
            raise Inexpressible(f"material {name!r}: tinted or partial transparency "
                                f"(kt·P = {(kt * color).tolist()})")
        return Material("glass", ior=get("ior", 1.0))
    if np.any(glow > 0.0):
        return Material("emitter", tuple(glow.tolist()))
    return Material("black")


def primitives(obj: Mapping[str, Any], camera_pos: np.ndarray) -> list[Primitive]:
    """The primitives of one object, or :class:`Inexpressible`."""
    kind = obj["shape"]
    if kind == "sphere":
        return [Primitive("sphere", center=np.asarray(obj["center"], np.float64),
                          radius=float(obj["radius"]))]
    if kind == "rectangle":
        c, e1, e2 = (np.asarray(obj[k], np.float64) for k in ("corner", "edge1", "edge2"))
        nz = np.cross(e1, e2)
        return [Primitive("rectangle", to_world=frame_matrix(
            c + (e1 + e2) / 2, e1 / 2, e2 / 2, nz / np.linalg.norm(nz)))]
    if kind == "disk":
        return [_disk(obj["center"], obj["normal"], float(obj["radius"]))]
    if kind == "box":
        size = np.broadcast_to(np.asarray(obj["size"], np.float64), (3,))
        return [Primitive("cube", to_world=frame_matrix(
            obj["center"], [size[0] / 2, 0, 0], [0, size[1] / 2, 0], [0, 0, size[2] / 2]))]
    if kind == "plane":
        s, t, nz = basis(obj["normal"])
        p0 = np.asarray(obj.get("point", [0.0, 0.0, 0.0]), np.float64)
        centre = camera_pos - ((camera_pos - p0) @ nz) * nz  # under the camera
        return [Primitive("rectangle", plane=True,
                          to_world=frame_matrix(centre, PLANE_HALF * s, PLANE_HALF * t, nz))]
    if kind == "cylinder":
        base, top = (np.asarray(obj[k], np.float64) for k in ("base", "top"))
        r = float(obj["radius"])
        out = [Primitive("cylinder", p0=base, p1=top, radius=r)]
        if obj.get("capped", True):
            out += [_disk(base, base - top, r), _disk(top, top - base, r)]
        return out
    raise Inexpressible(f"shape {kind!r} has no primitive in a physically based peer")


def _disk(center, normal, r: float) -> Primitive:
    s, t, nz = basis(normal)
    return Primitive("disk", to_world=frame_matrix(center, r * s, r * t, nz))


def _light(k: int, light: Mapping[str, Any]) -> Light:
    """A ``physical=True`` light: point (intensity = colour, W/sr) or window (area)."""
    kind = light["type"]
    rgb = tuple(float(x) for x in light.get("color", [1.0, 1.0, 1.0]))
    if list(light.get("attenuation", [1.0, 0.0, 0.0])) != [0.0, 0.0, 1.0] and kind == "point":
        raise Inexpressible(f"lights[{k}]: a physical point light falls off as 1/d² "
                            "(attenuation must be [0, 0, 1])")
    if kind == "point":
        return Light("point", rgb, position=np.asarray(light["position"], np.float64))
    if kind == "window":
        c, a1, a2 = (np.asarray(light[x], np.float64) for x in ("center", "axis1", "axis2"))
        nz = np.cross(a1, a2)
        return Light("area", rgb, to_world=frame_matrix(c, a1 / 2, a2 / 2,
                                                        nz / np.linalg.norm(nz)))
    raise Inexpressible(f"lights[{k}]: a {kind!r} light has no physical translation")


def translate(scene: Mapping[str, Any], width: int, height: int,
              physical: bool = False) -> Translation:
    """The neutral parts of a parsed project scene (``tomllib`` dict) at ``width`` × ``height``.

    Raises
    ------
    ValueError
        For a scene the format refuses (:func:`refuse_forbidden`).
    Inexpressible
        For a feature outside the subset in the module docstring.
    """
    refuse_forbidden(scene)
    cam = scene["camera"]
    im = scene.get("image", {})
    if scene.get("media") or scene.get("fog"):
        raise Inexpressible("participating media")
    ambient = np.zeros(3)
    lights = []
    for k, light in enumerate(scene.get("lights", [])):
        if light["type"] == "ambient":
            ambient += np.asarray(light.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
        elif physical:
            lights.append(_light(k, light))
    pos = np.asarray(cam["position"], np.float64)
    out = Translation(
        camera=Camera(pos, np.asarray(cam["look_at"], np.float64),
                      np.asarray(cam.get("up", [0.0, 0.0, 1.0]), np.float64),
                      float(cam.get("fov", 60.0))),
        width=int(width), height=int(height), max_depth=int(im.get("max_depth", 5)),
        background=np.asarray(im.get("background", [0.0, 0.0, 0.0]), np.float64),
        lights=lights)
    mats = {name: material(name, m, ambient, physical)
            for name, m in scene.get("materials", {}).items()}
    for k, obj in enumerate(scene.get("objects", [])):
        if obj.get("material") not in mats:
            raise Inexpressible(f"objects[{k}]: unknown material {obj.get('material')!r}")
        for j, prim in enumerate(primitives(obj, pos)):
            out.objects.append((k, j, prim, mats[obj["material"]]))
    return out


def mesh(prim: Primitive, segments: int = 128,
         graded_planes: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """World-space triangles of a primitive: vertices (V, 3) and faces (F, 3) int32.

    For renderers without analytic quadrics (Cycles, LuxCore): a rectangle and a cube are
    exact; a disk is a ``segments``-gon, a cylinder a ``segments``-sided prism and a sphere
    a UV sphere of ``segments`` × ``segments / 2`` quads, all *inscribed* (vertices on the
    surface), so the outline of a disk of radius r in pixels is short by at most
    r·(1 − cos(π/segments)) (3·10⁻⁴ r at 128). Faces wind counter-clockwise about the
    outward (+z for square and disk) normal.

    ``graded_planes``: a ``plane`` rectangle becomes the same square cut by the lines at
    ±:data:`GRADE_FIRST` · 2^k from its centre (:func:`graded_knots`), so the triangles
    near the camera are small. A float32 hit on a triangle is computed from vertices
    relative to the ray origin, so its error grows with the triangle's size (about
    10⁻⁴ to 10⁻³ for a 10⁴-unit triangle), and a renderer that offsets the next ray by a
    few ulps of the hit point (LuxCore: ≈ 1.5·10⁻⁵ near 1) then starts some rays behind the
    mirror (docs/peers.md). Not for Cycles: it skips only the triangle it left, and a ray
    leaving near a cut could hit its coplanar neighbour.
    """
    if prim.kind == "rectangle":
        if graded_planes and prim.plane:
            return _graded_square(prim.to_world)
        v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float64)
        return _placed(v, prim.to_world), np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    if prim.kind == "cube":
        v = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], np.float64)
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
                 (1, 3, 7, 5)]
        f = [(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads]
        return _placed(v, prim.to_world), np.array(f, np.int32)
    phi = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], 1)
    idx = np.arange(segments)
    if prim.kind == "disk":
        v = np.vstack([[0.0, 0.0, 0.0], ring])
        f = np.stack([np.zeros(segments, int), 1 + idx, 1 + (idx + 1) % segments], 1)
        return _placed(v, prim.to_world), f.astype(np.int32)
    if prim.kind == "cylinder":
        axis = prim.p1 - prim.p0
        s, t, nz = basis(axis)
        m = frame_matrix(prim.p0, prim.radius * s, prim.radius * t, axis)
        v = np.vstack([ring, ring + [0.0, 0.0, 1.0]])
        j = (idx + 1) % segments
        f = np.vstack([np.stack([idx, j, segments + j], 1),
                       np.stack([idx, segments + j, segments + idx], 1)])
        return _placed(v, m), f.astype(np.int32)
    if prim.kind == "sphere":
        rows = segments // 2
        theta = np.pi * np.arange(rows + 1) / rows
        st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
        v = np.stack([st * np.cos(phi), st * np.sin(phi), ct * np.ones_like(phi)],
                     -1).reshape(-1, 3)
        v = prim.center + prim.radius * v
        r = np.arange(rows)[:, None] * segments
        a, b = r + idx, r + (idx + 1) % segments
        f = np.vstack([np.stack([a, a + segments, b + segments], -1).reshape(-1, 3),
                       np.stack([a, b + segments, b], -1).reshape(-1, 3)])
        return v, f.astype(np.int32)
    raise ValueError(f"unknown primitive {prim.kind!r}")


#: World distance from a graded plane's centre of its first cut (:func:`mesh`).
GRADE_FIRST = 0.25


def graded_knots(half: float, first: float = GRADE_FIRST) -> np.ndarray:
    """Sorted cut positions in [-half, half]: 0, ±first·2^k below ``half``, and ±half."""
    steps = first * 2.0 ** np.arange(max(0, int(np.ceil(np.log2(half / first)))))
    pos = np.concatenate([steps[steps < half], [half]])
    return np.concatenate([-pos[::-1], [0.0], pos])


def _graded_square(to_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # the canonical square in the world units of its (equal-length) half-axes
    half = float(np.linalg.norm(to_world[:3, 0]))
    u = graded_knots(half) / half
    n = u.size
    gx, gy = np.meshgrid(u, u, indexing="xy")
    v = np.stack([gx.ravel(), gy.ravel(), np.zeros(n * n)], 1)
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="xy")
    a = (j * n + i).ravel()
    f = np.concatenate([np.stack([a, a + 1, a + n + 1], 1), np.stack([a, a + n + 1, a + n], 1)])
    return _placed(v, to_world), f.astype(np.int32)


def _placed(v: np.ndarray, to_world: np.ndarray) -> np.ndarray:
    return v @ to_world[:3, :3].T + to_world[:3, 3]
