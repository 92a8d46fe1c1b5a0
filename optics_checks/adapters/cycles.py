"""Blender Cycles (the ``bpy`` module) behind the protocol: ``render`` only (``--impl cycles``).

Install the optional extra: ``pip install -e '.[cycles]'`` (``bpy`` 5.0.1, Blender with
Cycles as a Python module; headless, no display). The scene is translated by
:mod:`.scene_translation` (the subset every physically based peer shares) and each neutral
part is built with ``bpy`` in a fresh factory-settings scene. Conventions and how they are
mapped (docs/peers.md has the measurements):

=============================  ==============================================================
project                        Cycles 5.0
=============================  ==============================================================
camera, horizontal fov         ``PERSP`` camera, ``sensor_fit = "HORIZONTAL"``,
                               ``angle_x = fov``; Blender cameras look down their local −z
                               with +y up, so ``matrix_world`` has columns right, up, −forward
pixel                          ``pixel_filter_type = "BOX"``, ``filter_width = 1``: the
                               pixel's area, as Mitsuba (the sub-pixel estimators accept it)
pixel values                   linear float: the render is written as a 32-bit OpenEXR
                               (scene-linear, no view transform is ever applied to EXR) and
                               read back by ``bpy``; the view transform is "Standard", look
                               None, exposure 0, gamma 1 besides, so nothing reshapes values
``max_depth`` d                ``max_bounces = glossy = transmission = transparent = d − 2``:
                               Cycles shows k ≤ max_bounces + 1 reflections (measured), the
                               chapter k ≤ d − 1 (camera rays are level 1); d = 1 with a
                               mirror or glass is inexpressible; ``diffuse_bounces = 0``: a
                               Lambertian surface (``physical`` scenes only) is lit directly,
                               as the chapter shades
emitter (ka·P·ambient)         ``Emission`` shader, strength 1: radiance = colour (measured:
                               an emitter of 0.37 reads 0.37); emits on both faces
mirror kr                      ``Glossy BSDF``, roughness 0 (a delta lobe), colour kr; no
                               Fresnel (Cycles' Glossy is a coloured conductor-free mirror)
clear glass, ior               ``Glass BSDF``, roughness 0, IOR = ior, white: **with Fresnel**,
                               entering where the geometric normal faces the ray, so every
                               mesh winds outward (tested: a cube's signed volume > 0)
Lambert albedo (physical)      ``Diffuse BSDF``, roughness 0 (Lambert, not Oren–Nayar)
point light (physical), W/sr   ``POINT`` light, ``shadow_soft_size = 0`` (a true point: a
                               radius spreads it over a sphere and softens it),
                               ``use_soft_falloff = False`` (Blender 4+ otherwise blends the
                               falloff near the light), power in watts =
                               intensity × :data:`WATTS_PER_W_SR`
area light (physical)          ``AREA`` ``RECTANGLE`` light, ``spread`` 180°, power in watts
                               = radiance × area × :data:`WATTS_PER_RADIANCE_AREA`
shapes                         meshes (:func:`.scene_translation.mesh`): rectangle and box
                               exact, spheres, disks and cylinders inscribed polygons of 128
                               segments (Cycles has no analytic quadric)
noise / bias                   no adaptive sampling, no denoising, clamp 0 (off), Filter
                               Glossy 0, light tree off (every light sampled), light
                               threshold 0, ``seed`` fixed: the same scene gives the same image
ray offsets                    none: Cycles avoids self-intersection by primitive id (since
                               3.2) and float32 arithmetic; the adapter declares
                               ``dtype = float32``, so the geometric checks allow the float32
                               spawn shift they allow Mitsuba
=============================  ==============================================================

The light-unit factors were measured, not recalled, and the tests measure them again
(``tests/optics_checks/adapters/test_production_peers.py``): a Lambertian plane of albedo
0.5 under a point light of P watts at height 2 reads L = ρ/π · I/h² with
I = P / :data:`WATTS_PER_W_SR` W/sr (to 0.05 %); under a 1×1 area light of P watts at
height 1, ρ/π · L · E with L = P / (:data:`WATTS_PER_RADIANCE_AREA` · area) and E by
Lambert's polygon formula (to 0.02 %).
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from .child_render import ChildRenderedPeer, child_main, render_in_child
from .scene_translation import Inexpressible, Material, Translation, mesh

#: Samples per pixel and sampler seed of every render (fixed: same scene → same image).
SPP = 128
SEED = 0
#: Segments of the polygons standing in for spheres, disks and cylinders.
SEGMENTS = 128
#: Watts of a Cycles point light per W/sr of radiant intensity (π: measured, docs/peers.md).
WATTS_PER_W_SR = math.pi
#: Watts of a Cycles area light per unit of radiance × area (π: measured, docs/peers.md).
WATTS_PER_RADIANCE_AREA = math.pi

__all__ = ["SEED", "SPP", "CyclesAdapter", "Inexpressible"]


def _import_bpy() -> Any:
    try:
        import bpy
    except ImportError as exc:
        raise ImportError(f"the cycles adapter needs Blender's bpy module ({exc}); install it "
                          "with pip install -e '.[cycles]'") from exc
    return bpy


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Send file descriptor 1 to /dev/null (Blender prints progress there, ``--json`` too)."""
    import sys

    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


