"""The caustic scenes for Mitsuba's particle tracer: what translates, what is refused."""

from __future__ import annotations

import copy

import pytest
import tomli_w
from hostile import strategies as hs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from optics_checks.checks import render_caustics as rc
from safe_io.read import parse_toml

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


def _caustic_scenes():
    return [rc.ball_scene(1.5, 0.3, 8, 1e-3, 100), rc.cup_scene()]


@st.composite
def _hostile_caustic_scene(draw) -> dict:
    """A caustic scene with one to three of the hostile fuzzer's edits, read back from TOML;
    one that lost its ``[photons]`` table gets it back (the adapter sends only scenes with
    one to the particle tracer)."""
    data = copy.deepcopy(draw(st.sampled_from(_caustic_scenes())))
    photons = copy.deepcopy(data["photons"])
    for _ in range(draw(st.integers(1, 3))):
        draw(hs.mutation(data))
    data.setdefault("photons", photons)
    try:
        return parse_toml(tomli_w.dumps(data), "scene")
    except (TypeError, ValueError):  # not representable in TOML
        return _caustic_scenes()[0]


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
@given(_hostile_caustic_scene())
def test_a_hostile_caustic_scene_is_translated_skipped_if_legal_or_refused_as_the_loader(scene):
    """``caustic_scene_dict`` on the fuzzer's edits: a translation or a skip only for a scene
    the loader accepts, else the loader's one-line ``ValueError``; never another exception."""
    from optics_checks.adapters.mitsuba_caustics import caustic_scene_dict
    from optics_checks.adapters.mitsuba_scene import Inexpressible
    from reference_tracer.scene import parse_scene

    try:
        parse_scene(scene)
        expected = None
    except ValueError as e:
        expected = str(e)
    try:
        caustic_scene_dict(scene, 4, 4, spp=1)
        got = None
    except Inexpressible:
        got = None
    except ValueError as e:
        assert type(e) is ValueError
        got = str(e)
    assert got == expected
