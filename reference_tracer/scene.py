"""Scene files: TOML in, a validated :class:`Scene` out.

Sections: ``[camera]``, ``[image]``, ``[shading]``, ``[materials.NAME]``,
``[[objects]]`` and ``[[lights]]``. Every field is checked, and the first problem is
raised as :class:`~reference_tracer.fields.SceneError` naming the field, e.g.
``objects[3].radius must be > 0 (got -1.0)`` (array indices count from 0, as in the
TOML array). The README documents every key.

Bare § numbers in this module refer to docs/chapter-formulas.md.
"""

from __future__ import annotations

import gc
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

import safe_io
from safe_io.read import decode, nesting_depth  # noqa: F401  (nesting_depth: re-exported)

from . import limits
from .bulk_objects import PlainSpheres, plain_spheres
from .fields import SceneError, Table, key_name, one_line, show
from .lights import LIGHTS, AmbientLight
from .lights.base import Light
from .photons.settings import PhotonSettings, check_total, read_photons
from .precision import NAMES as PRECISIONS
from .shapes import SHAPES, Shape, ShapeParameterError

#: Depth conventions: ``chapter`` counts every reflection or refraction as one level
#: (level 1 = direct light only, docs/chapter-formulas.md §11); ``povray`` does the same except
#: that a transmission through an index-matched surface (relative ior exactly 1) is a
#: continuation and costs no level (POV-Ray ``max_trace_level``, docs/povray-semantics.md §6).
DEPTH_CONVENTIONS = ("chapter", "povray")

#: Shadow and transmission filters: ``object`` multiplies by S = kt·color once per
#: transparent object crossed (the chapter's product rule, §2); ``surface`` once per
#: surface crossing (POV-Ray, docs/povray-semantics.md §5), so a sphere filters by S².
FILTER_MODES = ("object", "surface")


@dataclass(frozen=True)
class Camera:
    """Pinhole camera; ``fov`` is the full horizontal field of view in degrees."""

    position: np.ndarray
    look_at: np.ndarray
    up: np.ndarray
    fov: float


@dataclass(frozen=True)
class ImageSettings:
    """Output size, background and recursion limits."""

    width: int = 640
    height: int = 480
    background: np.ndarray = field(default_factory=lambda: np.zeros(3))
    max_depth: int = 5
    depth_convention: str = "chapter"
    min_weight: float = 0.5 / 65535.0
    #: Floating-point format of the render (:mod:`reference_tracer.precision`).
    precision: str = "float64"


@dataclass(frozen=True)
class Material:
    """Surface description (docs/chapter-formulas.md §3; SIMRenderer ``SBlinnMaterial`` defaults).

    ``S_a = ka·color``, ``S_d = kd·color``, ``S_s = ks·[p + (1 − p)·color]`` with
    ``p = plasticity`` (1: white highlights, as POV-Ray), mirror weight ``kr``,
    filter ``S = kt·color``, index of refraction ``ior``.
    """

    name: str
    color: np.ndarray
    ka: float = 0.2
    kd: float = 0.8
    ks: float = 0.5
    n: float = 20.0
    kr: float = 0.0
    kt: float = 0.0
    ior: float = 1.0
    plasticity: float = 1.0

    @property
    def filter(self) -> np.ndarray:
        """The filter colour ``S_g = k_t·color`` (docs/chapter-formulas.md §2)."""
        return self.kt * self.color

    @property
    def specular(self) -> np.ndarray:
        """``S_s = ks·[p·white + (1 − p)·color]`` (docs/chapter-formulas.md §3)."""
        return self.ks * (self.plasticity + (1.0 - self.plasticity) * self.color)


@dataclass
class SceneObject:
    """A shape with its material, and the validated parameters it was built from."""

    shape: Shape
    material: Material
    index: int
    params: dict = field(default_factory=dict)