def _shader(bpy: Any, name: str, m: Material) -> Any:
    mat = bpy.data.materials.new(name)
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    rgba = (*m.rgb, 1.0)
    if m.kind == "emitter":
        node = nt.nodes.new("ShaderNodeEmission")
        node.inputs["Color"].default_value = rgba
        node.inputs["Strength"].default_value = 1.0
    elif m.kind == "mirror":
        node = nt.nodes.new("ShaderNodeBsdfGlossy")
        node.inputs["Color"].default_value = rgba
        node.inputs["Roughness"].default_value = 0.0
    elif m.kind == "glass":
        node = nt.nodes.new("ShaderNodeBsdfGlass")
        node.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        node.inputs["Roughness"].default_value = 0.0
        node.inputs["IOR"].default_value = m.ior
    else:  # black or lambert
        node = nt.nodes.new("ShaderNodeBsdfDiffuse")
        node.inputs["Color"].default_value = rgba
        node.inputs["Roughness"].default_value = 0.0
    nt.links.new(node.outputs[0], out.inputs["Surface"])
    return mat


def _camera_matrix(tr: Translation) -> list[list[float]]:
    right, up, fwd = tr.camera.frame()
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, up, -fwd, tr.camera.position
    return m.tolist()


def build_scene(bpy: Any, tr: Translation, spp: int, seed: int) -> Any:
    """A fresh Blender scene holding the translation (the current scene, reset)."""
    from mathutils import Matrix

    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    cy = sc.cycles
    cy.device = "CPU"
    cy.samples, cy.seed = int(spp), int(seed)
    cy.use_animated_seed = False
    cy.use_adaptive_sampling = False
    cy.use_denoising = False
    cy.sample_clamp_direct = cy.sample_clamp_indirect = 0.0
    cy.blur_glossy = 0.0
    cy.use_light_tree = False
    cy.light_sampling_threshold = 0.0
    cy.caustics_reflective = cy.caustics_refractive = True
    cy.use_guiding = False
    cy.pixel_filter_type, cy.filter_width = "BOX", 1.0
    # Cycles shows k ≤ max_bounces + 1 reflections (measured: render_recursion_depth saw
    # k ≤ 3 at max_bounces 2 and k ≤ 6 at 5); the chapter shows k ≤ max_depth − 1
    depth = tr.max_depth - 2
    if depth < 0:
        if any(m.kind in ("mirror", "glass") for *_, m in tr.objects):
            raise Inexpressible("max_depth 1 with a mirror or glass: Cycles always follows "
                                "one specular bounce")
        depth = 0
    cy.max_bounces = cy.glossy_bounces = cy.transmission_bounces = depth
    cy.transparent_max_bounces = depth
    cy.diffuse_bounces = cy.volume_bounces = 0
    cy.min_light_bounces = cy.min_transparent_bounces = 0
    sc.render.resolution_x, sc.render.resolution_y = tr.width, tr.height
    sc.render.resolution_percentage = 100
    sc.render.film_transparent = False
    sc.view_settings.view_transform = "Standard"
    sc.view_settings.look = "None"
    sc.view_settings.exposure, sc.view_settings.gamma = 0.0, 1.0
    fmt = sc.render.image_settings
    fmt.file_format, fmt.color_depth, fmt.exr_codec = "OPEN_EXR", "32", "NONE"
    world = bpy.data.worlds.new("world")
    sc.world = world
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*tr.background.tolist(), 1.0)
    bg.inputs["Strength"].default_value = 1.0
    cam_data = bpy.data.cameras.new("camera")
    cam_data.type, cam_data.sensor_fit = "PERSP", "HORIZONTAL"
    cam_data.angle_x = math.radians(tr.camera.fov)
    cam_data.clip_start, cam_data.clip_end = 1e-5, 1e7
    cam = bpy.data.objects.new("camera", cam_data)
    cam.matrix_world = Matrix(_camera_matrix(tr))
    sc.collection.objects.link(cam)
    sc.camera = cam
    shaders: dict[Material, Any] = {}
    for k, j, prim, m in tr.objects:
        if m not in shaders:
            shaders[m] = _shader(bpy, f"material{len(shaders)}", m)
        v, f = mesh(prim, SEGMENTS)
        me = bpy.data.meshes.new(f"mesh{k}_{j}")
        me.from_pydata(v.tolist(), [], f.tolist())
        me.materials.append(shaders[m])
        obj = bpy.data.objects.new(f"object{k}_{j}", me)
        sc.collection.objects.link(obj)
    for k, light in enumerate(tr.lights):
        if light.kind == "point":
            data = bpy.data.lights.new(f"light{k}", "POINT")
            data.shadow_soft_size = 0.0
            data.use_soft_falloff = False
            scale = WATTS_PER_W_SR
            m = np.eye(4)
            m[:3, 3] = light.position
        else:
            data = bpy.data.lights.new(f"light{k}", "AREA")
            data.shape = "RECTANGLE"
            a1, a2 = light.to_world[:3, 0], light.to_world[:3, 1]
            data.size, data.size_y = 2 * np.linalg.norm(a1), 2 * np.linalg.norm(a2)
            data.spread = math.pi
            area = data.size * data.size_y
            scale = WATTS_PER_RADIANCE_AREA * area
            # Blender's area light emits toward its local −z
            m = np.array(light.to_world)
            m[:3, 0] = a1 / np.linalg.norm(a1)
            m[:3, 2] = -m[:3, 2]
            m[:3, 1] = np.cross(m[:3, 2], m[:3, 0])
        if hasattr(data, "normalize"):  # Blender 5: keep power independent of size
            data.normalize = False
        peak = max(light.rgb)
        data.energy = float(peak * scale)
        data.color = tuple(c / peak for c in light.rgb) if peak > 0 else (0.0, 0.0, 0.0)
        data.cycles.max_bounces = 1024
        obj = bpy.data.objects.new(f"light{k}", data)
        obj.matrix_world = Matrix(m.tolist())
        sc.collection.objects.link(obj)
    return sc


