"""Perturbed reference renderers: negative controls of the geometric render checks.

Each class is the reference adapter whose ``render`` has one piece of physics changed by a
chosen amount, for the tests (each must fail exactly the checks in its ``caught_by``) and
for the sensitivity sweep (``benchmarks/render_sensitivity.py``: the smallest amount each
check detects). The change is made one of three ways:

* **a tracer function replaced** for the duration of the render: every binding of
  ``reference_tracer.optics.refract`` / ``reflect`` or ``reference_tracer.camera.
  primary_rays`` in the loaded ``reference_tracer`` modules is swapped for a wrapper and
  restored afterwards (:func:`replaced`), so the perturbation follows the function
  wherever the tracer imports it from;
* **the scene file edited** before rendering (one level more, a moved light, another
  plasticity);
* **the image resampled** (a k×k supersampler averaging a finer render).

Only ``render`` is perturbed; the other capabilities are the reference's. This module and
:mod:`.reference` are the only ones in :mod:`optics_checks` importing ``reference_tracer``.
"""

from __future__ import annotations

import contextlib
import math
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any
from unittest.mock import patch

import numpy as np

from .reference import ReferenceAdapter

#: The geometric checks (``render_*`` modules of this round) that locate an edge or peak.
EDGE_CHECKS = frozenset({"render_pixel_sampling", "render_refraction_index",
                         "render_reflection_direction", "render_tir_edge"})


@contextlib.contextmanager
def replaced(original: Callable, replacement: Callable) -> Iterator[None]:
    """Within the block, every ``reference_tracer`` module attribute that *is* ``original``
    refers to ``replacement`` (module-level imports included); restored on exit, also in
    a module first imported inside the block (its ``from .optics import refract`` bound
    the replacement, and kept it in every later render of the process)."""
    def tracer_modules() -> list[Any]:
        return [mod for name, mod in list(sys.modules.items()) if mod is not None
                and (name == "reference_tracer" or name.startswith("reference_tracer."))]

    for mod in tracer_modules():
        for attr, value in list(vars(mod).items()):
            if value is original:
                setattr(mod, attr, replacement)
    try:
        yield
    finally:
        for mod in tracer_modules():
            for attr, value in list(vars(mod).items()):
                if value is replacement:
                    setattr(mod, attr, original)


def _edited(render: Callable, scene_path: str, width: int, height: int,
            edit: Callable[[dict], dict]) -> np.ndarray:
    """Render ``edit(scene)`` written to a temporary file."""
    from .. import scenes

    with tempfile.TemporaryDirectory(prefix="optics_checks_perturbed_") as tmp:
        path = scenes.write_scene(Path(tmp) / Path(scene_path).name,
                                  edit(scenes.read_scene(scene_path)))
        return render(str(path), width, height)


class Perturbed(ReferenceAdapter):
    """Base class: ``render`` runs the reference's inside :meth:`perturbation`, through
    :meth:`wrap`."""

    #: Checks this control must fail (the rest of ``runs_on`` must pass).
    caught_by: frozenset[str] = frozenset()
    #: Check names or groups the control is meant to be run on.
    runs_on: tuple[str, ...] = ("render",)

    def __init__(self) -> None:
        super().__init__()
        inner = getattr(self, "render", None)
        if inner is not None:
            self._inner = inner
            self.render = self._render

    def perturbation(self) -> contextlib.AbstractContextManager:
        return contextlib.nullcontext()

    def wrap(self, render: Callable, scene_path: str, width: int, height: int) -> np.ndarray:
        return render(scene_path, width, height)

    def _render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        with self.perturbation():
            return self.wrap(self._inner, scene_path, width, height)


class EtaScaled(Perturbed):
    """Refracts with the relative index multiplied by ``factor`` (an index error)."""

    caught_by = frozenset({"render_refraction_index", "render_tir_edge", "render_oracle"})

    def __init__(self, factor: float = 1.001) -> None:
        super().__init__()
        self.factor = factor
        self.name = f"perturbed: eta × {factor:g}"

    def perturbation(self):
        from reference_tracer import optics

        orig = optics.refract
        return replaced(orig, lambda d, n, eta: orig(d, n, np.asarray(eta) * self.factor))


class ReflectionTilted(Perturbed):
    """Mirror directions turned by ``degrees`` toward the normal, in the plane of incidence
    (``d − 2(d·n)n`` then rotated; the issue's over-rotated ``d − 2.04(d·n)n`` is of this
    kind, about 1.1° at 45°)."""

    caught_by = frozenset({"render_reflection_direction", "render_recursion_depth",
                           "render_oracle"})

    def __init__(self, degrees: float = 0.5) -> None:
        super().__init__()
        self.degrees = degrees
        self.name = f"perturbed: reflection tilted {degrees:g}°"

    def perturbation(self):
        from reference_tracer import optics

        orig = optics.reflect
        c, s = math.cos(math.radians(self.degrees)), math.sin(math.radians(self.degrees))

        def tilted(d, n):
            r = orig(d, n)
            p = n - np.sum(n * r, axis=0) * r  # toward the normal, ⊥ r
            norm = np.linalg.norm(p, axis=0)
            p = np.divide(p, norm, out=np.zeros_like(p), where=norm > 0)
            return c * r + s * p

        return replaced(orig, tilted)


class DepthOffset(Perturbed):
    """Renders with ``max_depth`` changed by ``delta`` levels (+1: one bounce too many;
    −1 is :class:`optics_checks.controls.OneBounceTooFew`)."""

    def __init__(self, delta: int = 1) -> None:
        super().__init__()
        self.delta = delta
        self.name = f"perturbed: max_depth {delta:+d}"

    #: render_generations: the ray at the limit beside rays below it gets children
    caught_by = frozenset({"render_recursion_depth", "render_generations",
                           "render_branching_tree", "render_pixel_tree", "render_oracle"})

    def wrap(self, render, scene_path, width, height):
        from ..scenes import with_max_depth_change

        return _edited(render, scene_path, width, height,
                       lambda sc: with_max_depth_change(sc, self.delta))


def _shifted_rays(orig: Callable, dx: float, dy: float) -> Callable:
    """``primary_rays`` whose sample points are (dx, dy) pixels from the pixel centres
    (pinhole camera of docs/povray-semantics.md §1, +x right, +y down)."""

    def rays(cam, width, height, pixels):
        origins, _ = orig(cam, width, height, pixels)
        pos, look, up = (np.asarray(v, dtype=np.float64) for v in (cam.position, cam.look_at,
                                                                   cam.up))
        d = (look - pos) / np.linalg.norm(look - pos)
        r = np.cross(d, up)
        r /= np.linalg.norm(r)
        u = np.cross(r, d)
        aspect = width / height
        dl = aspect / (2.0 * math.tan(math.radians(cam.fov) / 2.0))
        i, j = pixels % width, pixels // width
        x0 = (i + 0.5 + dx) / width - 0.5
        y0 = 0.5 - (j + 0.5 + dy) / height
        v = dl * d[:, None] + (x0 * aspect) * r[:, None] + y0 * u[:, None]
        return origins, v / np.linalg.norm(v, axis=0)

    return rays


class SampleOffset(Perturbed):
    """Camera rays through ``(dx, dy)`` pixels from the pixel centres (0.5, 0.5: corners)."""

    #: At (0.5, 0.5): the sub-pixel checks, and the older pixel-exact ones whose
    #: predictions are made at pixel centres.
    caught_by = EDGE_CHECKS | {"render_highlight_position", "render_recursion_depth",
                               "render_spot_cone", "render_penumbra", "render_attenuation_fit",
                               "render_inverse_square_cosine", "render_spot_chapter_profile",
                               "render_highlight_lobe", "render_area_light",
                               "render_grid_light", "render_attenuation_mixed",
                               "render_cylinder_caps", "render_half_vector",
                               "render_grid_tangent", "render_light_defaults",
                               "render_grid_remainder", "render_background_row", "render_oracle"}

    def __init__(self, dx: float = 0.5, dy: float = 0.5) -> None:
        super().__init__()
        self.dx, self.dy = dx, dy
        self.name = f"perturbed: samples offset ({dx:g}, {dy:g}) px"

    def perturbation(self):
        from reference_tracer import camera

        orig = camera.primary_rays
        return replaced(orig, _shifted_rays(orig, self.dx, self.dy))


class Supersampled(Perturbed):
    """A k×k supersampler: the average of a render k times finer. ``centred=True`` puts
    the sub-samples at ``(m + ½)/k`` (correct: a box filter); ``False`` at ``m/k`` (the
    grid not centred, a shift of 1/(2k) px)."""

    runs_on = ("geometry",)

    def __init__(self, k: int = 4, centred: bool = False) -> None:
        super().__init__()
        self.k, self.centred = k, centred
        self.caught_by = frozenset() if centred else EDGE_CHECKS | {"render_highlight_position"}
        self.name = f"perturbed: {k}×{k} supersampling, {'centred' if centred else 'shifted'}"

    def perturbation(self):
        if self.centred:
            return contextlib.nullcontext()
        from reference_tracer import camera

        orig = camera.primary_rays
        return replaced(orig, _shifted_rays(orig, -0.5, -0.5))  # in fine pixels

    def wrap(self, render, scene_path, width, height):
        k = self.k
        fine = np.asarray(render(scene_path, k * width, k * height))
        return fine.reshape(height, k, width, k, 3).mean(axis=(1, 3))


class _SceneEdit(Perturbed):
    edit: Callable[[dict], dict]

    def wrap(self, render, scene_path, width, height):
        return _edited(render, scene_path, width, height, self.edit)


