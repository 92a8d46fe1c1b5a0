"""Spotlight: a point light restricted to a cone, with the chapter's or POV-Ray's profile.

Chapter profile (docs/chapter-formulas.md §8): inside the cone ``ô·d̂ ≥ cos(θ/2)``,
``C = (1 − t)·C_max + t·C_min`` with ``t = (1 − ô·d̂)/(1 − cos(θ/2))``; 0 outside.
θ is the **full** opening angle.

POV-Ray profile (docs/povray-semantics.md §4): ``a = cos^tightness`` times
``smoothstep(cos falloff, cos radius, cos)`` below the hotspot; ``radius`` and
``falloff`` are angles measured from the axis (half-angles), as in POV-Ray's SDL.
"""

from __future__ import annotations

import math

import numpy as np

from ..fields import SceneError, Table
from ..limits import MAX_EXPONENT, MIN_SPOT_ANGLE_DEG
from ..vec import column, dot, normalize
from .attenuation import attenuation, read_attenuation
from .base import Illumination, Light, single
from .point import toward


def chapter_profile(cos_a: np.ndarray, theta_deg: float, c_max: float, c_min: float) -> np.ndarray:
    """``C(ô·d̂)`` of docs/chapter-formulas.md §8; zero outside the cone of full angle θ."""
    cos_half = math.cos(math.radians(theta_deg) / 2.0)
    t = (1.0 - cos_a) / (1.0 - cos_half)
    return np.where(cos_a >= cos_half, (1.0 - t) * c_max + t * c_min, 0.0)


def povray_profile(cos_a: np.ndarray, radius_deg: float, falloff_deg: float,
                   tightness: float) -> np.ndarray:
    """POV-Ray 3.7's spotlight factor (``Attenuate_Light``, docs/povray-semantics.md §4)."""
    pos = cos_a > 0.0
    c = np.where(pos, cos_a, 0.0)
    a = np.power(c, tightness) if tightness != 0.0 else np.ones_like(c)
    cos_r = math.cos(math.radians(radius_deg))
    cos_f = math.cos(math.radians(falloff_deg))
    if cos_r > 0.0:
        below = c < cos_r
        if cos_r > cos_f:
            s = np.clip((c - cos_f) / (cos_r - cos_f), 0.0, 1.0)
            smooth = (3.0 - 2.0 * s) * s * s
        else:  # radius == falloff: a hard edge
            smooth = np.zeros_like(c)
        a = np.where(below, a * np.where(c < cos_f, 0.0, smooth), a)
    return np.where(pos, a, 0.0)


class SpotLight(Light):
    """A spotlight at ``position`` pointing along ``direction``."""

    kind = "spot"

    def __init__(self, position, direction, color, *, profile="chapter", angle=60.0,
                 c_max=1.0, c_min=0.0, radius=30.0, falloff=45.0, tightness=0.0,
                 attenuation_coeffs=(1.0, 0.0, 0.0), shadows=True):
        self.position = column(position)
        self.axis = normalize(column(direction))
        self.color = np.asarray(color, dtype=np.float64)
        self.profile = profile
        self.angle, self.c_max, self.c_min = float(angle), float(c_max), float(c_min)
        self.radius, self.falloff, self.tightness = float(radius), float(falloff), float(tightness)
        self.attenuation = tuple(float(c) for c in attenuation_coeffs)
        self.casts_shadows = shadows

    @classmethod
    def from_table(cls, t: Table) -> SpotLight:
        profile = t.string("profile", "chapter", ("chapter", "povray"))
        kw: dict = {}
        if profile == "chapter":
            kw["angle"] = t.number("angle", min=MIN_SPOT_ANGLE_DEG, max=180.0)
            kw["c_max"] = t.number("c_max", 1.0, min=0.0, max=1.0)
            kw["c_min"] = t.number("c_min", 0.0, min=0.0, max=1.0)
        else:
            kw["radius"] = t.number("radius", 30.0, min=0.0, max=90.0)
            kw["falloff"] = t.number("falloff", 45.0, min=0.0, max=90.0)
            kw["tightness"] = t.number("tightness", 0.0, min=0.0, max=MAX_EXPONENT)
            if kw["falloff"] < kw["radius"]:
                raise SceneError(f"{t.name('falloff')} must be >= radius "
                                 f"(got {kw['falloff']:g} < {kw['radius']:g})")
        return cls(t.vector("position"), t.vector("direction", nonzero=True),
                   t.color("color", [1.0, 1.0, 1.0]), profile=profile,
                   attenuation_coeffs=read_attenuation(t), shadows=t.boolean("shadows", True), **kw)

    def profile_factor(self, cos_a: np.ndarray) -> np.ndarray:
        """The cone profile for ``cos α = ô·d̂`` (d̂ from the light toward the point)."""
        if self.profile == "chapter":
            return chapter_profile(cos_a, self.angle, self.c_max, self.c_min)
        return povray_profile(cos_a, self.radius, self.falloff, self.tightness)

    def povray(self, sdl, where, shadowless, look):
        pos = self.position.reshape(3)
        scale, fade = sdl.fade_at(self.attenuation, where, pos, look)
        col = self.color * scale
        at = sdl.vec(pos + self.axis.reshape(3))
        head = f"light_source {{ {sdl.vec(pos)} color rgb"
        if self.profile == "povray":
            # docs/povray-semantics.md §4: cos^tightness × smoothstep(cos falloff, cos radius,
            # cos)
            return [f"{head} {sdl.vec(col)} spotlight point_at {at} radius "
                    f"{sdl.num(self.radius)} falloff {sdl.num(self.falloff)} tightness "
                    f"{sdl.num(self.tightness)}{fade}{shadowless} }}"]
        half = self.angle / 2.0
        # docs/povray-semantics.md §8: radius = falloff gives a hard edge; tightness 0 a flat
        # profile
        hard = (f"spotlight point_at {at} radius {sdl.num(half)} falloff {sdl.num(half)} "
                f"tightness 0{fade}{shadowless} }}")
        if self.c_max == self.c_min:
            return [f"{head} {sdl.vec(col * self.c_max)} {hard}"]
        sdl.inexact(f"{where}: linear spotlight profile (profile = \"chapter\", "
                    f"c_max {self.c_max:g} != c_min {self.c_min:g})",
                    f"POV-Ray's cubic smoothstep in cos (radius 0, falloff {half:g}) from "
                    f"c_max to c_min, plus a hard-edged c_min spot")
        out = [f"{head} {sdl.vec(col * (self.c_max - self.c_min))} spotlight point_at {at} "
               f"radius 0 falloff {sdl.num(half)} tightness 0{fade}{shadowless} }}"]
        if self.c_min > 0:
            out.append(f"{head} {sdl.vec(col * self.c_min)} {hard}")
        return out

    def bounds(self) -> tuple[np.ndarray, float]:
        return self.position, 0.0

    def illuminate(self, p: np.ndarray) -> list[Illumination]:
        wi, d = toward(p, self.position)
        cos_a = -dot(self.axis, wi)
        factor = self.profile_factor(cos_a) * attenuation(self.attenuation, d)
        return [single(wi, factor, d if self.casts_shadows else None)]
