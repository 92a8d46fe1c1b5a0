"""LuxCoreRender (``pyluxcore``) behind the protocol: ``render`` only (``--impl luxcore``).

Install the optional extra: ``pip install -e '.[luxcore]'`` (``pyluxcore`` 2.11.2). The
scene is translated by :mod:`.scene_translation` and each neutral part becomes
``pyluxcore.Properties`` (camera, materials, lights) and ``Scene.DefineMeshExt`` meshes,
rendered by a ``RenderSession`` with the ``PATHCPU`` engine until ``batch.haltspp``.
Conventions and how they are mapped (property names read from LuxCore's sources and its
``pyluxcoredemo``; the factors measured, docs/peers.md):

=============================  ==============================================================
project                        LuxCore 2.11
=============================  ==============================================================
camera, horizontal fov         ``perspective``, ``lookat.orig/target``, ``up``; LuxCore's
                               ``fieldofview`` spans the screen window's [-1, 1], which by
                               default is the *longer* image side, so the window is set to
                               ``-1 1 -h/w h/w``: the fov is horizontal at every aspect
pixel                          ``film.filter.type = BOX``, ``film.filter.width = 0.5`` (the
                               filter's half-width in pixels: the pixel's area)
pixel values                   the film's ``RGB`` output (linear radiance per sample, before
                               any image pipeline; the pipeline is ``NOP`` besides); its
                               rows run bottom to top, so they are reversed
``max_depth`` d                ``path.pathdepth.total = glossy = specular = d``: LuxCore
                               shows k ≤ total − 1 reflections (measured), the chapter
                               k ≤ d − 1; ``diffuse = 1`` (direct light only on a
                               Lambertian surface)
emitter (ka·P·ambient)         ``matte`` kd 0 with ``emission`` = colour, ``power`` and
                               ``efficency`` 0, gain 1: radiance = colour (measured)
mirror kr                      ``mirror``, ``kr`` (no Fresnel)
clear glass, ior               ``glass``, kr = kt = 1, ``interiorior`` = ior,
                               ``exteriorior`` = 1: **with Fresnel**
Lambert albedo (physical)      ``matte``, ``kd``
point light (physical), W/sr   ``point``, ``power = efficency = 0`` so ``color × gain`` is
                               used as given: it is radiant *power* (measured: I = gain/4π),
                               so gain = 4π·I
area light (physical)          an emitting mesh rectangle of radiance = colour
shapes                         meshes (:func:`.scene_translation.mesh`, float32 vertices):
                               rectangle and box exact, spheres, disks and cylinders
                               inscribed polygons of 128 segments; an infinite plane (a
                               10⁴-unit square) is cut into a grid graded from 0.25 units
                               under the camera (``graded_planes``): on two 10⁴-unit
                               triangles a float32 hit is off the plane by ~10⁻⁴ to 10⁻³,
                               more than LuxCore's ray offset (below), so rays restarted
                               behind a mirror and multiply reflected light was lost
                               (mirrors_image_count, docs/peers.md)
noise / bias                   ``sampler.type = RANDOM`` seeded by ``renderengine.seed``,
                               Russian roulette from depth 10⁶ (off), variance clamping 0
                               (off), ``lightstrategy.type = UNIFORM``, one render thread
                               (``native.threads.count = 1``: the passes of several threads
                               interleave differently from run to run)
ray offsets                    LuxCore offsets rays by ``MachineEpsilon::E(p)``: 128 float32
                               ulps of the hit point's largest coordinate (≈ 1.5·10⁻⁵ near
                               1), clamped to ``scene.epsilon.min/max`` (10⁻⁹, 0.1):
                               within the float32 spawn allowance the geometric checks
                               give ``dtype = float32``
=============================  ==============================================================
"""

from __future__ import annotations

import math
import time

import numpy as np

from .child_render import ChildRenderedPeer, child_main, render_in_child
from .cycles import quiet_stdout
from .scene_translation import Inexpressible, Material, Translation, mesh

#: Samples per pixel and sampler seed of every render (fixed: same scene → same image).
SPP = 128
SEED = 1
#: Segments of the polygons standing in for spheres, disks and cylinders.
SEGMENTS = 128
#: LuxCore point-light gain per W/sr of radiant intensity (4π: measured, docs/peers.md).
GAIN_PER_W_SR = 4.0 * math.pi