class LightTurned(_SceneEdit):
    """Point lights turned by ``degrees`` about the look-at point (around the camera's
    up vector): a light direction L̂ off by that angle, as from the wrong point."""

    runs_on = ("render_highlight_position", "render_highlight_colour", "render_oracle")
    caught_by = frozenset({"render_highlight_position", "render_oracle"})

    def __init__(self, degrees: float = 0.1) -> None:
        super().__init__()
        self.degrees = degrees
        self.name = f"perturbed: light direction turned {degrees:g}°"

    def edit(self, sc: dict) -> dict:
        cam = sc["camera"]
        pivot = np.asarray(cam["look_at"], dtype=np.float64)
        axis = np.asarray(cam.get("up", [0.0, 0.0, 1.0]), dtype=np.float64)
        axis /= np.linalg.norm(axis)
        a = math.radians(self.degrees)
        lights = []
        for light in sc.get("lights", []):
            light = dict(light)
            if light["type"] == "point":
                v = np.asarray(light["position"], dtype=np.float64) - pivot
                v = (v * math.cos(a) + np.cross(axis, v) * math.sin(a)
                     + axis * (axis @ v) * (1.0 - math.cos(a)))
                light["position"] = (pivot + v).tolist()
            lights.append(light)
        return {**sc, "lights": lights}


class PlasticityShifted(_SceneEdit):
    """Highlights computed with plasticity ``p + delta`` (clamped to [0, 1]); delta = 1
    makes every highlight white (the plasticity rule ignored)."""

    caught_by = frozenset({"render_highlight_colour", "render_oracle"})

    def __init__(self, delta: float = 1.0) -> None:
        super().__init__()
        self.delta = delta
        self.name = f"perturbed: plasticity {delta:+g}"

    def edit(self, sc: dict) -> dict:
        mats = {}
        for name, m in sc.get("materials", {}).items():
            m = dict(m)
            if m.get("ks", 0.5) > 0:
                m["plasticity"] = min(1.0, max(0.0, m.get("plasticity", 1.0) + self.delta))
            mats[name] = m
        return {**sc, "materials": mats}


#: One instance of each control at the amount its tests use.
def controls() -> list[Any]:
    """The perturbed renderers the test suite requires to fail exactly their checks."""
    return [EtaScaled(1.001), ReflectionTilted(0.5), DepthOffset(+1), SampleOffset(0.5, 0.5),
            Supersampled(4, centred=False),
            Supersampled(2, centred=True), LightTurned(0.1), PlasticityShifted(-0.1)]


# --- caustics (docs/caustics.md §8) ---------------------------------------------------------

class GatherAreaNotDivided(ReferenceAdapter):
    """Photon irradiance not divided by the gather area πr² (the photons' flux summed
    as if it were irradiance)."""

    name = "control: photons not divided by the gather area"
    # the focus fit and the nephroid's ridge are blind to a scale of the caustic (the ridge
    # is the brightest point of each row over a uniform direct term); render_mirror_weight's
    # caustic case (a render-group check) judges the photon irradiance absolutely
    caught_by = frozenset({"render_caustic_encircled_flux", "render_mirror_weight"})

    def __init__(self) -> None:
        super().__init__()
        inner = self.render

        def render(scene_path: str, width: int, height: int) -> np.ndarray:
            from reference_tracer.photons import estimate

            original = estimate.irradiance

            def undivided(pm, points, facing):
                r = pm.settings.radius
                return original(pm, points, facing) * (math.pi * r * r)

            with replaced(original, undivided):
                return inner(scene_path, width, height)

        self.render = render
# Shading rules broken one at a time (the checks of render_lobe, render_weights and
# render_combined, docs/render-checks.md) ------------------------------------------------
#
# Each replaces a function of ``reference_tracer.integrator`` (the Blinn term, the sum
# over a light's points) or its ``Integrator`` class (by a subclass changing one method)
# for the length of the render, through :func:`replaced`.

def _integrator_subclass(patch: Callable[[type], type]) -> contextlib.AbstractContextManager:
    """``reference_tracer.integrator.Integrator`` replaced by ``patch(Integrator)``."""
    from reference_tracer import integrator

    orig = integrator.Integrator
    return replaced(orig, patch(orig))


class PhongHighlight(Perturbed):
    """Phong's ``(R·V)^n`` with ``R = 2(N·L̂)N − L̂`` where Blinn's ``(N·H)^n`` is meant."""

    caught_by = frozenset({"render_highlight_lobe", "render_oracle"})
    name = "perturbed: Phong (R·V)^n highlight"

    def perturbation(self):
        from reference_tracer import integrator
        from reference_tracer.vec import dot

        orig = integrator._blinn

        def phong(e, l_hat, n, shininess):
            r = 2.0 * dot(l_hat, n) * n[:, None, :] - l_hat
            return integrator._power(np.maximum(dot(r, e[:, None, :]), 0.0), shininess)

        return replaced(orig, phong)


class ExponentScaled(Perturbed):
    """The Blinn exponent multiplied by ``factor``; ``ignored=True``: the exponent is 1."""

    caught_by = frozenset({"render_highlight_lobe", "render_oracle"})

    def __init__(self, factor: float = 4.0, ignored: bool = False) -> None:
        super().__init__()
        self.factor, self.ignored = factor, ignored
        self.name = ("perturbed: exponent ignored (n = 1)" if ignored
                     else f"perturbed: exponent × {factor:g}")

    def perturbation(self):
        from reference_tracer import integrator

        orig = integrator._blinn

        def blinn(e, l_hat, n, shininess):
            m = np.ones_like(shininess) if self.ignored else shininess * self.factor
            return orig(e, l_hat, n, m)

        return replaced(orig, blinn)


class MirrorWeightPower(Perturbed):
    """The mirror weight applied as ``kr^power`` (2: kr², twice) to the reflected ray."""

    #: render_generations: its one-pixel mirror has kr = 0.6
    caught_by = frozenset({"render_mirror_weight", "render_generations",
                           "render_branching_tree", "render_pixel_tree", "render_oracle"})

    def __init__(self, power: float = 2.0) -> None:
        super().__init__()
        self.power = power
        self.name = f"perturbed: mirror weight kr^{power:g}"

    def perturbation(self):
        power = self.power

        def patch(base):
            class Wrong(base):
                def reflected(self, g, hits, weight, stats):
                    kr = hits.kr
                    safe = np.where(kr > 0.0, kr, 1.0)
                    weight = np.where(kr > 0.0, weight * safe ** (power - 1.0), weight)
                    return super().reflected(g, hits, weight, stats)
            return Wrong

        return _integrator_subclass(patch)


class TransmissionFilterWrong(Perturbed):
    """The refracted ray's filter: ``kt^power·P`` (``power`` 2: kt applied twice) or,
    with ``colour=False``, ``kt`` alone (the filter colour not applied). Shadow rays keep
    the right filter."""

    caught_by = frozenset({"render_transmission_filter", "render_oracle"})

    def __init__(self, power: float = 2.0, colour: bool = True) -> None:
        super().__init__()
        self.power, self.colour = power, colour
        self.name = (f"perturbed: refracted ray filtered by kt^{power:g}·P" if colour
                     else "perturbed: refracted ray filtered by kt (no colour)")
        if colour and power != 1.0:  # the branching tree's white slabs: kt alone is right
            self.caught_by = self.caught_by | {"render_branching_tree", "render_pixel_tree"}

    def perturbation(self):
        import dataclasses

        power, colour = self.power, self.colour

        def patch(base):
            class Wrong(base):
                def transmit(self, g, hits, can_recurse, stats):
                    tab = hits.table
                    kt = tab.kt[None, :]
                    filt = (kt ** power) * tab.color if colour else np.broadcast_to(
                        kt, tab.filter.shape).copy()
                    hits.table = dataclasses.replace(tab, filter=filt.astype(tab.filter.dtype))
                    try:
                        return super().transmit(g, hits, can_recurse, stats)
                    finally:
                        hits.table = tab
            return Wrong

        return _integrator_subclass(patch)


class AmbientPerLight(Perturbed):
    """The ambient term added ``1 + extra·(L − 1)`` times with L lights (``extra`` = 1:
    once per light, the defect; small ``extra``: a slight excess per extra light)."""

    caught_by = frozenset({"render_ambient_lights", "render_light_defaults",
                           "render_oracle"})

    def __init__(self, extra: float = 1.0) -> None:
        super().__init__()
        self.extra = extra
        self.name = f"perturbed: ambient added {extra:g}× more per extra light"

    def perturbation(self):
        extra = self.extra

        def patch(base):
            class Wrong(base):
                def direct(self, hits, e, stats):
                    out = super().direct(hits, e, stats)
                    more = extra * max(0, len(self.lights) - 1)
                    return out + more * (hits.ka * hits.color) * self.ambient[:, None]
            return Wrong

        return _integrator_subclass(patch)


class _Unshadowed(np.ndarray):
    """Marks the Blinn term's values so that :class:`SpecularIgnoresShadow`'s sum drops
    their visibility."""


