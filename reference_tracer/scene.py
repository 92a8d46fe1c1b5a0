"""Scene files: TOML in, a validated :class:`Scene` out.

Sections: ``[camera]``, ``[image]``, ``[shading]``, ``[materials.NAME]``,
``[[objects]]`` and ``[[lights]]``. Every field is checked, and the first problem is
raised as :class:`~reference_tracer.fields.SceneError` naming the field, e.g.
``objects[3].radius must be > 0 (got -1.0)`` (array indices count from 0, as in the
TOML array). The README documents every key.

Bare § numbers in this module refer to docs/chapter-formulas.md.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from .fields import SceneError, Table
from .lights import LIGHTS, AmbientLight
from .lights.base import Light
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
    fov = t.number("fov", 60.0, min=0.0, max=180.0, min_exclusive=True, max_exclusive=True)
    t.finish()
    view = look - pos
    if not np.any(view):
        raise SceneError(f"{t.name('look_at')} must differ from camera.position")
    view_n = view / np.linalg.norm(view)
    up_n = up / np.linalg.norm(up)
    if np.linalg.norm(np.cross(view_n, up_n)) < 1e-9:
        raise SceneError(f"{t.name('up')} must not be parallel to the view direction "
                         f"(look_at - position = {list(view)})")
    return Camera(pos, look, up, fov)


def _read_image(t: Table) -> ImageSettings:
    s = ImageSettings(
        width=t.integer("width", 640, min=1, max=1 << 15),
        height=t.integer("height", 480, min=1, max=1 << 15),
        background=t.color("background", [0.0, 0.0, 0.0]),
        max_depth=t.integer("max_depth", 5, min=1, max=256),
        depth_convention=t.string("depth_convention", "chapter", DEPTH_CONVENTIONS),
        min_weight=t.number("min_weight", 0.5 / 65535.0, min=0.0),
    )
    t.finish()
    return s


def _read_material(name: str, t: Table) -> Material:
    m = Material(
        name=name,
        color=t.color("color", [1.0, 1.0, 1.0]),
        ka=t.number("ka", 0.2, min=0.0),
        kd=t.number("kd", 0.8, min=0.0),
        ks=t.number("ks", 0.5, min=0.0),
        n=t.number("n", 20.0, min=0.0, min_exclusive=True),
        kr=t.number("kr", 0.0, min=0.0),
        kt=t.number("kt", 0.0, min=0.0, max=1.0),
        ior=t.number("ior", 1.0, min=0.0, min_exclusive=True),
        plasticity=t.number("plasticity", 1.0, min=0.0, max=1.0),
    )
    t.finish()
    return m


def _read_shape(t: Table) -> tuple[Shape, dict]:
    """The shape of an ``[[objects]]`` table, read by its class's declared fields."""
    kind = t.string("shape", choices=sorted(SHAPES))
    cls = SHAPES[kind]
    kwargs = cls.read(t)
    try:
        return cls(**kwargs), {"shape": kind, **kwargs}
    except ShapeParameterError as e:
        raise SceneError(f"{t.name(e.field)} {e.message}") from None


def _read_light(t: Table) -> Light:
    """The light of a ``[[lights]]`` table, read by its class's ``from_table``."""
    light = LIGHTS[t.string("type", choices=sorted(LIGHTS))].from_table(t)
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
    for i, raw in enumerate(obj_list):
        t = Table(raw, f"objects[{i}]")
        shape, params = _read_shape(t)
        mat_name = t.string("material")
        if mat_name not in materials:
            known = ", ".join(sorted(materials)) or "none defined"
            raise SceneError(f"{t.name('material')} names an unknown material {mat_name!r} "
                             f"(known: {known})")
        t.finish()
        objects.append(SceneObject(shape, materials[mat_name], i, params))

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
    root.finish()
    return Scene(camera, image, materials, objects, lights, ambient, filter_mode, source)


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped inside the package."""
    files = resources.files("reference_tracer.scenes").iterdir()
    return sorted(f.name[:-5] for f in files if f.name.endswith(".toml"))


def scene_text(spec: str | Path) -> tuple[str, str]:
    """The TOML text of a scene given as a path or a built-in name, and its source label."""
    path = Path(spec)
    if path.suffix == ".toml" or path.exists():
        try:
            return path.read_text(encoding="utf-8"), str(path)
        except OSError as e:
            raise SceneError(f"cannot read scene file {str(path)!r}: {e.strerror}") from None
    name = str(spec)
    if name in builtin_scenes():
        res = resources.files("reference_tracer.scenes") / f"{name}.toml"
        return res.read_text(encoding="utf-8"), f"builtin:{name}"
    raise SceneError(f"scene {name!r} is neither a file nor a built-in scene "
                     f"(built-in: {', '.join(builtin_scenes())})")


def load_scene(spec: str | Path) -> Scene:
    """Read and validate a scene from a TOML path or a built-in scene name."""
    text, source = scene_text(spec)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(f"{source}: TOML syntax error: {e}") from None
    return parse_scene(data, source)