__all__ = ["SEED", "SPP", "Inexpressible", "LuxCoreAdapter"]

_initialised = False


def _import_pyluxcore():
    global _initialised
    try:
        with quiet_stdout():  # pyluxcore lists its libraries on stdout when imported
            import pyluxcore
    except ImportError as exc:
        raise ImportError(f"the luxcore adapter needs pyluxcore ({exc}); install it with "
                          "pip install -e '.[luxcore]'") from exc
    if not _initialised:
        with quiet_stdout():
            pyluxcore.Init()
        _initialised = True
    return pyluxcore


def _v(x) -> str:
    return " ".join(repr(float(c)) for c in np.ravel(x))


def _material(name: str, m: Material) -> str:
    p = f"scene.materials.{name}"
    if m.kind == "mirror":
        return f"{p}.type = mirror\n{p}.kr = {_v(m.rgb)}\n"
    if m.kind == "glass":
        return (f"{p}.type = glass\n{p}.kr = 1 1 1\n{p}.kt = 1 1 1\n"
                f"{p}.interiorior = {m.ior!r}\n{p}.exteriorior = 1.0\n")
    if m.kind == "lambert":
        return f"{p}.type = matte\n{p}.kd = {_v(m.rgb)}\n"
    out = f"{p}.type = matte\n{p}.kd = 0 0 0\n"
    if m.kind == "emitter":
        out += (f"{p}.emission = {_v(m.rgb)}\n{p}.emission.gain = 1 1 1\n"
                f"{p}.emission.power = 0\n{p}.emission.efficency = 0\n")
    return out


def scene_properties(tr: Translation, raster_fix: bool = False) -> str:
    """LuxCore scene properties (camera, materials, lights) of a translation, as text.

    ``raster_fix`` moves the screen window down by one pixel, undoing LuxCore's vertical
    raster flip ``filmHeight − filmY − 1`` (``PerspectiveCamera::InitRay``), which shifts
    every image up by one pixel (measured: +1.003 px, docs/peers.md).
    """
    cam = tr.camera
    aspect = tr.height / tr.width
    shift = 2.0 * aspect / tr.height if raster_fix else 0.0
    text = (f"scene.camera.type = perspective\n"
            f"scene.camera.lookat.orig = {_v(cam.position)}\n"
            f"scene.camera.lookat.target = {_v(cam.look_at)}\n"
            f"scene.camera.up = {_v(cam.frame()[1])}\n"
            f"scene.camera.fieldofview = {cam.fov!r}\n"
            f"scene.camera.screenwindow = -1 1 {-aspect - shift!r} {aspect - shift!r}\n")
    if np.any(tr.background > 0.0):
        text += (f"scene.lights.background.type = constantinfinite\n"
                 f"scene.lights.background.color = {_v(tr.background)}\n"
                 f"scene.lights.background.gain = 1 1 1\n")
    for k, light in enumerate(tr.lights):
        if light.kind == "point":
            p = f"scene.lights.light{k}"
            text += (f"{p}.type = point\n{p}.position = {_v(light.position)}\n"
                     f"{p}.color = {_v(light.rgb)}\n{p}.power = 0\n{p}.efficency = 0\n"
                     f"{p}.gain = {_v([GAIN_PER_W_SR] * 3)}\n")
        else:
            text += _material(f"arealight{k}", Material("emitter", light.rgb))
    return text


def _config_properties(tr: Translation, spp: int, seed: int) -> str:
    # LuxCore shows k ≤ total − 1 reflections (measured: render_recursion_depth saw k ≤ 1
    # at total 2 and k ≤ 4 at 5); the chapter shows k ≤ max_depth − 1
    depth = tr.max_depth
    return (f"renderengine.type = PATHCPU\nrenderengine.seed = {int(seed)}\n"
            f"sampler.type = RANDOM\nnative.threads.count = 1\n"
            f"film.width = {tr.width}\nfilm.height = {tr.height}\n"
            f"film.filter.type = BOX\nfilm.filter.width = 0.5\n"
            f"film.imagepipelines.0.0.type = NOP\n"
            f"batch.haltspp = {int(spp)}\nbatch.halttime = 0\n"
            f"path.pathdepth.total = {depth}\npath.pathdepth.diffuse = 1\n"
            f"path.pathdepth.glossy = {depth}\npath.pathdepth.specular = {depth}\n"
            f"path.russianroulette.depth = 1000000\n"
            f"path.clamping.variance.maxvalue = 0\n"
            f"lightstrategy.type = UNIFORM\n")