class SpecularIgnoresShadow(Perturbed):
    """The highlight not multiplied by the light's visibility (the diffuse term is);
    ``share`` < 1: the highlight's visibility ``(1 − share)·V + share``."""

    caught_by = frozenset({"render_highlight_in_shadow", "render_oracle"})

    def __init__(self, share: float = 1.0) -> None:
        super().__init__()
        self.share = share
        self.name = ("perturbed: highlight ignores the shadow" if share == 1.0
                     else f"perturbed: highlight {share:g} unshadowed")

    def perturbation(self):
        from reference_tracer import integrator

        blinn, sum_points = integrator._blinn, integrator._sum_points
        share = self.share

        def marked(e, l_hat, n, shininess):
            return blinn(e, l_hat, n, shininess).view(_Unshadowed)

        def summed(x, vis):
            if not isinstance(x, _Unshadowed):
                return sum_points(x, vis)
            x = np.asarray(x)
            free = sum_points(x, None)
            if share == 1.0 or vis is None:
                return free
            return (1.0 - share) * sum_points(x, vis) + share * free

        stack = contextlib.ExitStack()
        stack.enter_context(replaced(blinn, marked))
        stack.enter_context(replaced(sum_points, summed))
        return stack


@contextlib.contextmanager
def _class_attribute(cls: type, name: str, value: Any) -> Iterator[None]:
    """``cls.name`` set to ``value`` within the block."""
    old = vars(cls)[name]
    setattr(cls, name, value)
    try:
        yield
    finally:
        setattr(cls, name, old)


class AreaAttenuationFromCentre(Perturbed):
    """A multi-point light's points all attenuated by the distance to the light's centre
    (each point's own distance is meant, docs/chapter-formulas.md §10); POV-Ray's grid,
    which shades from the centre by definition, is left alone."""

    caught_by = frozenset({"render_area_light"})
    name = "perturbed: area-light attenuation from the centre"

    def perturbation(self):
        from reference_tracer.lights import area
        from reference_tracer.lights.base import Illumination, ShadowTarget

        orig = area.AreaLight.illuminate

        def illuminate(light, p):
            if light.strategy == "grid":
                yield from orig(light, p)
                return
            _, dc = area.toward(p, light.centre)
            share = 1.0 / light.n_points
            for a in range(0, light.n_points, area.POINTS_PER_RECORD):
                wk, dk = area._toward_points(p, light.points[:, a:a + area.POINTS_PER_RECORD])
                shadows = [ShadowTarget(wk[:, None], dk[None])] if light.casts_shadows else []
                att = area.attenuation(light.attenuation, np.broadcast_to(dc, dk.shape))
                yield Illumination(wk, share * att, shadows)

        return _class_attribute(area.AreaLight, "illuminate", illuminate)


def shading_controls() -> list[Any]:
    """The shading-rule controls at the amounts their tests use."""
    return [PhongHighlight(), ExponentScaled(4.0), ExponentScaled(ignored=True),
            MirrorWeightPower(2.0), TransmissionFilterWrong(2.0),
            TransmissionFilterWrong(colour=False), AmbientPerLight(1.0),
            SpecularIgnoresShadow(), AreaAttenuationFromCentre()]


# One scene field read wrong (the parameter-coverage matrix, benchmarks/render_coverage.py)

#: Defaults of the fields a scene may leave out (docs/scene-format.md), by section; a
#: field absent from a table is perturbed from its default (a light's, where it depends on
#: the light's type, from :func:`light_type_defaults`).
FIELD_DEFAULTS: dict[str, dict[str, Any]] = {
    "camera": {"up": [0.0, 0.0, 1.0], "fov": 60.0},
    "image": {"background": [0.0, 0.0, 0.0], "max_depth": 5, "depth_convention": "chapter",
              "min_weight": 0.5 / 65535.0},
    "shading": {"filter": "object"},
    "materials": {"color": [1.0, 1.0, 1.0], "ka": 0.2, "kd": 0.8, "ks": 0.5, "n": 20.0,
                  "plasticity": 1.0, "kr": 0.0, "kt": 0.0, "ior": 1.0},
    "lights": {"color": [1.0, 1.0, 1.0], "attenuation": [1.0, 0.0, 0.0], "shadows": True,
               "profile": "chapter", "c_max": 1.0, "c_min": 0.0, "radius": 30.0,
               "falloff": 45.0, "tightness": 0.0, "samples": 16, "strategy": "stratified",
               "seed": 0},
}

#: The other value of a two-way switch; strategies go to the next one.
SWITCHES = {"filter": ("object", "surface"), "depth_convention": ("chapter", "povray"),
            "strategy": ("stratified", "random", "fibonacci")}

#: Numeric fields perturbed upward (down would leave their valid range or change nothing).
UPWARD = frozenset({"ior", "falloff"})

#: Vector fields that are colours (perturbed per channel) rather than points or directions.
COLOURS = frozenset({"color", "background"})

#: Fixed direction of a geometric vector's perturbation.
_DIRECTION = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)


