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

    def transmittance(self, o, d, t_max, filter_mode, maybe=None, crossed=None):
        saved, self.transparent = self.transparent, []
        try:
            return original(self, o, d, t_max, filter_mode, maybe, crossed)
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


def depth_off_by(levels: int):
    def inject(mp) -> None:
        original = integrator.Integrator.__init__

        def init(self, scene, *args, **kwargs):
            original(self, scene, *args, **kwargs)
            depth = max(1, self.image.max_depth + levels)
            self.image = dataclasses.replace(self.image, max_depth=depth)

        mp.setattr(integrator.Integrator, "__init__", init)

    inject.__doc__ = f"The integrator recurses to ``max_depth`` {levels:+d}."
    return inject


one_bounce_too_many = depth_off_by(+1)
one_bounce_too_few = depth_off_by(-1)


def eta_times(factor: float):
    def inject(mp) -> None:
        mp.setattr(integrator, "refract", lambda d, n, eta: optics.refract(d, n, eta * factor))

    inject.__doc__ = f"Refraction with the relative index η × {factor}."
    return inject


def attenuation_times(factor: float):
    def inject(mp) -> None:
        for module in (point, spot, area):
            real = module.attenuation
            mp.setattr(module, "attenuation", lambda coeffs, d, real=real: real(coeffs, d) * factor)

    inject.__doc__ = f"Attenuated lights {factor}× as bright."
    return inject


def spot_angle_times(factor: float):
    def inject(mp) -> None:
        real = spot.chapter_profile
        mp.setattr(spot, "chapter_profile",
                   lambda cos_a, theta, c_max, c_min: real(cos_a, theta * factor, c_max, c_min))

    inject.__doc__ = f"The chapter spotlight's opening angle × {factor}."
    return inject


def shadow_filter_power(power: float):
    def inject(mp) -> None:
        real = World.transmittance
        mp.setattr(World, "transmittance", lambda self, *a, **k: real(self, *a, **k) ** power)

    inject.__doc__ = f"Shadow-ray transmittance raised to the power {power}."
    return inject


#: name -> (injector, golden cases that must fail with it). Measured: no other case
#: fails with these bugs except ``spot_hard`` with ``spot-smoothstep`` (whose c_max = c_min
#: hard edge the replacement softens); the hinged mirror cases do not see one bounce more
#: (their rays all escape before max_depth: mirrors_parallel is the case for it) and
#: prism_depth2 does not see η (its refracted rays end on the clear glass at the depth
#: limit) — docs/golden.md.
BUGS = {
    "transparent-no-shadow": (transparent_casts_no_shadow,
                              {"reference", "shadow_one", "shadow_two", "filter_object"}),
    "attenuation-ignored": (attenuation_ignored, {"attenuation", "attenuation_general"}),
    "spot-linear-in-angle": (spot_linear_in_angle, {"spot_linear"}),
    "spot-smoothstep": (spot_smoothstep, {"spot_linear", "spot_hard"}),
    "one-bounce-too-many": (one_bounce_too_many,
                            {"reference", "mirrors_parallel", "prism_depth2", "prism_depth3",
                             "prism_depth5"}),
    "one-bounce-too-few": (one_bounce_too_few,
                           {"reference", "mirrors_parallel", "prism_depth3", "prism_depth5"}),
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


#: Perturbation families swept for the smallest detected size: name -> (injector of
#: 1 + ε, the cases that see the feature).
FAMILIES = {
    "η × (1 + ε)": (eta_times, ("reference", "prism_depth3", "prism_depth5", "prism_depth10")),
    "attenuated light × (1 + ε)": (attenuation_times, ("attenuation", "attenuation_general")),
    "spot angle × (1 + ε)": (spot_angle_times, ("spot_linear",)),
    "shadow transmittance ^ (1 + ε)": (shadow_filter_power,
                                       ("shadow_one", "shadow_two", "filter_object")),
}

#: The ε of :func:`sweep`, largest first.
EPSILONS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)


def sweep(log=print) -> dict[str, tuple[float | None, float | None]]:
    """Per family, the smallest ε that fails one of its cases and the largest that does not."""
    import pytest

    from reference_tracer.povray import golden

    cases = {c.name: c for c in golden.read_manifest().cases}
    out = {}
    for name, (make, names) in FAMILIES.items():
        caught, missed = None, None
        for eps in EPSILONS:
            mp = pytest.MonkeyPatch()
            try:
                make(1.0 + eps)(mp)
                fails = [n for n in names if not golden.check_case(cases[n], povray=False).passed]
            finally:
                mp.undo()
            if fails:
                caught = eps
            else:
                missed = eps
                break
        out[name] = (caught, missed)
        log(f"| {name} | {', '.join(names)} | {caught:g} | {missed:g} |"
            if caught and missed else f"| {name} | {', '.join(names)} | {caught} | {missed} |")
    return out


if __name__ == "__main__":  # python -m tests.golden.injected: the tables of docs/golden.md
    print("| injected bug | golden cases that fail |\n|---|---|")
    matrix()
    print("\n| perturbation | cases | smallest ε detected | largest ε not detected |\n"
          "|---|---|---|---|")
    sweep()