def render_translation(tr: Translation, spp: int = SPP, seed: int = SEED,
                       raster_fix: bool = False, graded_planes: bool = True) -> np.ndarray:
    """Linear (H, W, 3) float64 image of a translated scene rendered by LuxCore
    (in a child process: :mod:`.child_render` says why).

    ``graded_planes=False`` meshes each infinite plane as two 10⁴-unit triangles instead
    of :func:`.scene_translation.mesh`'s graded grid: LuxCore then loses multiply
    reflected light (its fixed ray offset is smaller than the float32 hit error on such
    triangles, docs/peers.md); only for demonstrating that.
    """
    return render_in_child("optics_checks.adapters.luxcore", tr, int(spp), int(seed),
                           bool(raster_fix), bool(graded_planes), package="pyluxcore")


def _render_here(tr: Translation, spp: int, seed: int, raster_fix: bool,
                 graded_planes: bool = True) -> np.ndarray:
    """The render itself, in this process (the child of :func:`render_translation`)."""
    lux = _import_pyluxcore()
    with quiet_stdout():
        scene = lux.Scene()
        props = lux.Properties()
        props.SetFromString(scene_properties(tr, raster_fix))
        scene.Parse(props)
        mats: dict[Material, str] = {}
        objs = ""
        shapes = [(f"object{k}_{j}", prim, m) for k, j, prim, m in tr.objects]
        for k, light in enumerate(tr.lights):
            if light.kind == "area":
                from .scene_translation import Primitive

                shapes.append((f"arealight{k}", Primitive("rectangle", to_world=light.to_world),
                               Material("emitter", light.rgb)))
        for name, prim, m in shapes:
            if name.startswith("arealight"):
                mname = name
            else:
                if m not in mats:
                    mats[m] = f"material{len(mats)}"
                    objs += _material(mats[m], m)
                mname = mats[m]
            v, f = mesh(prim, SEGMENTS, graded_planes=graded_planes)
            scene.DefineMeshExt(f"{name}_mesh", v.astype(np.float32), f.astype(np.uint32))
            objs += (f"scene.objects.{name}.shape = {name}_mesh\n"
                     f"scene.objects.{name}.material = {mname}\n")
        props = lux.Properties()
        props.SetFromString(objs)
        scene.Parse(props)
        cfg = lux.Properties()
        cfg.SetFromString(_config_properties(tr, spp, seed))
        session = lux.RenderSession(lux.RenderConfig(cfg, scene))
        session.Start()
        while True:
            session.UpdateStats()
            if session.HasDone():
                break
            time.sleep(0.01)
        session.Stop()
        buf = np.zeros((tr.height, tr.width, 3), np.float32)
        session.GetFilm().GetOutputFloat(lux.FilmOutputType.RGB, buf)
    return buf[::-1].astype(np.float64)  # LuxCore's film rows run bottom to top


class LuxCoreAdapter(ChildRenderedPeer):
    """LuxCoreRender as an :class:`optics_checks.protocol.Implementation` (``render`` only).

    Attributes
    ----------
    dtype : numpy.float32
        LuxCore traces in single precision.
    render_limits : dict
        :data:`.scene_translation.RENDER_LIMITS`.
    render_spp, render_seed : int
        ``batch.haltspp`` and ``renderengine.seed`` of every render.
    """

    module, package, label, extra = "optics_checks.adapters.luxcore", "pyluxcore", "luxcore", \
        "luxcore"
    render_spp = SPP
    render_seed = SEED
    raster_fix = False

    def job(self) -> tuple:
        """Samples per pixel, seed and whether the screen window is moved (``raster_fix``)."""
        return (*super().job(), bool(self.raster_fix))


class LuxCoreRasterFixAdapter(LuxCoreAdapter):
    """:class:`LuxCoreAdapter` with the screen window moved one pixel down
    (``raster_fix``), so the checks can judge the rest of LuxCore past its one-pixel
    vertical shift (``--impl luxcore-raster-fix``)."""

    raster_fix = True

    def __init__(self) -> None:
        super().__init__()
        self.name += " (screen window moved one pixel down)"


if __name__ == "__main__":
    import sys

    sys.exit(child_main(_render_here, sys.argv[1:]))
