"""The caustic scenes for Mitsuba's particle tracer: what translates, what is refused."""

from __future__ import annotations

import pytest

from optics_checks.checks import render_caustics as rc

mi = pytest.importorskip("mitsuba")


@pytest.fixture(autouse=True)
def _variant():
    if mi.variant() is None:  # scoped_set_variant restores the previous one: it needs one
        mi.set_variant("scalar_rgb")
    with mi.scoped_set_variant("scalar_rgb"):
        yield


def test_ball_scene_is_a_dielectric_and_a_lambertian_screen_under_the_particle_tracer():
    from optics_checks.adapters.mitsuba_caustics import caustic_scene_dict

    d = caustic_scene_dict(rc.ball_scene(1.5, 0.3, 8, 1e-3, 100), 8, 8, spp=4)
    assert d["integrator"]["type"] == "ptracer"
    assert d["object0_0"]["bsdf"] == {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}
    assert d["object1_0"]["bsdf"]["type"] == "diffuse"
    assert d["light0"]["type"] == "directional"
    mi.load_dict(d)


def test_glass_without_fresnel_is_refused():
    from optics_checks.adapters.mitsuba_caustics import caustic_scene_dict
    from optics_checks.adapters.mitsuba_scene import Inexpressible

    sc = rc.ball_scene(1.5, 0.3, 8, 1e-3, 100)
    sc["photons"]["fresnel"] = False
    with pytest.raises(Inexpressible, match="fresnel = true"):
        caustic_scene_dict(sc, 8, 8)


def test_cup_scene_translates():
    from optics_checks.adapters.mitsuba_caustics import caustic_scene_dict

    d = caustic_scene_dict(rc.cup_scene(), 8, 8, spp=4)
    assert d["object0_0"]["bsdf"]["type"] == "twosided"
    mi.load_dict(d)
