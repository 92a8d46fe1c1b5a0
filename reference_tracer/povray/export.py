"""Scene → POV-Ray 3.7 SDL, following the exact-match mapping of the semantics document.

Every rule used here is from ``docs/povray-semantics.md`` (cited by section in the
comments). :func:`export_scene` writes SDL that POV-Ray renders to the tracer's image
(to 16-bit rounding) when the scene lies in the exact subset (§8). A feature outside
it is refused with :class:`ExportError` naming the feature and where it is, unless
``approximate=True``: then the closest POV-Ray construct is written and a note in
:attr:`Export.notes` says what was approximated and how.

Exact mappings (§8):

* camera: right-handed z-up, ``right <-W/H,0,0>``, ``sky = up``, ``angle = fov`` (§1);
* ``ambient_light`` = the scene's ambient colour, ``ambient ka``, ``diffuse kd``,
  ``specular ks roughness 1/n`` (§3); for a transparent material ``rgbf <color, kt>`` and
  ``ka/(1−kt)``, ``kd/(1−kt)`` since POV-Ray weights them by ``att = 1 − f`` (§3);
* attenuation ``1/(c + l·d + q·d²)`` with ``l·q = 0``, ``c > 0`` as ``fade`` (§4, §8);
* directional light as ``parallel`` (§4); POV-Ray's spotlight profile as ``spotlight``;
  a chapter spotlight only when hard-edged (``c_max = c_min``);
* multi-point lights as N point lights of colour/N, the ``grid`` strategy as
  ``area_light`` (§4);
* filters once per surface crossing (§5), mirrors ``reflection kr``, glass
  ``interior { ior }`` (§6), ``max_trace_level = max_depth``, ``adc_bailout 0`` (§6).

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..scene import Material, Scene
from ..shapes import SHAPES

#: Stand-in for C_const = 0 (pure inverse square): ``c = 1e-6`` matched at 16 bit in
#: the test of docs/povray-semantics.md §8, but it is not exact in principle.
TINY_CONSTANT = 1.0e-6


class ExportError(ValueError):
    """The scene has features POV-Ray cannot express exactly (and approximation is off)."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("cannot export exactly to POV-Ray: " + "; ".join(problems)
                         + " (use --approximate to export the closest POV-Ray scene)")


@dataclass
class Export:
    """The SDL text, the approximations made (empty when exact) and the render settings."""

    sdl: str
    notes: list[str] = field(default_factory=list)
    width: int = 0
    height: int = 0

    @property
    def exact(self) -> bool:
        return not self.notes


def f(x: float) -> str:
    """A float written so that POV-Ray parses back the same double."""
    x = float(x)
    if x == 0.0:
        return "0"
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return repr(x)


def vec(v) -> str:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    return f"<{f(a[0])}, {f(a[1])}, {f(a[2])}>"


