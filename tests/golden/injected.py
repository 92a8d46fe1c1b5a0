"""Plausible bugs injected into the tracer (with pytest's monkeypatch), for the goldens.

Each injector takes a ``monkeypatch`` and swaps one piece of physics; :data:`BUGS` maps
a name to the injector and to the golden cases written to catch it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from reference_tracer import integrator, optics
from reference_tracer.lights import area, point, spot
from reference_tracer.world import World


def transparent_casts_no_shadow(mp) -> None:
    """Shadow rays pass through every transparent object unfiltered."""
    original = World.transmittance

    def transmittance(self, o, d, t_max, filter_mode, maybe=None):
        saved, self.transparent = self.transparent, []
        try:
            return original(self, o, d, t_max, filter_mode, maybe)
        finally:
            self.transparent = saved

    mp.setattr(World, "transmittance", transmittance)


def attenuation_ignored(mp) -> None:
    """Point, spot and area lights forget ``1/(C_const + C_lin d + C_quad d²)``."""
    for module in (point, spot, area):
        mp.setattr(module, "attenuation", lambda coeffs, d: np.ones_like(d))


def spot_linear_in_angle(mp) -> None:
    """The chapter's spot profile, linear in cos, replaced by one linear in the angle."""
    def profile(cos_a, theta_deg, c_max, c_min):
        half = math.radians(theta_deg) / 2.0
        t = np.arccos(np.clip(cos_a, -1.0, 1.0)) / half
        return np.where(t <= 1.0, (1.0 - t) * c_max + t * c_min, 0.0)

    mp.setattr(spot, "chapter_profile", profile)


def spot_smoothstep(mp) -> None:
    """The chapter's linear spot profile replaced by POV-Ray's smoothstep in cos."""
    def profile(cos_a, theta_deg, c_max, c_min):
        return c_min + (c_max - c_min) * spot.povray_profile(cos_a, 0.0, theta_deg / 2.0, 0.0)

    mp.setattr(spot, "chapter_profile", profile)


def one_bounce_too_many(mp) -> None:
    """The integrator recurses one level past ``max_depth``."""
    original = integrator.Integrator.__init__

    def init(self, scene, *args, **kwargs):
        original(self, scene, *args, **kwargs)
        self.image = dataclasses.replace(self.image, max_depth=self.image.max_depth + 1)

    mp.setattr(integrator.Integrator, "__init__", init)


def eta_times(factor: float):
    def inject(mp) -> None:
        mp.setattr(integrator, "refract", lambda d, n, eta: optics.refract(d, n, eta * factor))

    inject.__doc__ = f"Refraction with the relative index η × {factor}."
    return inject


#: name -> (injector, golden cases that must fail with it). Measured: no other case
#: fails with these bugs except ``spot_hard`` with ``spot-smoothstep`` (whose c_max = c_min
#: hard edge the replacement softens); the mirror cases do not see one bounce more (their
#: rays all escape before max_depth) and prism_depth2 does not see η (its refracted rays
#: end on the clear glass at the depth limit) — docs/golden.md.
BUGS = {
    "transparent-no-shadow": (transparent_casts_no_shadow,
                              {"reference", "shadow_one", "shadow_two", "filter_object"}),
    "attenuation-ignored": (attenuation_ignored, {"attenuation", "attenuation_general"}),
    "spot-linear-in-angle": (spot_linear_in_angle, {"spot_linear"}),
    "spot-smoothstep": (spot_smoothstep, {"spot_linear", "spot_hard"}),
    "one-bounce-too-many": (one_bounce_too_many,
                            {"reference", "prism_depth2", "prism_depth3", "prism_depth5"}),
    "eta-x1.003": (eta_times(1.003),
                   {"reference", "prism_depth3", "prism_depth5", "prism_depth10"}),
}


def matrix(bugs: dict | None = None, log=print) -> dict[str, list[str]]:
    """Check every golden case (tracer only) under each bug: name -> failing cases."""
    import pytest

    from reference_tracer.povray import golden

    cases = golden.read_manifest().cases
    out = {}
    for name, (inject, _) in (bugs or BUGS).items():
        mp = pytest.MonkeyPatch()
        try:
            inject(mp)
            out[name] = [c.name for c in cases if not golden.check_case(c, povray=False).passed]
        finally:
            mp.undo()
        log(f"| {name} | {', '.join(out[name]) or '(none)'} |")
    return out


if __name__ == "__main__":  # python -m tests.golden.injected: the table of docs/golden.md
    print("| injected bug | golden cases that fail |\n|---|---|")
    matrix()
    matrix({f"eta-x{f}": (eta_times(f), set()) for f in (1.001, 1.0001, 1.00001, 1.000001)})