def perturb_value(key: str, value: Any, delta: float, gross: bool) -> Any:
    """``value`` of field ``key`` changed by the relative amount ``delta``: a number
    scaled by 1 − δ (1 + δ for :data:`UPWARD`; 0 becomes δ), a colour per channel, a
    point or direction moved by δ·max(|v|, 1), an integer +1 (gross: doubled; ``max_depth``
    − 1, ``samples`` a quarter), a
    switch flipped, a boolean negated."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, str):
        order = SWITCHES.get(key, (value,))
        return order[(order.index(value) + 1) % len(order)] if value in order else value
    if isinstance(value, int):
        if key == "max_depth" and gross:
            return max(1, value - 1)
        if key == "samples" and gross:  # more points only lower the noise: a quarter
            return max(1, value // 4)
        return 2 * value if gross and value > 0 else value + 1
    if isinstance(value, float):
        if value == 0.0:
            return delta
        return value * (1.0 + delta if key in UPWARD else 1.0 - delta)
    v = list(value)
    if all(isinstance(x, int) and not isinstance(x, bool) for x in v) and key == "grid":
        return [2 * x for x in v] if gross else [v[0] + 1, *v[1:]]
    a = np.asarray(v, dtype=np.float64)
    if key in COLOURS:
        return np.where(a > 0.0, a * (1.0 - delta), delta).tolist()
    return (a + delta * max(float(np.linalg.norm(a)), 1.0) * _DIRECTION).tolist()


class FieldPerturbed(_SceneEdit):
    """The scene field ``section.key`` (component ``index`` of a coefficient list) read
    wrong by ``delta`` in every scene rendered: ``section`` is ``camera``, ``image``,
    ``shading``, ``materials`` (every material) or ``lights.TYPE`` (every light of that
    type); a field a table leaves out is perturbed from its default."""

    def __init__(self, section: str, key: str, delta: float = 0.01, index: int | None = None,
                 gross: bool = False) -> None:
        super().__init__()
        self.section, self.key, self.delta, self.index, self.gross = (
            section, key, delta, index, gross)
        field = f"{section}.{key}" + ("" if index is None else f"[{index}]")
        self.field = field
        self.name = f"perturbed: {field} ({'gross' if gross else f'δ = {delta:g}'})"

    def _change(self, table: dict, defaults: dict) -> dict:
        if self.key not in table and (self.key not in defaults or not _applies(self.key, table)):
            return table
        value = table.get(self.key, defaults.get(self.key))
        if self.key == "profile":  # the other profile with the matching cone
            return _other_profile(table)
        if self.index is not None:
            value = list(value)
            value[self.index] = perturb_value(f"{self.key}[]", float(value[self.index]),
                                              self.delta, self.gross)
        else:
            value = perturb_value(self.key, value, self.delta, self.gross)
        return {**table, self.key: value}

    def edit(self, sc: dict) -> dict:
        sec = self.section
        if sec in ("camera", "image", "shading"):
            return {**sc, sec: self._change(dict(sc.get(sec, {})), FIELD_DEFAULTS[sec])}
        if sec == "materials":
            return {**sc, "materials": {k: self._change(dict(m), FIELD_DEFAULTS["materials"])
                                        for k, m in sc.get("materials", {}).items()}}
        kind = sec.split(".", 1)[1]
        defaults = {**FIELD_DEFAULTS["lights"], **light_type_defaults(kind)}
        lights = [self._change(dict(li), defaults) if li["type"] == kind
                  else li for li in sc.get("lights", [])]
        return {**sc, "lights": lights}


def light_type_defaults(kind: str) -> dict[str, Any]:
    """Defaults of a light of type ``kind`` that depend on the type, over
    :data:`FIELD_DEFAULTS` ``["lights"]``: a grid light's ``grid``, ``[16, 1]`` on a tube
    and ``[8, 8]`` on a window (docs/scene-format.md, ``[[lights]]``; the suite's copy is
    ``scenes.GRID_DEFAULTS``)."""
    from .. import scenes

    grid = scenes.GRID_DEFAULTS.get(kind)
    return {} if grid is None else {"grid": list(grid)}


#: Spotlight fields of one profile only.
_PROFILE_FIELDS = {"chapter": frozenset({"angle", "c_max", "c_min"}),
                   "povray": frozenset({"radius", "falloff", "tightness"})}


def _applies(key: str, table: dict) -> bool:
    """Whether a default-valued ``key`` belongs in ``table`` (a spotlight's profile
    fields, an area light's ``samples`` unless it is POV-Ray's grid, its ``grid`` only
    then)."""
    kind = table.get("type")
    if kind == "spot":
        profile = table.get("profile", "chapter")
        other = _PROFILE_FIELDS["povray" if profile == "chapter" else "chapter"]
        return key not in other
    if kind in ("sphere", "tube", "window"):
        grid = table.get("strategy") == "grid"
        return not (key == "samples" and grid) and (key != "grid" or grid)
    return kind is None or key not in ("samples", "strategy", "seed", "profile", "c_max",
                                       "c_min", "radius", "falloff", "tightness")


def _other_profile(light: dict) -> dict:
    """A spotlight switched to the other profile over the same cone."""
    out = {k: v for k, v in light.items()
           if k not in ("profile", "angle", "c_max", "c_min", "radius", "falloff", "tightness")}
    if light.get("profile", "chapter") == "chapter":
        half = float(light["angle"]) / 2.0
        return {**out, "profile": "povray", "radius": half, "falloff": half}
    return {**out, "profile": "chapter", "angle": 2.0 * float(light.get("falloff", 45.0))}


# Reach: a camera inside glass, a grid light of more than 16 points (docs/render-checks.md,
# "Rule coverage")

class CameraOutsideMedia(Perturbed):
    """Starts every camera ray in air, wherever the eye is (the solids containing the
    camera ignored: ``reference_tracer.media.Media.starting`` returns empty stacks)."""

    name = "perturbed: camera rays start in air"
    caught_by = frozenset({"render_camera_in_glass", "render_plane_medium",
                           "render_eye_inner_solid", "render_tir_medium",
                           # the eye in water in both (issue 24's sixth stop)
                           "render_torus_inside", "render_parallel_faces"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import media

        original = media.Media.starting

        def in_air(self_, point, n):
            stack, depth = original(self_, point, n)
            return np.full_like(stack, -1), np.zeros_like(depth)

        media.Media.starting = in_air
        try:
            yield
        finally:
            media.Media.starting = original


class GridCapped(_SceneEdit):
    """A grid light of more than ``cap`` points rendered with ``n2`` cut to
    ``cap // n1`` (a fixed buffer of ``cap`` light points)."""

    caught_by = frozenset({"render_grid_light"})

    def __init__(self, cap: int = 16) -> None:
        super().__init__()
        self.cap = cap
        self.name = f"perturbed: grid lights capped at {cap} points"

    def edit(self, sc: dict) -> dict:
        lights = []
        for light in sc.get("lights", []):
            g = light.get("grid")
            if g is not None and g[0] * g[1] > self.cap:
                light = {**light, "grid": [g[0], max(1, self.cap // g[0])]}
            lights.append(light)
        return {**sc, "lights": lights}


class InnermostRemoved(Perturbed):
    """Leaving a solid removes the innermost solid of the ray's media stack, whichever
    solid was left (``reference_tracer.media.remove`` told every ray left its top)."""

    name = "perturbed: leaving a solid pops the innermost one"
    caught_by = frozenset({"render_media_overlap"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import media

        original = media.remove

        def pop(stack, depth, objs, mask):
            return original(stack, depth, media.top(stack, depth), mask)

        media.remove = pop
        try:
            yield
        finally:
            media.remove = original


class TouchingIgnored(Perturbed):
    """A ray leaving a solid is never pushed into a touching one
    (``reference_tracer.media.Media._enter_touching`` returns the stack unchanged): a
    zero-width air gap between touching solids."""

    name = "perturbed: touching solids ignored"
    caught_by = frozenset({"render_media_overlap", "render_lone_leaving"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import media

        original = media.Media._enter_touching
        media.Media._enter_touching = lambda self_, p, n_face, obj, leave, stack, depth: stack
        try:
            yield
        finally:
            media.Media._enter_touching = original


class LoneReflectionDropped(Perturbed):
    """A generation of exactly one reflected ray is dropped (``Integrator.reflected``
    returns nothing when it would return one ray)."""

    name = "perturbed: a lone reflected ray dropped"
    caught_by = frozenset({"render_generations", "render_pixel_tree"})  # its 1st reflection

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import integrator

        original = integrator.Integrator.reflected

        def reflected(self_, g, hits, weight, stats):
            out = original(self_, g, hits, weight, stats)
            return None if out is not None and out.size == 1 else out

        integrator.Integrator.reflected = reflected
        try:
            yield
        finally:
            integrator.Integrator.reflected = original


# Rule coverage, third round: a grid light across a tangent plane, a light whose shadow rays
# all miss, more media than a fixed stack holds, an omitted spot field (docs/render-checks.md)

@contextlib.contextmanager
def _swapped(owner: Any, name: str, make: Callable[[Any], Any]) -> Iterator[None]:
    """Within the block, ``owner.name`` is ``make(original)``; restored on exit."""
    original = getattr(owner, name)
    setattr(owner, name, make(original))
    try:
        yield
    finally:
        setattr(owner, name, original)


class StraddlingOnNormalSide(Perturbed):
    """Every shadow ray of a hit whose grid light straddles its tangent plane starts on
    the side its outward normal faces (``reference_tracer.shadows._light_side`` says +1
    where it says 0): rays toward the light points behind the plane are spawned across
    the surface and told the solid is left outward."""

    name = "perturbed: straddling grid rays spawned on the normal's side"
    caught_by = frozenset({"render_grid_tangent", "render_oracle"})

    def perturbation(self):
        from reference_tracer import shadows

        def make(original):
            def forced(hits, centre, radius):
                side = original(hits, centre, radius)
                return np.where(side == 0, 1, side).astype(side.dtype)
            return forced

        return _swapped(shadows, "_light_side", make)


class CulledAsBlocked(Perturbed):
    """A light sample whose shadow ray culling finds nothing to test gets visibility 0
    instead of 1 (``Visibility._traced``'s no-ray-needed shortcut read as "blocked")."""

    name = "perturbed: shadow rays culled as blocked"
    caught_by = frozenset({"render_grid_tangent"})

    def perturbation(self):
        from reference_tracer import shadows

        def make(original):
            def traced(self_, ill, act, ma):
                needed = None if self_.needed is None else self_.needed[ma]
                if needed is not None and not needed.any() and ill.one_ray_each:
                    return np.zeros((1, act.size), dtype=self_.hits.point.dtype)
                return original(self_, ill, act, ma)
            return traced

        return _swapped(shadows.Visibility, "_traced", make)


class StackCapped(Perturbed):
    """A medium stack of at most ``cap`` solids: a solid entered beyond the ``cap``-th is
    not recorded (``Media.cross`` truncates each ray's stack to ``cap`` rows)."""

    caught_by = frozenset({"render_media_overlap"})

    def __init__(self, cap: int = 8) -> None:
        super().__init__()
        self.cap = cap
        self.name = f"perturbed: medium stack capped at {cap} solids"

    def perturbation(self):
        from reference_tracer import media

        cap = self.cap

        def make(original):
            def cross(self_, stack, depth, obj, entering, p, n_face):
                st, dp, n1, n2 = original(self_, stack, depth, obj, entering, p, n_face)
                if st.shape[0] > cap:
                    st = st.copy()
                    st[cap:] = -1
                    dp = np.minimum(dp, cap)
                    n2 = np.where(self_.world.table.closed[obj], self_.index(st, dp), n2)
                return st, dp, n1, n2
            return cross

        return _swapped(media.Media, "cross", make)


class SpotDefaultTightness(_SceneEdit):
    """A POV-Ray-profile spotlight that leaves ``tightness`` out is rendered with
    ``tightness`` = ``value`` instead of the documented default 0."""

    caught_by = frozenset({"render_spot_cone", "render_light_defaults",
                           "render_oracle"})

    def __init__(self, value: float = 1.0) -> None:
        super().__init__()
        self.value = value
        self.name = f"perturbed: spot tightness defaults to {value:g}"

    def edit(self, sc: dict) -> dict:
        lights = [{**li, "tightness": self.value}
                  if li.get("type") == "spot" and li.get("profile") == "povray"
                  and "tightness" not in li else li for li in sc.get("lights", [])]
        return {**sc, "lights": lights}


class SplitLosesHalf(Perturbed):
    """A generation too large to trace at once loses its second part when it is split
    (``reference_tracer.integrator.split`` returns the first part only)."""

    name = "perturbed: a split generation loses its second half"
    caught_by = frozenset({"render_branching_tree", "render_pixel_tree"})

    def perturbation(self):
        from reference_tracer import integrator

        return _swapped(integrator, "split", lambda original: lambda g: original(g)[:1])


def coverage_controls() -> list[Any]:
    """The controls of the third round's rule-coverage scenes (grid light across a tangent
    plane, culled shadow rays, more than 8 media, the spot's omitted tightness, a
    generation split in two)."""
    return [StraddlingOnNormalSide(), CulledAsBlocked(), StackCapped(8), SpotDefaultTightness(),
            SplitLosesHalf()]


class LightDefaultColour(_SceneEdit):
    """A light of type ``kind`` that leaves ``color`` out is rendered with
    [``value``, 1, 1] instead of the documented default [1, 1, 1]."""

    caught_by = frozenset({"render_light_defaults"})
    #: Light types whose colour default render_oracle's scenes measurably depend on.
    ORACLE = frozenset({"ambient", "spot", "point", "directional"})

    def __init__(self, kind: str = "point", value: float = 2.0) -> None:
        super().__init__()
        self.kind, self.value = kind, value
        self.name = f"perturbed: {kind} light colour defaults to [{value:g}, 1, 1]"
        if kind in self.ORACLE:
            self.caught_by = self.caught_by | {"render_oracle"}

    def edit(self, sc: dict) -> dict:
        lights = [{**li, "color": [self.value, 1.0, 1.0]}
                  if li.get("type") == self.kind and "color" not in li else li
                  for li in sc.get("lights", [])]
        return {**sc, "lights": lights}


class LightDefaultUnshadowed(_SceneEdit):
    """A light of type ``kind`` that leaves ``shadows`` out casts none (the documented
    default is true)."""

    #: The other checks whose scenes leave ``shadows`` out, per light type.
    ALSO = {"point": {"render_highlight_in_shadow", "render_oracle"},
            "spot": {"render_highlight_in_shadow", "render_oracle"},
            "directional": {"render_image_sizes", "render_shadow_filter_product"}}

    def __init__(self, kind: str = "point") -> None:
        super().__init__()
        self.kind = kind
        self.name = f"perturbed: {kind} light shadows default to false"
        self.caught_by = frozenset({"render_light_defaults", *self.ALSO.get(kind, ())})

    def edit(self, sc: dict) -> dict:
        lights = [{**li, "shadows": False}
                  if li.get("type") == self.kind and "shadows" not in li else li
                  for li in sc.get("lights", [])]
        return {**sc, "lights": lights}


class EyeMediumOneRowDeep(Perturbed):
    """The solids containing the camera are on its rays' medium stacks, but the depth is
    one too many (``Media.starting`` adds a row of −1 and counts it): the eye's medium
    reads as air until the ray leaves one of those solids."""

    name = "perturbed: the eye's medium stack one row too deep"
    caught_by = frozenset({"render_eye_inner_solid", "render_tir_medium",
                           "render_torus_inside"})  # the eye in the torus and the water

    def perturbation(self):
        from reference_tracer import media

        def make(original):
            def deeper(self_, point, n):
                stack, depth = original(self_, point, n)
                grown = np.concatenate((stack, np.full((1, n), -1, stack.dtype)))
                return grown, depth + (depth > 0)
            return deeper

        return _swapped(media.Media, "starting", make)


def defaults_controls() -> list[Any]:
    """The controls of ``render_light_defaults`` (fourth round): each light type's colour
    default, and each shadowing type's shadows default."""
    return [*(LightDefaultColour(k) for k in ("ambient", "point", "directional", "spot",
                                              "sphere")),
            *(LightDefaultUnshadowed(k) for k in ("point", "directional", "spot", "sphere"))]


class GridRemainderDropped(Perturbed):
    """A grid light of more than 16 points traced in batches of 16, a last batch of fewer
    never traced nor counted (``_GridShadows`` yields only its first and its full
    batches)."""

    name = "perturbed: a grid light's last partial batch of points dropped"
    caught_by = frozenset({"render_grid_remainder"})

    def perturbation(self):
        from reference_tracer.lights import area

        def make(original):
            def full_only(self_):
                return (t for i, t in enumerate(original(self_))
                        if i == 0 or t.rays_per_sample == 16)
            return full_only

        return _swapped(area._GridShadows, "__iter__", make)


class TirCrossesMedia(Perturbed):
    """A totally reflected ray is traced as the transmitted one (along the mirror
    direction, with the transmitted weight and the medium stack of the crossing it did
    not make): the integrator's ``refract`` reports no total reflection."""

    name = "perturbed: a totally reflected ray takes the crossed medium"
    caught_by = frozenset({"render_tir_medium"})

    def perturbation(self):
        from reference_tracer import integrator

        def make(original):
            def no_tir(d, n, eta):
                t, tir = original(d, n, eta)
                return t, np.zeros_like(tir)
            return no_tir

        return _swapped(integrator, "refract", make)


class GrowthOneShort(Perturbed):
    """A medium stack asked for one row more than it has is not grown (``media.grow``
    grows only when asked for two or more rows beyond its height)."""

    name = "perturbed: a medium stack grows one row too late"
    caught_by = frozenset({"render_nested_nine", "render_media_overlap"})

    def perturbation(self):
        from reference_tracer import media

        def make(original):
            def late(stack, rows):
                return stack if rows <= stack.shape[0] + 1 else original(stack, rows)
            return late

        return _swapped(media, "grow", make)


class SplitOnePixelLoses(Perturbed):
    """A generation of one pixel's rays too large to trace at once loses its second half
    when split (``reference_tracer.integrator.split``; generations of several pixels are
    split whole, by pixel ranges)."""

    name = "perturbed: a split one-pixel generation loses its second half"
    caught_by = frozenset({"render_pixel_tree"})

    def perturbation(self):
        from reference_tracer import integrator

        def make(original):
            def split(g):
                parts = original(g)
                return parts[:1] if int(g.pixel.min()) == int(g.pixel.max()) else parts
            return split

        return _swapped(integrator, "split", make)


def inner_solid_controls() -> list[Any]:
    """The controls of the fourth round's media and grid scenes (``render_eye_inner_solid``,
    ``render_grid_remainder``, ``render_tir_medium``, ``render_nested_nine``,
    ``render_pixel_tree``)."""
    return [EyeMediumOneRowDeep(), GridRemainderDropped(), TirCrossesMedia(), GrowthOneShort(),
            SplitOnePixelLoses()]


def reach_controls() -> list[Any]:
    """The controls of the reach checks (camera in glass, grid lights over 16 points,
    overlapping and touching solids, a lone reflected ray)."""
    return [CameraOutsideMedia(), GridCapped(16), InnermostRemoved(), TouchingIgnored(),
            LoneReflectionDropped()]


# Reach of the function-level issue's render checks: a cylinder's caps, a plane as a solid,
# images of 1, 3 and 7 pixels, the light behind on the eye ray (docs/function-checks.md §4)

class CapNormalScaled(Perturbed):
    """A capped cylinder's cap normals scaled by ``factor`` (not unit: the diffuse term of
    a cap scales with it)."""

    # a cap's normal read for entering (render_parallel_faces) and, since the sixteenth
    # stop, for leaving render_plane_medium's cylinder water through its top cap
    caught_by = frozenset({"render_cylinder_caps", "render_parallel_faces",
                           "render_plane_medium"})

    def __init__(self, factor: float = 2.0) -> None:
        super().__init__()
        self.factor = factor
        self.name = f"perturbed: cylinder cap normals × {factor:g}"

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.shapes import cylinder

        original = cylinder.Cylinder.normal

        def normal(self_, p):
            n = original(self_, p)
            z, _, rho = self_._parts(p)
            cap, _ = self_._on_cap(z, rho)
            return np.where(cap, self.factor * n, n)

        with patch.object(cylinder.Cylinder, "normal", normal):
            yield


class _NotSolid(Perturbed):
    """A shape kind taken for a surface, not a solid (its class's ``closed`` false): no
    medium, a filter at every crossing."""

    #: (module of reference_tracer.shapes, class name) of the kind
    shape: tuple[str, str]
    caught_by = frozenset({"render_plane_medium"})

    @contextlib.contextmanager
    def perturbation(self):
        import importlib

        module, cls = self.shape
        kind = getattr(importlib.import_module(f"reference_tracer.shapes.{module}"), cls)
        with patch.object(kind, "closed", False):
            yield


class PlaneNotSolid(_NotSolid):
    """A plane is a surface, not the solid half-space behind it (``Plane.closed`` false)."""

    name = "perturbed: a plane bounds no solid"
    shape = ("plane", "Plane")


class HalfCylinderNotSolid(_NotSolid):
    """A half-cylinder is a surface, not a solid (``HalfCylinder.closed`` false:
    function-level mutant 1377)."""

    name = "perturbed: a half-cylinder bounds no solid"
    shape = ("half_cylinder", "HalfCylinder")


class TorusAxisAsWritten(Perturbed):
    """A torus's axis used as the scene writes it, not normalised (``Torus.__init__``
    patched: its ``axis`` is the written vector and its frame ``u, v`` the tracer's
    ``orthonormal_basis`` of it). A unit axis is unchanged; one written 3 long makes the
    tube 3 times thinner along the axis."""

    name = "perturbed: a torus axis used unnormalised"
    caught_by = frozenset({"render_torus_outline"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.shapes import torus
        from reference_tracer.vec import orthonormal_basis

        original = torus.Torus.__init__

        def init(self_, center, axis, major_radius, minor_radius):
            original(self_, center, axis, major_radius, minor_radius)
            self_.axis = self_.axis * float(np.linalg.norm(np.asarray(axis, dtype=float)))
            self_.u, self_.v = orthonormal_basis(self_.axis)

        with patch.object(torus.Torus, "__init__", init):
            yield


class ThreeRaysAsColours(Perturbed):
    """``reference_tracer.vec.rgb`` tells a one-row batch from a colour batch by its number
    of columns: a batch of exactly three rays is taken for three colour rows."""

    name = "perturbed: a batch of three rays taken for colour rows"
    caught_by = frozenset({"render_image_sizes", "render_oracle"})  # its render raises

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import vec

        original = vec.rgb

        def rgb(a):
            return a if a.shape[-1] == 3 else np.repeat(a, 3, axis=0)

        with replaced(original, rgb):
            yield


class HalfVectorUnguarded(Perturbed):
    """The Blinn half vector normalised by a plain division, so ``E + L̂ = 0`` gives
    ``0/0`` = NaN, which the highlight's zero weight does not remove (``0·NaN``)."""

    name = "perturbed: half vector 0/0 when the light is behind on the eye ray"
    caught_by = frozenset({"render_half_vector"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import integrator

        def blinn(e, l_hat, n, shininess):
            v = (e[:, None, :] + l_hat).reshape(3, -1)
            with np.errstate(invalid="ignore"):
                h = (v / np.sqrt(np.sum(v * v, axis=0))).reshape(l_hat.shape)
            return integrator._power(np.maximum(integrator.dot(h, n), 0.0), shininess)

        with replaced(integrator._blinn, blinn):
            yield


def function_reach_controls() -> list[Any]:
    """The controls of render_cylinder_caps, render_plane_medium, render_image_sizes,
    render_half_vector and render_torus_outline."""
    return [CapNormalScaled(2.0), PlaneNotSolid(), HalfCylinderNotSolid(), ThreeRaysAsColours(),
            HalfVectorUnguarded(), TorusAxisAsWritten()]


# The held-out 40's live rules (docs/render-checks.md, "Rule coverage"): the background behind
# hit rays, a light direction within distance 1

class BackgroundOnHits(Perturbed):
    """``fraction`` of the background colour added to every hit ray's direct term, as to
    the rays that escape (the background read as light behind every object). Also in
    generations where no ray escapes (the held-out mutant 72 only adds it where some ray
    does), so the two scenes whose hit rays all see a background fail too."""

    caught_by = frozenset({"render_background_row", "render_generations", "render_tir_prism",
                           "render_oracle"})

    def __init__(self, fraction: float = 1.0) -> None:
        super().__init__()
        self.fraction = fraction
        self.name = f"perturbed: {fraction:g} × the background added to hit rays"

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import integrator

        original = integrator.Integrator.direct
        fraction = self.fraction

        def direct(self_, hits, e, stats):
            return original(self_, hits, e, stats) + fraction * self_.background[:, None]

        with patch.object(integrator.Integrator, "direct", direct):
            yield


class NearLightUnnormalised(Perturbed):
    """Light directions (``lights.point.toward``, the point and area lights' centre)
    normalised only beyond distance ``threshold``: nearer, ``L̂`` is ``L − p`` itself."""

    caught_by = frozenset({"render_background_row"})

    def __init__(self, threshold: float = 1.0) -> None:
        super().__init__()
        self.threshold = threshold
        self.name = f"perturbed: light directions normalised only beyond distance {threshold:g}"

    def perturbation(self):
        from reference_tracer.lights import point

        original, threshold = point.toward, self.threshold

        def toward(p, q):
            v, d = original(p, q)
            return np.where(d > threshold, v, v * d), d

        return replaced(original, toward)


class LoneLeavingUntouched(Perturbed):
    """A generation with exactly one ray leaving a solid skips the touching rule
    (``Media._enter_touching`` returns the stack unchanged for it): a zero-width air gap
    behind a lone leaving ray."""

    name = "perturbed: a lone leaving ray ignores a touching solid"
    caught_by = frozenset({"render_lone_leaving"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import media

        original = media.Media._enter_touching

        def enter(self_, p, n_face, obj, leave, stack, depth):
            if np.count_nonzero(leave) == 1:
                return stack
            return original(self_, p, n_face, obj, leave, stack, depth)

        with patch.object(media.Media, "_enter_touching", enter):
            yield


def heldout_controls() -> list[Any]:
    """The controls of :mod:`optics_checks.checks.render_background_row` and
    :mod:`optics_checks.checks.render_lone_leaving`."""
    return [BackgroundOnHits(), NearLightUnnormalised(), LoneLeavingUntouched()]


class BelowTakenAbove(Perturbed):
    """A hit with a POV-Ray grid light wholly below its tangent plane (``shadows._light_side``
    −1) is classed as having it wholly above (+1), so its shadow rays start on the outer
    side of the surface. A ray inside a glass box meeting its bottom face, lit from above
    by a tube grid light, then has shadow rays that cross the box's bottom face again:
    filtered by S² instead of S under ``filter = "surface"`` (render_oracle's scene 1;
    docs/render-checks.md, "Rule coverage": held-out mutant 318). The inner side of an
    opaque ball seen from its centre, lit by a grid window outside it, then loses the
    ball's own shadow (render_area_light's inside-the-ball scene, eleventh round)."""

    name = "perturbed: a grid light wholly below a hit taken as above it"
    caught_by = frozenset({"render_oracle", "render_area_light"})

    def perturbation(self):
        from reference_tracer import shadows

        original = shadows._light_side

        def above(hits, centre, radius):
            side = original(hits, centre, radius)
            return np.where(side == -1, 1, side).astype(side.dtype)

        return patch.object(shadows, "_light_side", above)


def oracle_controls() -> list[Any]:
    """The control of :mod:`optics_checks.checks.render_oracle`."""
    return [BelowTakenAbove()]


class TirWeightWithoutTransmission(Perturbed):
    """A generation none of whose hits can transmit returns a TIR weight of ``delta``
    instead of 0, so each of its hits reflects with kr + ``delta`` (held-out mutant 140's
    rule): a scene with a transparent object that no camera ray meets
    (render_oracle's ``oracle_unseen_glass``; render_mirror_weight's mirrored caustic,
    whose kr = 0.5 mirror then reflects with 1.5) shows it."""

    caught_by = frozenset({"render_oracle", "render_mirror_weight"})

    def __init__(self, delta: float = 1.0) -> None:
        super().__init__()
        self.delta = delta
        self.name = f"perturbed: TIR weight {delta:g} where no hit of a generation transmits"

    def perturbation(self):
        from reference_tracer import integrator

        original = integrator.Integrator.transmit
        delta = self.delta

        def transmit(self, g, hits, can_recurse, stats):
            if not np.any(can_recurse & (hits.kt > 0.0)):
                return None, delta
            return original(self, g, hits, can_recurse, stats)

        return patch.object(integrator.Integrator, "transmit", transmit)


class GenerationStopsAtLimit(Perturbed):
    """A generation holding one hit at ``max_depth`` gives no hit children at all (``any``
    read as ``all``, held-out mutant 87's rule): under ``depth_convention = "povray"`` a
    generation mixes levels, and the rays below the limit lose their children
    (render_oracle's ``oracle_matched_depth``)."""

    name = "perturbed: a generation stops where one of its hits is at max_depth"
    caught_by = frozenset({"render_oracle"})

    def perturbation(self):
        from reference_tracer import integrator

        original = integrator.Integrator.step

        def step(self, g, acc, first_pixel, stats):
            nxt = original(self, g, acc, first_pixel, stats)
            if nxt is not None:
                hits = self.world.intersect(g.o, g.d)
                if hits.size and not np.all(g.level[hits.ray] < self.image.max_depth):
                    return None
            return nxt

        return patch.object(integrator.Integrator, "step", step)


class RangeEndRejected(Perturbed):
    """The reader rejects an attenuation coefficient at the lower end of its documented
    range (exactly 1e-12, docs/hostile-input.md), a legal scene (held-out mutant 606's
    rule; render_oracle's ``oracle_bounds_low``)."""

    name = "perturbed: an attenuation coefficient of exactly 1e-12 rejected"
    # its render raises; and the legal neighbours 1e-12 of render_refuses_forbidden_scenes
    caught_by = frozenset({"render_oracle", "render_refuses_forbidden_scenes"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.fields import SceneError
        from reference_tracer.lights import attenuation
        from reference_tracer.limits import MIN_ATTENUATION

        original = attenuation.read_attenuation

        def read(t):
            coeffs = original(t)
            if MIN_ATTENUATION in coeffs:
                raise SceneError(f"{t.name('attenuation')} coefficients must exceed "
                                 f"{MIN_ATTENUATION:g}")
            return coeffs

        with replaced(original, read):
            yield


def oracle_class_controls() -> list[Any]:
    """The controls of render_oracle's class scenes (docs/render-checks.md)."""
    return [TirWeightWithoutTransmission(), GenerationStopsAtLimit(), RangeEndRejected()]


class GridDefaultShifted(_SceneEdit):
    """A grid light of type ``kind`` that leaves ``grid`` out gets one more point along
    ``axis`` than the documented default (tube [16, 1] → [17, 1], window [8, 8] → [9, 8]
    or [8, 9]: held-out mutants 572, 585 and 586)."""

    CHECK = {"tube": "render_area_light", "window": "render_penumbra"}

    def __init__(self, kind: str = "tube", axis: int = 1) -> None:
        super().__init__()
        from .. import scenes

        self.kind = kind
        n1, n2 = scenes.GRID_DEFAULTS[kind]
        self.grid = [n1 + 1, n2] if axis == 1 else [n1, n2 + 1]
        self.name = f"perturbed: {kind} grid default {self.grid}"
        self.caught_by = frozenset({self.CHECK[kind]})

    def edit(self, sc: dict) -> dict:
        lights = [dict(t, grid=self.grid) if t["type"] == self.kind
                  and t.get("strategy") == "grid" and "grid" not in t else t
                  for t in sc.get("lights", [])]
        return {**sc, "lights": lights}


class FibonacciMirrored(Perturbed):
    """The ``fibonacci`` unit-square set mirrored, u → 1 − u: the lattice's mirror image,
    which no toroidal shift of the documented lattice gives (held-out mutants 564, 589,
    590; render_area_light's fitted shift)."""

    name = "perturbed: the Fibonacci lattice mirrored"
    caught_by = frozenset({"render_area_light"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import sampling

        original = sampling.square_points

        def square_points(n, strategy, rng):
            pts = original(n, strategy, rng)
            if strategy == "fibonacci":
                pts = np.stack((1.0 - pts[:, 0], pts[:, 1]), axis=1)
            return pts

        with replaced(original, square_points):
            yield


def area_class_controls() -> list[Any]:
    """The controls of the grid defaults and the Fibonacci fit (render_area_light,
    render_penumbra)."""
    return [GridDefaultShifted("tube"), GridDefaultShifted("window"),
            GridDefaultShifted("window", axis=2), FibonacciMirrored()]


class FibonacciRatioScaled(Perturbed):
    """The ``fibonacci`` lattice built with the golden ratio × (1 + ``delta``), the same
    seeded shift: render_area_light's smallest detected change of the lattice."""

    caught_by = frozenset({"render_area_light"})

    def __init__(self, delta: float = 1e-3) -> None:
        super().__init__()
        self.delta = delta
        self.name = f"perturbed: Fibonacci ratio × (1 + {delta:g})"

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import sampling

        original = sampling.square_points
        ratio = (1.0 + 5.0 ** 0.5) / 2.0 * (1.0 + self.delta)

        def square_points(n, strategy, rng):
            if strategy != "fibonacci":
                return original(n, strategy, rng)
            i = np.arange(n)
            pts = np.stack(((i + 0.5) / n, np.mod(i / ratio, 1.0)), axis=1)
            return np.mod(pts + rng.random(2), 1.0)

        with replaced(original, square_points):
            yield


class OpenShapeEntersMedia(Perturbed):
    """An open shape (a rectangle, disk or tube) that a ray enters from its front is pushed
    on the ray's media stack, though it bounds no volume; the crossing itself stays unbent
    (held-out mutant 377's rule). A solid met after a pane of index ≠ 1 then refracts from
    the pane's index instead of the air's (render_oracle's ``oracle_pane_mirror``)."""

    name = "perturbed: an open shape entered is pushed on the media stack"
    caught_by = frozenset({"render_oracle"})

    def perturbation(self):
        from reference_tracer import media

        original = media.Media.cross

        def cross(self, stack, depth, obj, entering, p, n_face):
            new_stack, new_depth, n1, n2 = original(self, stack, depth, obj, entering, p,
                                                    n_face)
            push = np.flatnonzero(~self.world.table.closed[obj] & entering
                                  & ~media.on_stack(stack, depth, obj))
            if push.size:
                new_stack = media.grow(new_stack, int(new_depth[push].max()) + 1).copy()
                new_depth = new_depth.copy()
                new_stack[new_depth[push], push] = obj[push]
                new_depth[push] += 1
            return new_stack, new_depth, n1, n2

        return patch.object(media.Media, "cross", cross)


class ThresholdWeightDropped(Perturbed):
    """A reflected ray whose weight equals ``min_weight`` is dropped, as if the rule were
    "traced above the threshold" (held-out mutant 99's rule): under ``min_weight = 1`` a
    mirror of kr = 1 goes dark but for its own shading (render_oracle's
    ``oracle_pane_mirror``)."""

    name = "perturbed: a reflected weight equal to min_weight dropped"
    caught_by = frozenset({"render_oracle"})

    def perturbation(self):
        from reference_tracer import integrator

        original = integrator.Integrator.reflected

        def reflected(self, g, hits, weight, stats):
            # each channel of the child's weight w·k, the largest compared as the tracer does
            big = np.max(g.weight * weight[None], axis=0) if weight.size else weight
            weight = np.where(big > self.image.min_weight, weight, 0.0)
            return original(self, g, hits, weight, stats)

        return patch.object(integrator.Integrator, "reflected", reflected)


class PngRowBlocksFromWidth(Perturbed):
    """The PNG writers count their 64-row blocks over the image's width instead of its
    height (held-out mutant 459's rule): an image taller than 64·⌈width/64⌉ rows is
    written short (render_png_encoding's and render_preview_encoding's 48 × 70 wall)."""

    name = "perturbed: PNG row blocks counted from the width"
    caught_by = frozenset({"render_png_encoding", "render_preview_encoding"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer import image

        def packed_rows(img, encode):
            for a in range(0, img.shape[1], image.ROW_BLOCK):
                block = encode(img[a : a + image.ROW_BLOCK])
                data = block.astype(block.dtype.newbyteorder(">"), copy=False)
                yield from (row.tobytes() for row in data.reshape(-1, img.shape[1] * 3))

        with patch.object(image, "_packed_rows", packed_rows):
            yield

    def render_png(self, scene_path, width, height, path):
        with self.perturbation():
            super().render_png(scene_path, width, height, path)

    def render_preview(self, scene_path, width, height, path):
        with self.perturbation():
            super().render_preview(scene_path, width, height, path)



class _CommonEdit(Perturbed):
    """Base: the area lights' common reader (``lights/area.py`` ``_common``) with its
    result ``(strategy, n, rng, kw)`` passed through :meth:`edit`."""

    def edit(self, t: Any, shape_kind: str, got: tuple) -> tuple:  # pragma: no cover
        raise NotImplementedError

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.lights import area

        original = area._common

        def common(t, shape_kind):
            return self.edit(t, shape_kind, original(t, shape_kind))

        with patch.object(area, "_common", common):
            yield


class SampledLightEndRejected(_CommonEdit):
    """The reader rejects a legal sampled area light: ``samples = 1``, the lower end of
    its range (``rule="samples"``, held-out mutant 521), or ``seed-naive`` on a sphere
    light, the one shape it is for (``rule="seed-naive"``, held-out mutant 514).
    render_area_light's one-point scene has both; its render raises."""

    caught_by = frozenset({"render_area_light"})

    def __init__(self, rule: str = "samples") -> None:
        super().__init__()
        self.rule = rule
        self.name = {"samples": "perturbed: a sampled light of samples = 1 rejected",
                     "seed-naive": "perturbed: seed-naive rejected on a sphere light"}[rule]

    def edit(self, t: Any, shape_kind: str, got: tuple) -> tuple:
        from reference_tracer.fields import SceneError

        strategy, n = got[0], got[1]
        if self.rule == "samples" and strategy != "grid" and n == 1:
            raise SceneError(f"{t.name('samples')} must be >= 2 (got 1)")
        if self.rule == "seed-naive" and strategy == "seed-naive" and shape_kind == "sphere":
            raise SceneError(f"{t.name('strategy')} 'seed-naive' is not for a sphere")
        return got


class SpotTightnessOneAsZero(_SceneEdit):
    """A POV-Ray spot of ``tightness = 1`` shaded as if its tightness were 0 (no cos α
    factor: held-out mutant 700's fast path taken at 1 instead of 0; render_oracle's
    ``oracle_pane_mirror``)."""

    name = "perturbed: a POV-Ray spot's tightness 1 read as 0"
    caught_by = frozenset({"render_oracle"})

    def edit(self, sc: dict) -> dict:
        lights = [dict(t, tightness=0.0) if t["type"] == "spot" and t.get("tightness") == 1.0
                  else t for t in sc.get("lights", [])]
        return {**sc, "lights": lights}


def ninth_round_controls() -> list[Any]:
    """The controls of the ninth round's classes: render_oracle's pane-and-mirror scene,
    the tall PNG wall and render_area_light's one-point lights (docs/render-checks.md)."""
    return [OpenShapeEntersMedia(), ThresholdWeightDropped(), PngRowBlocksFromWidth(),
            SampledLightEndRejected("samples"), SampledLightEndRejected("seed-naive"),
            SpotTightnessOneAsZero()]


class CullingFastPathMixed(Perturbed):
    """The shadow culling's no-ray fast path taken for a record where some, not all,
    samples need no shadow ray: the others lose their shadows (held-out mutant 241;
    render_area_light's pane scene)."""

    name = "perturbed: the no-shadow-ray fast path taken for a mixed record"
    caught_by = frozenset({"render_area_light"})

    def perturbation(self):
        from reference_tracer import shadows
        from reference_tracer.vec import cols

        original = shadows.Visibility._traced

        def traced(vis, ill, act, ma):
            needed = None if vis.needed is None else vis.needed[ma]
            if needed is not None and not needed.all() and ill.one_ray_each:
                return None if vis.fixed is None else cols(vis.fixed, ma)
            return original(vis, ill, act, ma)

        return patch.object(shadows.Visibility, "_traced", traced)


class OneTracedRayColourDropped(Perturbed):
    """A record's traced transmittances scattered among its untraced ones without widening
    them to three rows when exactly one ray was traced: a coloured filter on that one ray
    cannot be stored (held-out mutant 296; render_area_light's 2 × 1 pane scene)."""

    name = "perturbed: one traced shadow ray's colour rows not widened"
    caught_by = frozenset({"render_area_light"})

    def perturbation(self):
        from reference_tracer import shadows
        from reference_tracer.vec import rgb, set_cols

        def scatter(tr, sub, t):
            if tr.shape[0] < t.shape[1]:  # the row count compared with the ray count
                tr = rgb(tr)
            set_cols(tr, sub, t)
            return tr

        return patch.object(shadows, "_scatter", scatter)


class InnerSideAsOuter(Perturbed):
    """Shadow culling told that every hit's shadow rays leave along the outward normal,
    hits on a solid's inner side too: a solid seen from inside no longer shadows its own
    points (held-out mutant 216; render_area_light's inside-the-ball scene)."""

    name = "perturbed: culling reads a hit's inner side as its outer"
    caught_by = frozenset({"render_area_light"})

    def perturbation(self):
        from reference_tracer.world import World

        original = World.occluder_masks

        def masks(world, p, centre, radius, own, side):
            # only the sides of lights whose shadow rays follow their shading (the caller,
            # Visibility.__init__, reads them off the hits' front flags)
            if sys._getframe(1).f_locals.get("follow"):
                side = np.abs(side)
            return original(world, p, centre, radius, own=own, side=side)

        return patch.object(World, "occluder_masks", masks)


class RemoveShiftsFromBelow(Perturbed):
    """The media stack's removal moves each row above the solid left from the row below it
    instead of above (held-out mutant 362): leaving the middle of three solids keeps a
    second copy of the outer one (render_media_overlap's overlap-in-C scene)."""

    name = "perturbed: media removal shifts rows from below"
    caught_by = frozenset({"render_media_overlap"})

    def perturbation(self):
        from reference_tracer import media
        from reference_tracer.vec import cols, set_cols

        def remove(stack, depth, objs, mask):
            idx = np.flatnonzero(mask)
            sub = cols(stack, idx)
            rows = stack.shape[0]
            present = (sub == objs[idx]) & (np.arange(rows)[:, None] < depth[idx])
            found = present.any(axis=0)
            pos = np.where(found, rows - 1 - np.argmax(present[::-1], axis=0), rows)
            shifted = sub.copy()
            for k in range(rows - 1):
                move = k >= pos
                shifted[k, move] = sub[k - 1, move]
            shifted[rows - 1, found] = -1
            set_cols(stack, idx, shifted)
            depth[idx] = depth[idx] - found
            return stack, depth

        return patch.object(media, "remove", remove)


class SamplingDefaultMoved(_CommonEdit):
    """A sampled light that leaves ``samples`` (``field="samples"``: 17, not 16; held-out
    mutant 520) or ``seed`` (``field="seed"``: 1, not 0; mutant 522) out read with another
    default (render_light_defaults' twin scenes)."""

    caught_by = frozenset({"render_light_defaults"})

    def __init__(self, field: str = "samples") -> None:
        super().__init__()
        self.field = field
        self.name = {"samples": "perturbed: a sampled light's samples default 17",
                     "seed": "perturbed: a sampled light's seed default 1"}[field]

    def edit(self, t: Any, shape_kind: str, got: tuple) -> tuple:
        strategy, n, rng, kw = got
        if self.field == "samples" and strategy != "grid" and not t.has("samples"):
            n = 17
        if self.field == "seed" and not t.has("seed"):
            rng = np.random.default_rng(1)
        return strategy, n, rng, kw


class ConstantAttenuationInverted(Perturbed):
    """A light attenuated by a constant term only (``[c, 0, 0]``) scaled by c instead of
    1/c (held-out mutant 618; render_area_light's pane light, c = 2)."""

    name = "perturbed: attenuation [c, 0, 0] read as c, not 1/c"
    caught_by = frozenset({"render_area_light"})

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.lights import area, point, spot

        original = area.attenuation

        def attenuation(coeffs, d):
            c, lin, q = coeffs
            if lin == 0.0 and q == 0.0:
                return np.full_like(d, 1.0 * c)
            return original(coeffs, d)

        with contextlib.ExitStack() as stack:
            for module in (area, point, spot):
                stack.enter_context(patch.object(module, "attenuation", attenuation))
            yield


class GridTargetsReadAsOneRay(Perturbed):
    """``one_ray_each`` true for any list of targets or any one-record target set, POV-Ray's
    lazily built grid targets included (held-out mutant 637: ``and`` read as ``or``): a
    grid of more than one record's points, where no sample needs a ray, is indexed as a
    list (render_area_light's inside-the-ball scene)."""

    name = "perturbed: one_ray_each's tests joined by or"
    caught_by = frozenset({"render_area_light"})

    def perturbation(self):
        from reference_tracer.lights import base

        def one_ray_each(ill):
            s = ill.shadows
            return (isinstance(s, list | tuple) or len(s) == 1 or s[0].rays_per_sample == 1
                    or np.isscalar(s[0].weight) or s[0].weight == 1.0)

        return patch.object(base.Illumination, "one_ray_each", property(one_ray_each))


class HighlightNeedsEveryChannel(Perturbed):
    """A hit's highlight computed only where every channel of its specular colour S_s is
    > 0 (held-out mutant 111: ``any`` read as ``all`` when the highlighted hits are
    gathered): a metallic highlight of a colour with a zero channel is lost
    (render_highlight_colour's p = 0 scene)."""

    name = "perturbed: a highlight only where every channel of S_s is > 0"
    caught_by = frozenset({"render_highlight_colour"})

    def perturbation(self):
        from reference_tracer.hits import Hits
        from reference_tracer.vec import cols

        def specular(hits):
            s_s = cols(hits.table.ks_color, hits.obj)
            return s_s * np.all(s_s > 0.0, axis=0)

        return patch.object(Hits, "specular", property(specular))


def eleventh_round_controls() -> list[Any]:
    """The controls of the census classes closed in the eleventh round
    (docs/render-checks.md): render_area_light's pane, two-pixel and inside-the-ball
    scenes, render_media_overlap's overlap-in-C scene, render_light_defaults' twins and
    render_highlight_colour's metallic case."""
    return [CullingFastPathMixed(), OneTracedRayColourDropped(), InnerSideAsOuter(),
            RemoveShiftsFromBelow(), SamplingDefaultMoved("samples"),
            SamplingDefaultMoved("seed"), ConstantAttenuationInverted(),
            GridTargetsReadAsOneRay(), HighlightNeedsEveryChannel()]


# --- the caustic term in the render group (thirteenth round, docs/render-checks.md) ----------

class CausticScaled(Perturbed):
    """The photon caustic ``kd·P·E`` multiplied by ``factor`` where the integrator adds it
    (−1: subtracted, mutant 80's class; 1 + δ: the sensitivity sweep)."""

    caught_by = frozenset({"render_mirror_weight"})

    def __init__(self, factor: float = -1.0) -> None:
        super().__init__()
        self.factor = factor
        self.name = f"perturbed: caustic term × {factor:g}"

    def perturbation(self):
        from reference_tracer.photons import caustics

        orig, factor = caustics.caustic, self.factor

        def scaled(pm, hits, dtype):
            return (orig(pm, hits, dtype) * factor).astype(dtype)

        return replaced(orig, scaled)


class CausticWeightedTwice(Perturbed):
    """The photon caustic multiplied by the ray's weight twice (kr² of a partial mirror's
    reflected ray): every camera ray, of weight 1, renders it right."""

    caught_by = frozenset({"render_mirror_weight"})
    name = "perturbed: caustic term × the ray's weight twice"

    def perturbation(self):
        from reference_tracer.photons import caustics

        orig = caustics.caustic
        weight: list[np.ndarray] = []  # the weights of the generation being shaded

        def twice(pm, hits, dtype):
            return orig(pm, hits, dtype) * weight[-1][:, hits.ray]

        def patch(base):
            class Wrong(base):
                def step(self, g, acc, first_pixel, stats):
                    weight.append(g.weight)
                    try:
                        return super().step(g, acc, first_pixel, stats)
                    finally:
                        weight.pop()
            return Wrong

        stack = contextlib.ExitStack()
        stack.enter_context(replaced(orig, twice))
        stack.enter_context(_integrator_subclass(patch))
        return stack


def thirteenth_round_controls() -> list[Any]:
    """The controls of render_mirror_weight's caustic case (docs/render-checks.md, thirteenth
    round): the caustic term subtracted, and weighted twice."""
    return [CausticScaled(-1.0), CausticWeightedTwice()]


class _ReaderPatched(Perturbed):
    """The reference whose scene reader has one validation rule changed (the controls of
    ``render_refuses_forbidden_scenes``): every scene the other render checks write is
    legal either way, so only that check sees the change."""

    caught_by = frozenset({"render_refuses_forbidden_scenes"})


class AttenuationRangeSkipped(_ReaderPatched):
    """``read_attenuation`` without its range rule (function-level mutants 931, 934; render
    605): a coefficient outside [1e-12, 1e12] is accepted; negative and all-zero ones are
    still refused."""

    name = "perturbed: attenuation coefficients outside [1e-12, 1e12] accepted"

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.lights import attenuation

        from ..controls import _source_patched

        read = _source_patched(attenuation.read_attenuation, "if np.any(bad):", "if False:",
                               "AttenuationRangeSkipped")
        with replaced(attenuation.read_attenuation, read):
            yield


class _TorusRuleEdited(_ReaderPatched):
    """``Torus.__init__`` with its ``minor < major`` test replaced by :attr:`test`."""

    test = ""

    @contextlib.contextmanager
    def perturbation(self):
        from reference_tracer.shapes import torus

        from ..controls import _source_patched

        init = _source_patched(torus.Torus.__init__, "if not self.minor < self.major:",
                               f"if not {self.test}:", type(self).__name__)
        with patch.object(torus.Torus, "__init__", init):
            yield


class HornTorusAccepted(_TorusRuleEdited):
    """``Torus.__init__`` refusing ``minor_radius > major_radius`` only (function-level
    mutant 1645, ``<`` → ``<=``): the horn torus, minor = major, is accepted."""

    name = "perturbed: the horn torus (minor = major) accepted"
    test = "self.minor <= self.major"


class TorusNeighbourRefused(_TorusRuleEdited):
    """``Torus.__init__`` refusing ``minor_radius`` one float below ``major_radius`` too
    (``minor < nextafter(major, 0)`` required): a legal torus refused. (Refusing attenuation
    1e12 instead would also fail ``render_oracle``, whose bounds case writes 1e12.)"""

    name = "perturbed: a torus with minor one float below major refused"
    test = "self.minor < np.nextafter(self.major, 0.0)"


def forbidden_scene_controls() -> list[Perturbed]:
    """The controls of ``render_refuses_forbidden_scenes``, one per failure class: an
    out-of-range attenuation accepted, the horn torus accepted, a legal neighbour refused."""
    return [AttenuationRangeSkipped(), HornTorusAccepted(), TorusNeighbourRefused()]
