"""The caustic checks: the oracle's figures, the reference passes, each caustic control fails
exactly its checks."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import controls, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference_perturbed import GatherAreaNotDivided
from optics_checks.checks import _ball_lens as lens
from optics_checks.checks import render_caustics as rc
from optics_checks.context import RunContext
from optics_checks.registry import select
from reference_tracer.photons import caustics
from reference_tracer.photons.storage import PhotonMap

CAUSTIC_CHECKS = {"render_caustic_encircled_flux", "render_caustic_ball_focus",
                  "render_caustic_nephroid"}


@pytest.mark.parametrize(("rho", "figure"), [(0.01, 0.0958), *(  # one radius quick
    pytest.param(*c, marks=pytest.mark.slow) for c in [(0.1, 0.3731), (0.3, 0.6074)])])
def test_encircled_flux_figures_two_ways(rho, figure):
    """The midpoint rule in h² and mpmath's bisection + quadrature agree, and round to the
    issue's figures."""
    fast = lens.encircled_fraction(rho, 1.5, 1.5)
    exact = lens.encircled_fraction_mp(rho, 1.5, 1.5)
    assert abs(fast - exact) < 2e-5
    assert round(exact, 4) == figure


def test_oracle_focus_transmittance_and_aberration():
    assert lens.paraxial_focus(1.5) == 1.5
    assert round(lens.direct_transmittance(1.5), 4) == 0.8355
    # axis crossings of the exact path (spherical aberration), as the round-2 anchors tabulate them
    h = np.array([0.3, 0.5, 0.7, 0.9])
    i, r = np.arcsin(h), np.arcsin(h / 1.5)
    x, _ = lens.landing(h, 1.5, 1.4619784)  # z where the h = 0.3 ray crosses the axis
    assert abs(x[0]) < 1e-6
    assert np.all(np.diff(2 * (i - r)) > 0)


def test_nephroid_cusp_and_branch():
    x, y = lens.nephroid(np.array([0.0, np.pi / 4]))
    np.testing.assert_allclose([x[0], y[0]], [0.5, 0.0], atol=1e-15)
    assert abs(rc.nephroid_x(np.array([0.0]))[0] - 0.5) < 1e-12


def test_caustics_run_only_when_named(reference_results):
    assert not CAUSTIC_CHECKS & set(reference_results)


@pytest.fixture(scope="module")
def plain_renders():
    """The reference tracer's caustic renders of this module, by scene file text and size.

    The scene-editing controls render most scenes unedited (the cup control leaves the ball
    lens alone, the ior control the cup): with the plain tracer, the same scene text gives
    the same image bit for bit (tests/reference_tracer/test_render.py), so such a scene is
    rendered once for the reference and the controls (about 100 s each on the loaded
    machine). Only plain ``ReferenceAdapter.render`` calls are shared; a control that
    perturbs the tracer itself (:class:`GatherAreaNotDivided`) renders everything anew,
    but from the same photon maps: it perturbs the gather (``estimate.irradiance``), and a
    scene's map, traced before any gather, is the same for a seed. Maps are shared by
    :func:`_map_key`, so scenes that differ only in camera, image size and gather radius
    (the three encircled-flux scenes, the reference's or a control's edited ones) trace
    one map.
    """
    return {}


def _map_key(render_key) -> tuple[str, str]:
    """What a scene's photon map is traced from: the scene file without its camera, its
    image size and its gather settings (``photons.radius`` and ``photons.gather`` only
    choose the gather and the tree, docs/caustics.md §4), and the precision. Scenes with
    the same key have the same map bit for bit
    (tests/reference_tracer/photons/test_photons.py::test_map_is_the_same_whatever_the_camera_size_and_gather),
    so the three encircled-flux scenes, which differ only there, trace one map."""
    text, _, _, dtype = render_key
    sc = tomllib.loads(text.decode())
    sc.pop("camera", None)
    for table, keys in (("image", ("width", "height")), ("photons", ("radius", "gather"))):
        for k in keys:
            sc.get(table, {}).pop(k, None)
    return json.dumps(sc, sort_keys=True), dtype


@contextlib.contextmanager
def _sharing(cache, images=True, maps=False):
    real, real_map = ReferenceAdapter.render, caustics.photon_map
    current = []  # the key of the scene being rendered

    def render(self, scene_path, width, height):
        key = (Path(scene_path).read_bytes(), width, height, np.dtype(self.dtype).name)
        if images and key in cache:
            return cache[key]
        current.append(key)
        try:
            img = real(self, scene_path, width, height)
        finally:
            current.pop()
        if images:
            img.setflags(write=False)
            cache[key] = img
        return img

    def photon_map(world, scene):
        if not (maps and current):
            return real_map(world, scene)
        key = ("photon map", *_map_key(current[-1]))
        if key not in cache:
            cache[key] = real_map(world, scene)
        pm = cache[key]
        if pm.settings == scene.photons:
            return pm
        # the same photons, under this scene's gather settings (and so its kind of tree)
        assert dataclasses.replace(pm.settings, radius=scene.photons.radius,
                                   gather=scene.photons.gather) == scene.photons
        return PhotonMap(pm.position, pm.direction, pm.power, pm.bounces, emitted=pm.emitted,
                         settings=scene.photons)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ReferenceAdapter, "render", render)
        mp.setattr(caustics, "photon_map", photon_map)
        yield


@pytest.mark.slow  # photon-mapping renders
def test_reference_passes_the_caustic_checks(plain_renders):
    with _sharing(plain_renders, maps=True):
        results = run_checks(ReferenceAdapter(), ["caustics"])
    assert {r.name for r in results} == CAUSTIC_CHECKS
    for r in results:
        assert r.status == "passed", r.message


@pytest.mark.slow  # photon-mapping renders: 500 k photons per scene
@pytest.mark.parametrize("control", [*controls.CAUSTIC_NEGATIVE_CONTROLS, GatherAreaNotDivided],
                         ids=lambda c: c.__name__)
def test_caustic_control_fails_exactly_its_checks(control, tmp_path, plain_renders):
    edits_scenes = issubclass(control, controls._WrappedRender)  # else it perturbs the tracer
    with _sharing(plain_renders, images=edits_scenes, maps=True):
        results = run_checks(control(), ["caustics"], ctx=RunContext(artifacts=tmp_path))
    assert {r.name for r in results} == CAUSTIC_CHECKS
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by & CAUSTIC_CHECKS, {r.name: r.message for r in results}
    assert all(r.status == "failed" for r in results if r.name in failed)
    assert list(tmp_path.glob("*-diagnostic.png"))


@pytest.mark.slow  # the whole render group, about 9 CPU-s a control
@pytest.mark.parametrize("control", [*controls.CAUSTIC_NEGATIVE_CONTROLS, GatherAreaNotDivided],
                         ids=lambda c: c.__name__)
def test_caustic_control_fails_exactly_its_checks_over_the_render_group(control, verdict_memo):
    """A caustic control edits only the caustic: over the ``render`` group it fails the
    checks of its ``caught_by`` there, so the media, prism and oracle scenes render as
    written. The scene editors fail none (render_mirror_weight's index-matched photon ball
    has no index to get wrong); the undivided gather fails render_mirror_weight, whose
    caustic case judges the photon irradiance itself."""
    failed, results = failed_over_render_group(control(), verdict_memo)
    render_names = {c.name for c in select(["render"])}
    assert {r.name for r in results} == render_names
    assert failed == control.caught_by & render_names, {
        r.name: r.message for r in results if not r.ok}
    assert {"render_mirror_weight", "render_plane_medium"} <= render_names