@dataclass
class Scene:
    """A validated scene, ready to render."""

    camera: Camera
    image: ImageSettings
    materials: dict[str, Material]
    objects: list[SceneObject]
    lights: list[Light]
    ambient: np.ndarray
    filter_mode: str = "object"
    source: str = "<memory>"
    #: The ``[photons]`` table (docs/caustics.md); None: no photon map, no caustics.
    photons: PhotonSettings | None = None
    #: The plain sphere rows as one block of arrays (bulk_objects.py), for the World.
    plain_spheres: PlainSpheres | None = None

    @property
    def needs_reflection(self) -> bool:
        return any(o.material.kr > 0 for o in self.objects)

    @property
    def needs_transmission(self) -> bool:
        return any(o.material.kt > 0 for o in self.objects)


def _read_camera(t: Table) -> Camera:
    pos = t.vector("position")
    look = t.vector("look_at")
    up = t.vector("up", [0.0, 0.0, 1.0], nonzero=True)
    fov = t.number("fov", 60.0, min=limits.MIN_FOV_DEG, max=limits.MAX_FOV_DEG)
    t.finish()
    view = look - pos
    if not np.any(view) or not np.linalg.norm(view) > 0.0:
        raise SceneError(f"{t.name('look_at')} must differ from camera.position")
    view_n = view / np.linalg.norm(view)
    up_n = up / np.linalg.norm(up)
    if np.linalg.norm(np.cross(view_n, up_n)) < 1e-9:
        raise SceneError(f"{t.name('up')} must not be parallel to the view direction "
                         f"(look_at - position = {show(list(view))})")
    return Camera(pos, look, up, fov)


def check_image_size(width: int, height: int, where: str = "image") -> None:
    """Refuse an image over :data:`~reference_tracer.limits.MAX_PIXELS` pixels (the
    float64 image alone would pass the memory budget)."""
    if width * height > limits.MAX_PIXELS:
        raise SceneError(f"{where}: {width}x{height} = {width * height:,} pixels is over the "
                         f"limit of {limits.MAX_PIXELS:,} (about 24 bytes a pixel in memory)")


def _read_image(t: Table) -> ImageSettings:
    side = limits.MAX_IMAGE_SIDE
    s = ImageSettings(
        width=t.integer("width", 640, min=1, max=side),
        height=t.integer("height", 480, min=1, max=side),
        background=t.color("background", [0.0, 0.0, 0.0]),
        max_depth=t.integer("max_depth", 5, min=1, max=limits.MAX_DEPTH),
        depth_convention=t.string("depth_convention", "chapter", DEPTH_CONVENTIONS),
        min_weight=t.number("min_weight", 0.5 / 65535.0, min=0.0, max=1.0),
        precision=t.string("precision", "float64", PRECISIONS),
    )
    t.finish()
    check_image_size(s.width, s.height, "image")
    return s


def _read_material(name: str, t: Table) -> Material:
    m = Material(
        name=name,
        color=t.color("color", [1.0, 1.0, 1.0]),
        ka=t.number("ka", 0.2, min=0.0, max=limits.MAX_COLOR),
        kd=t.number("kd", 0.8, min=0.0, max=limits.MAX_COLOR),
        ks=t.number("ks", 0.5, min=0.0, max=limits.MAX_COLOR),
        n=t.number("n", 20.0, min=0.0, min_exclusive=True, max=limits.MAX_EXPONENT),
        kr=t.number("kr", 0.0, min=0.0, max=1.0),
        kt=t.number("kt", 0.0, min=0.0, max=1.0),
        ior=t.number("ior", 1.0, min=limits.MIN_IOR, max=limits.MAX_IOR),
        plasticity=t.number("plasticity", 1.0, min=0.0, max=1.0),
    )
    t.finish()
    if np.any(m.filter > 1.0):
        # A filter above 1 would amplify light at every crossing (docs/chapter-formulas.md §2).
        raise SceneError(f"{t.name('kt')} times color must be <= 1 in every channel "
                         f"(kt = {m.kt:g}, color = {show(m.color.tolist())})")
    return m


class _Kinds:
    """A registry as ``choices``: membership looks one kind up (importing only its module),
    the error message lists every kind, sorted."""

    def __init__(self, registry):
        self.registry = registry

    def __contains__(self, kind: object) -> bool:
        return kind in self.registry

    def __iter__(self):
        return iter(sorted(self.registry))