class SdlWriter:
    """Writes one scene's SDL; shapes and lights map themselves through it.

    A shape's ``povray(params, sdl)`` and a light's ``povray(sdl, ...)`` use
    :meth:`num`, :meth:`vec` and :meth:`perpendicular` to format, :meth:`fade_at` for
    distance attenuation, :meth:`inexact` for a feature POV-Ray cannot express exactly
    and :meth:`unsupported` for one it cannot express at all.
    """

    def __init__(self, scene: Scene, approximate: bool):
        self.scene = scene
        self.approximate = approximate
        self.problems: list[str] = []
        self.notes: list[str] = []

    num = staticmethod(f)
    vec = staticmethod(vec)

    @staticmethod
    def perpendicular(a: np.ndarray) -> np.ndarray:
        """A vector perpendicular to ``a`` (exact for axis-aligned ``a``), of length
        ``max(|a|, 1)``."""
        a = np.asarray(a, dtype=np.float64)
        k = int(np.argmin(np.abs(a)))
        e = np.zeros(3)
        e[k] = 1.0
        v = np.cross(a, e)
        if np.linalg.norm(a) == 0:
            return np.array([1.0, 0.0, 0.0])
        return v / np.linalg.norm(v) * max(np.linalg.norm(a), 1.0)

    def inexact(self, problem: str, how: str) -> None:
        """Record a feature that POV-Ray cannot express exactly."""
        if self.approximate:
            self.notes.append(f"{problem}: approximated by {how}")
        else:
            self.problems.append(problem)

    def unsupported(self, problem: str) -> None:
        """Record a feature that POV-Ray cannot express at all (refused in every mode)."""
        self.problems.append(problem)

    # Global -----------------------------------------------------------------
    def header(self) -> list[str]:
        s = self.scene
        im = s.image
        adc = 0.0
        if im.min_weight > 0.0 and (s.needs_reflection or s.needs_transmission):
            adc = im.min_weight
            self.inexact(
                f"image.min_weight = {im.min_weight:g} (ray cut-off)",
                f"adc_bailout {adc:g}, which compares a scalar weight and skips transmission "
                "when grey(T) <= adc_bailout (set min_weight = 0 for an exact export)")
        transparent_matched = any(o.material.kt > 0 and o.material.ior == 1.0
                                  for o in s.objects)
        if im.depth_convention == "chapter" and transparent_matched:
            # §6: POV-Ray's ior-1 transmissions do not add a trace level
            self.inexact("image.depth_convention = \"chapter\" with an index-matched "
                         "transparent object",
                         "POV-Ray's max_trace_level, where ior-1 transmissions cost no level")
        return [
            "#version 3.7;",
            # §2 linear working space; §6 trace level and bailout
            "global_settings {",
            "  assumed_gamma 1.0",
            f"  ambient_light rgb {vec(s.ambient)}",
            f"  max_trace_level {im.max_depth}",
            f"  adc_bailout {f(adc)}",
            *self.photons_block(),
            "}",
            f"background {{ rgb {vec(im.background)} }}",
        ]

    def photons_block(self) -> list[str]:
        """``photons { … }`` of ``global_settings`` for a scene with ``[photons]``
        (docs/caustics.md §9): always an approximation, POV-Ray's estimator differs."""
        ph = self.scene.photons
        if ph is None:
            return []
        # spacing from the count: N photons over the largest target's bounding disc
        r_b = max(float(self.scene.objects[t].shape.bounding_sphere().radius)
                  for t in ph.targets)
        spacing = math.sqrt(math.pi * r_b * r_b / ph.count)
        gather = ph.gather or 20
        self.inexact("[photons] (photon mapping)",
                     f"POV-Ray photons {{ spacing {spacing:.4g} gather {gather}, "
                     f"{max(gather, 100)} radius {ph.radius:g} }}: spiral shooting at the "
                     "target's bounding box, RGBE storage, an adaptive gather radius")
        return [f"  photons {{ spacing {f(spacing)} gather {gather}, {max(gather, 100)} "
                f"radius {f(ph.radius)}, 1, {f(ph.radius)}, 1 autostop 0 jitter 0.4 }}"]

    def camera(self) -> list[str]:
        c = self.scene.camera
        im = self.scene.image
        # §1: negative right + default up gives a right-handed image; angle = horizontal FOV
        return [
            "camera {",
            "  perspective",
            f"  location {vec(c.position)}",
            f"  right <{f(-im.width / im.height)}, 0, 0>",
            "  up <0, 1, 0>",
            f"  angle {f(c.fov)}",
            f"  sky {vec(c.up)}",
            f"  look_at {vec(c.look_at)}",
            "}",
        ]

    # Lights -------------------------------------------------------------------
    def fade(self, coeffs, where: str, d_ref: float) -> tuple[float, str]:
        """Colour scale and fade keywords for ``1/(c + l d + q d²)`` (§4 fade, §8)."""
        c, lin, q = coeffs
        if lin == 0.0 and q == 0.0:
            return 1.0 / c, ""
        if c == 0.0:
            self.inexact(f"{where}: attenuation with C_const = 0",
                         f"C_const = {TINY_CONSTANT:g} (relative error {TINY_CONSTANT:g}/"
                         "(C_lin d + C_quad d²))")
            c = TINY_CONSTANT
        if lin == 0.0:  # §8: quadratic: color/(2c), fade_distance sqrt(c/q), fade_power 2
            return 0.5 / c, f" fade_distance {f(math.sqrt(c / q))} fade_power 2"
        if q == 0.0:  # §8: linear: color/(2c), fade_distance c/l, fade_power 1
            return 0.5 / c, f" fade_distance {f(c / lin)} fade_power 1"
        # Both: match value and log-slope at d_ref (and the value at d = 0)
        g = lin * d_ref + q * d_ref * d_ref
        p = (lin * d_ref + 2.0 * q * d_ref * d_ref) / g
        fd = d_ref / (g / c) ** (1.0 / p)
        self.inexact(f"{where}: attenuation with both C_lin and C_quad",
                     f"fade_distance {fd:.6g} fade_power {p:.6g} (equal at d = 0 and in value "
                     f"and slope at d = {d_ref:.4g}, the light's distance to camera.look_at)")
        return 0.5 / c, f" fade_distance {f(fd)} fade_power {f(p)}"

    def fade_at(self, coeffs, where: str, position, look) -> tuple[float, str]:
        """:meth:`fade` for a light at ``position``, matched at its distance to ``look``."""
        d_ref = float(np.linalg.norm(np.asarray(look) - position))
        return self.fade(coeffs, where, d_ref)

    def lights(self) -> tuple[list[str], bool]:
        s = self.scene
        lines: list[str] = []
        lights = s.lights
        all_shadowless = bool(lights) and not any(li.casts_shadows for li in lights)
        any_highlight = any(o.material.ks > 0 for o in s.objects)
        # §4/§10.5: a shadowless light has no highlights; if every light is shadowless,
        # `no_shadow` on every object plus ordinary lights is exact instead.
        use_no_shadow = all_shadowless and any_highlight
        look = s.camera.look_at
        for i, light in enumerate(lights):
            where = f"lights[{i}] ({light.kind})"
            shadowless = ""
            if not light.casts_shadows and not use_no_shadow:
                if any_highlight:
                    self.inexact(f"{where}: shadowless light with highlights (ks > 0)",
                                 "a POV-Ray shadowless light, which gives no highlights")
                shadowless = " shadowless"
            out = light.povray(self, where, shadowless, look)
            if s.photons is not None:  # docs/caustics.md §9: lights shoot photons
                out = [x[: x.rindex("}")] + "photons { refraction on reflection on } }"
                       for x in out]
            lines += out
        return lines, use_no_shadow

    # Objects ------------------------------------------------------------------
    def material(self, m: Material, where: str) -> str:
        kt = m.kt
        ka, kd = m.ka, m.kd
        if kt >= 1.0 and (ka > 0 or kd > 0):
            # §3: att = 1 - f - t = 0 removes ambient and diffuse entirely
            self.inexact(f"{where}: material {m.name!r} has kt = 1 with ka or kd > 0",
                         "ambient 0 diffuse 0 (POV-Ray weights them by 1 - kt = 0)")
            ka = kd = 0.0
        elif 0.0 < kt < 1.0:
            ka, kd = ka / (1.0 - kt), kd / (1.0 - kt)  # §3: undo att = 1 - f
        if m.plasticity < 1.0 and m.ks > 0 and not np.all(m.color == 1.0):
            self.inexact(f"{where}: material {m.name!r} has plasticity {m.plasticity:g} < 1 "
                         "(tinted highlight)", "a white highlight (plasticity 1)")
        c = m.color
        pig = (f"rgbf <{f(c[0])}, {f(c[1])}, {f(c[2])}, {f(kt)}>" if kt > 0
               else f"rgb {vec(c)}")
        fin = [f"ambient {f(ka)}", f"diffuse {f(kd)}"]
        if m.ks > 0:  # §3: Blinn, exponent 1/roughness, not tinted, not times N·L
            fin.append(f"specular {f(m.ks)} roughness {f(1.0 / m.n)}")
        fresnel = self.scene.photons is not None and self.scene.photons.fresnel and kt > 0
        if m.kr > 0 and fresnel:  # docs/caustics.md §9: kr·R reflected, S·(1 − kr·R) through
            fin.append(f"reflection {{ 0, {f(m.kr)} fresnel on }} conserve_energy")
        elif m.kr > 0:  # §6: additive reflection
            fin.append(f"reflection {{ rgb {f(m.kr)} }}")
        tex = f"texture {{ pigment {{ {pig} }} finish {{ {' '.join(fin)} }} }}"
        if kt > 0 and m.ior != 1.0:
            tex += f" interior {{ ior {f(m.ior)} }}"
        return tex

    def objects(self, no_shadow: bool) -> list[str]:
        s = self.scene
        out = []
        transparent_closed = []
        for o in s.objects:
            where = f"objects[{o.index}] ({o.params.get('shape', o.shape.kind)})"
            m = o.material
            closed = bool(getattr(o.shape, "closed", True))
            if m.kt > 0 and closed:
                transparent_closed.append(where)
            if m.kt > 0 and m.ior != 1.0 and closed and not math.isclose(m.kr + m.kt, 1.0,
                                                                     rel_tol=0, abs_tol=1e-12):
                # §6: at TIR POV-Ray traces the reflected ray with weight 1, skips kr
                self.inexact(f"{where}: refraction with kr + kt = {m.kr + m.kt:g} != 1 "
                             f"(material {m.name!r}; total internal reflection weight)",
                             "POV-Ray's TIR, which weights the reflected ray 1 instead of kr + kt")
            geom = self.shape(o.params, where)
            if geom is None:
                continue
            extra = " no_shadow" if no_shadow else ""
            if s.photons is not None and o.index in s.photons.targets:
                extra += " photons { target reflection on refraction on }"
            out.append(f"{geom[0]} {self.material(m, where)}{geom[1]}{extra} }}")
        if s.filter_mode == "object" and transparent_closed:
            # §5: POV-Ray filters once per surface crossing
            self.inexact('shading.filter = "object" (filtering once per object) with '
                         f"transparent {', '.join(transparent_closed)}",
                         "filtering once per surface crossing (a convex object filters by S² "
                         "in shadows and along camera rays)")
        return out

    def shape(self, p: dict, where: str) -> tuple[str, str] | None:
        """The opening of the SDL object and its trailing transform (§7), from the
        shape class's ``povray`` mapping."""
        cls = SHAPES.get(p.get("shape"))
        extra = [] if cls is None else sorted(set(p) - set(cls.fields) - {"shape"})
        if extra:
            self.unsupported(f"{where}: parameter(s) {', '.join(extra)} have no POV-Ray export")
            return None
        sdl = None if cls is None else cls.povray(p, self)
        if sdl is None:
            self.unsupported(f"{where}: shape {p.get('shape')!r} has no POV-Ray export")
        return sdl

    def run(self) -> Export:
        # Only the file name: the SDL must not depend on where the scene was read from.
        lines = ["// Written by reference-tracer (reference_tracer.povray.export) from "
                 f"{Path(self.scene.source).name}", ""]
        lines += self.header() + [""] + self.camera() + [""]
        light_lines, no_shadow = self.lights()
        lines += light_lines + [""]
        lines += self.objects(no_shadow)
        if self.problems:
            raise ExportError(self.problems)
        if self.notes:
            head = ["// APPROXIMATE export: POV-Ray renders a different model here:"]
            head += [f"//   {n}" for n in self.notes]
            lines = lines[:1] + head + lines[1:]
        im = self.scene.image
        return Export("\n".join(lines) + "\n", list(self.notes), im.width, im.height)


def export_scene(scene: Scene, approximate: bool = False) -> Export:
    """POV-Ray 3.7 SDL for ``scene``.

    Parameters
    ----------
    scene : Scene
        A validated scene.
    approximate : bool
        Export features outside the exact subset as their closest POV-Ray construct,
        listing each in :attr:`Export.notes`, instead of refusing them.

    Returns
    -------
    Export
        The SDL text and the approximation notes.

    Raises
    ------
    ExportError
        When ``approximate`` is false and a feature cannot be expressed exactly, or
        when a shape or light has no POV-Ray counterpart at all.
    """
    return SdlWriter(scene, approximate).run()
