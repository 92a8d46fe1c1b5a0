"""The premises of two render mutants argued equivalent in docs/render-checks.md ("Rule
coverage"): 695 (the POV-Ray spot profile's ``cos α > 0`` → ``>=``) and 643
(``Illumination.one_ray_each`` never true)."""

from __future__ import annotations

import itertools

import numpy as np

from optics_checks import scenes
from optics_checks.checks import render_grid_tangent as gt


def test_povray_profile_is_zero_at_cos_zero_for_every_legal_cone():
    """At cos α = ±0 the profile is ±0 either way: cos(radius) and cos(falloff) are > 0
    for every legal angle (≤ 90°), so the cone test sends c = 0 to the zero branch."""
    from reference_tracer.lights.spot import povray_profile

    c = np.array([0.0, -0.0])
    for r, f, t in itertools.product([0.0, 1e-9, 30.0, 89.999999, 90.0],
                                     [0.0, 1e-9, 45.0, 89.999999, 90.0],
                                     [0.0, 1e-300, 1.0, 3.0, 1e6]):
        if f >= r:
            assert np.all(povray_profile(c, r, f, t) == 0.0), (r, f, t)
    assert np.cos(np.radians(90.0)) > 0.0


def test_one_ray_each_shortcut_changes_no_bit(tmp_path, monkeypatch):
    """The scene that reaches the no-shadow-ray shortcut renders bit-identically without
    it (the general path gives visibility 1, or the same filters, for every sample)."""
    from reference_tracer import load_scene, render
    from reference_tracer.lights import base

    path = scenes.write_scene(tmp_path / "t.toml", gt.scene())
    with_shortcut = render(load_scene(path))[0]
    monkeypatch.setattr(base.Illumination, "one_ray_each", property(lambda self: False))
    without = render(load_scene(path))[0]
    assert with_shortcut.tobytes() == without.tobytes()