def _read_shape(t: Table) -> tuple[Shape, dict]:
    """The shape of an ``[[objects]]`` table, read by its class's declared fields."""
    kind = t.string("shape", choices=_Kinds(SHAPES))
    cls = SHAPES[kind]
    kwargs = cls.read(t)
    try:
        return cls(**kwargs), {"shape": kind, **kwargs}
    except ShapeParameterError as e:
        raise SceneError(f"{t.name(e.field)} {e.message}") from None


def _read_light(t: Table) -> Light:
    """The light of a ``[[lights]]`` table, read by its class's ``from_table``."""
    light = LIGHTS[t.string("type", choices=_Kinds(LIGHTS))].from_table(t)
    t.finish()
    return light


def parse_scene(data: dict, source: str = "<memory>") -> Scene:
    """Validate a scene given as parsed TOML and build it.

    Raises
    ------
    SceneError
        For the first invalid field, named by its path.
    """
    root = Table(data, "")
    camera = _read_camera(root.table("camera"))
    image = _read_image(root.table("image"))
    shading = root.table("shading")
    filter_mode = shading.string("filter", "object", FILTER_MODES)
    shading.finish()

    mats_table = root.table("materials")
    materials: dict[str, Material] = {}
    for name in list(mats_table.data):
        materials[name] = _read_material(name, mats_table.table(name))
    mats_table.finish()

    objects: list[SceneObject] = []
    obj_list = root.raw("objects", [])
    if not isinstance(obj_list, list):
        raise SceneError("objects must be an array of tables ([[objects]])")
    scale = _scene_scale(camera)
    if len(obj_list) > limits.MAX_OBJECTS:
        raise SceneError(f"objects: {len(obj_list):,} objects, over the limit of "
                         f"{limits.MAX_OBJECTS:,}")
    plain = plain_spheres(obj_list, materials, limits.MAX_COORDINATE_RATIO * scale)
    fast = plain.per_row(len(obj_list), SceneObject)
    for i, raw in enumerate(obj_list):
        if fast[i] is not None:  # checked column-wise (bulk_objects.py)
            objects.append(fast[i])
            continue
        t = Table(raw, f"objects[{i}]")
        shape, params = _read_shape(t)
        mat_name = t.string("material")
        if mat_name not in materials:
            known = ", ".join(map(key_name, sorted(materials))) or "none defined"
            raise SceneError(f"{t.name('material')} names an unknown material "
                             f"{show(mat_name)} (known: {known})")
        t.finish()
        _check_coordinates(f"objects[{i}]", raw, scale)
        objects.append(SceneObject(shape, materials[mat_name], i, params))

    solids = [o.index for o in objects if o.material.kt > 0 and o.shape.closed]
    cap = limits.MAX_TRANSPARENT_SOLIDS
    if cap is not None and len(solids) > cap:
        raise SceneError(f"objects[{solids[cap]}]: more than {cap} closed transparent solids "
                         f"({len(solids)}); a ray could be inside all of them and the medium "
                         f"stack holds {cap}")

    lights: list[Light] = []
    ambient = np.zeros(3)
    light_list = root.raw("lights", [])
    if not isinstance(light_list, list):
        raise SceneError("lights must be an array of tables ([[lights]])")
    for i, raw in enumerate(light_list):
        light = _read_light(Table(raw, f"lights[{i}]"))
        if isinstance(light, AmbientLight):  # a constant term, not a light of the integrator
            ambient = ambient + light.color
        else:
            lights.append(light)
    photons = read_photons(root.table("photons"), objects) if root.has("photons") else None
    root.finish()
    if len(lights) > limits.MAX_LIGHTS:
        raise SceneError(f"lights: {len(lights)} lights (ambient terms not counted), over the "
                         f"limit of {limits.MAX_LIGHTS}")
    total = sum(getattr(light, "n_points", 1) for light in lights)
    if total > limits.MAX_TOTAL_LIGHT_POINTS:
        raise SceneError(f"lights: {total:,} light points in all, over the limit of "
                         f"{limits.MAX_TOTAL_LIGHT_POINTS:,}")
    if photons is not None:
        check_total(photons, len(lights))
    return Scene(camera, image, materials, objects, lights, ambient, filter_mode, source, photons,
                 plain)