def render_translation(tr: Translation, spp: int = SPP, seed: int = SEED) -> np.ndarray:
    """Linear (H, W, 3) float64 image of a translated scene rendered by Cycles
    (in a child process: :mod:`.child_render` says why)."""
    return render_in_child("optics_checks.adapters.cycles", tr, int(spp), int(seed),
                           package="bpy")


def _render_here(tr: Translation, spp: int, seed: int) -> np.ndarray:
    """The render itself, in this process (the child of :func:`render_translation`)."""
    bpy = _import_bpy()
    with tempfile.TemporaryDirectory(prefix="optics-cycles-") as tmp:
        path = Path(tmp) / "render.exr"
        with quiet_stdout():
            sc = build_scene(bpy, tr, spp, seed)
            sc.render.filepath = str(path)
            bpy.ops.render.render(write_still=True)
            img = bpy.data.images.load(str(path))
            px = np.array(img.pixels[:], dtype=np.float64)
            bpy.data.images.remove(img)
    # Blender's rows run bottom to top
    return px.reshape(tr.height, tr.width, 4)[::-1, :, :3].copy()


class CyclesAdapter(ChildRenderedPeer):
    """Blender Cycles as an :class:`optics_checks.protocol.Implementation` (``render`` only).

    Attributes
    ----------
    dtype : numpy.float32
        Cycles traces in single precision (the geometric checks scale their spawn
        allowance with it).
    render_limits : dict
        :data:`.scene_translation.RENDER_LIMITS`: no chapter shading, no Fresnel-free glass.
    render_spp, render_seed : int
        Samples per pixel and sampler seed of every render.
    """

    module, package, label, extra = "optics_checks.adapters.cycles", "bpy", "cycles: blender", \
        "cycles"
    render_spp = SPP
    render_seed = SEED


if __name__ == "__main__":
    import sys

    sys.exit(child_main(_render_here, sys.argv[1:]))