def _scene_scale(camera: Camera) -> float:
    """The scene's scale, the camera's distance to ``look_at``; the camera's own
    coordinates must be within :data:`~reference_tracer.limits.MAX_COORDINATE_RATIO`
    times it."""
    scale = float(np.linalg.norm(camera.look_at - camera.position))
    _check_coordinates("camera", {"position": camera.position.tolist(),
                                  "look_at": camera.look_at.tolist()}, scale)
    return scale


def _check_coordinates(path: str, raw: dict, scale: float) -> None:
    """Every number of a table is at most
    :data:`~reference_tracer.limits.MAX_COORDINATE_RATIO` times the scene's scale: the
    range in which hit points keep their precision relative to the scene (rays.py
    spawns secondary rays a few ulps of the coordinates' magnitude off the surface)."""
    cap = limits.MAX_COORDINATE_RATIO * scale
    for key, v in raw.items():
        for x in v if isinstance(v, list) else [v]:
            if isinstance(x, int | float) and not isinstance(x, bool) and not abs(x) <= cap:
                raise SceneError(f"{path}.{key_name(key)} = {show(v)} is over "
                                 f"{limits.MAX_COORDINATE_RATIO:g} times the scene's scale "
                                 f"(|look_at - position| = {scale:.3g}); keep the scene "
                                 "within that distance of the origin")


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped inside the package."""
    files = resources.files("reference_tracer.scenes").iterdir()
    return sorted(f.name[:-5] for f in files if f.name.endswith(".toml"))


def _read_file(path: Path) -> bytes:
    """The bytes of a regular file of at most ``MAX_SCENE_BYTES`` (safe_io's reader: a
    FIFO, a device or ``/dev/zero`` is refused without blocking or reading forever)."""
    return safe_io.read_bytes(path, f"scene file {show(str(path))}",
                              max_bytes=limits.MAX_SCENE_BYTES, error=SceneError)


def decode_scene(data: bytes, source: str) -> str:
    """UTF-8 text of a scene file (a byte-order mark allowed, no NUL), or a one-line
    error naming the first bad byte and its line."""
    return decode(data, source, SceneError)


def scene_text(spec: str | Path) -> tuple[str, str]:
    """The TOML text of a scene given as a path or a built-in name, and its source label."""
    path = Path(spec)
    if path.suffix == ".toml" or path.exists():
        return decode_scene(_read_file(path), one_line(str(path), 200)), str(path)
    name = str(spec)
    if name in builtin_scenes():
        res = resources.files("reference_tracer.scenes") / f"{name}.toml"
        return res.read_text(encoding="utf-8"), f"builtin:{name}"
    raise SceneError(f"scene {show(name)} is neither a file nor a built-in scene "
                     f"(built-in: {', '.join(builtin_scenes())})")


def parse_toml(text: str, source: str) -> dict:
    """Parse TOML text; every failure (syntax, integers of thousands of digits, nesting
    past :data:`~reference_tracer.limits.MAX_NESTING`, NUL) is a one-line
    :class:`SceneError`."""
    return safe_io.parse_toml(text, source, max_bytes=limits.MAX_SCENE_BYTES,
                              max_nesting=limits.MAX_NESTING, error=SceneError)


def load_scene(spec: str | Path) -> Scene:
    """Read and validate a scene from a TOML path or a built-in scene name.

    The cyclic garbage collector is paused meanwhile: parsing and validating make no
    cycles, and 100,000 objects' tables would set it off dozens of times (0.4 s of
    the 100,000-sphere scene's loading, docs/speed.md "Many objects").
    """
    text, source = scene_text(spec)
    paused = gc.isenabled()
    gc.disable()
    try:
        return parse_scene(parse_toml(text, one_line(source, 200)), source)
    finally:
        if paused:
            gc.enable()
