"""``render_refuses_forbidden_scenes``: each pair sits on its rule's boundary (the reference's
own arithmetic lands exactly there), the reference passes in both precisions, its forbidden
sides raise ValueError and its legal sides render finite, the peers' shared translation
refuses the same scenes, an adapter that skips everything is skipped, one that refuses
everything or crashes fails, and each control fails exactly this check over the render
group."""

from __future__ import annotations

import math

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import run_checks, scenes
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters import scene_gate
from optics_checks.adapters import scene_translation as st
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_refuses_forbidden as rf
from optics_checks.protocol import SkipCheck

NAME = "render_refuses_forbidden_scenes"
PAIRS = rf.pairs()


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    (r,) = run_checks(impl(), [NAME])
    assert r.status == "passed", r.message
    assert [s["scene"] for s in r.scenes] == [p.name for p in PAIRS]
    assert all(s["status"] == "passed" for s in r.scenes) and r.cases == len(PAIRS)


@pytest.mark.parametrize("pair", PAIRS, ids=lambda p: p.name)
def test_each_forbidden_side_raises_value_error_and_each_legal_side_renders(pair, tmp_path):
    ref = ReferenceAdapter()
    bad = scenes.write_scene(tmp_path / "forbidden.toml", pair.forbidden)
    with pytest.raises(ValueError):
        ref.render(str(bad), rf.W, rf.H)
    good = scenes.write_scene(tmp_path / "legal.toml", pair.legal)
    img = ref.render(str(good), rf.W, rf.H)
    assert img.shape == (rf.H, rf.W, 3) and np.all(np.isfinite(img))


@pytest.mark.parametrize("pair", PAIRS, ids=lambda p: p.name)
def test_the_peers_translation_refuses_the_forbidden_side_only(pair):
    with pytest.raises(ValueError):
        scene_gate.refuse_forbidden(pair.forbidden)
    scene_gate.refuse_forbidden(pair.legal)


@pytest.mark.parametrize("pair", PAIRS, ids=lambda p: p.name)
def test_the_files_read_back_the_exact_boundary_values(pair, tmp_path):
    for sc in (pair.forbidden, pair.legal):
        back = scenes.read_scene(scenes.write_scene(tmp_path / "s.toml", sc))
        assert back["objects"] == sc["objects"] and back["lights"] == sc["lights"]


def test_the_rectangle_and_window_land_exactly_on_their_thresholds():
    """The tracer's own arithmetic (its Rectangle, its window rule): at s = 4e-12 the
    area equals the threshold, one float up it exceeds it, and a threshold that divides by
    either axis length (render mutant 582) lies below both."""
    from reference_tracer.shapes.rectangle import Rectangle
    from reference_tracer.vec import column, cross, norm

    e1 = column(rf.EDGE1)
    for s, equal in ((rf.S_EDGE, True), (math.nextafter(rf.S_EDGE, math.inf), False)):
        e2 = column(rf._edge2(s))
        area = float(norm(cross(e1, e2))[0])
        threshold = 1e-12 * float(norm(e1)[0] * norm(e2)[0])
        assert (area == threshold) is equal and area >= threshold
        if equal:
            with pytest.raises(ValueError, match="parallel"):
                Rectangle(rf.EDGE1, rf.EDGE1, rf._edge2(s))
        else:
            Rectangle(rf.EDGE1, rf.EDGE1, rf._edge2(s))
        a1, a2 = np.asarray(rf.EDGE1), np.asarray(rf._edge2(s))
        window = np.linalg.norm(np.cross(a1, a2))
        assert bool(window <= 1e-12 * np.linalg.norm(a1) * np.linalg.norm(a2)) is equal
        for wrong in (1e-12 / np.linalg.norm(a1) * np.linalg.norm(a2),
                      1e-12 * np.linalg.norm(a1) / np.linalg.norm(a2)):
            assert window > wrong


def test_torus_and_attenuation_neighbours_are_one_float_apart():
    torus = next(p for p in PAIRS if p.name == "torus_horn")
    f, g = torus.forbidden_value, torus.legal_value
    assert f["minor_radius"] == f["major_radius"]
    assert g["minor_radius"] == math.nextafter(g["major_radius"], 0.0)
    assert rf.ABOVE_MAX == math.nextafter(1e12, math.inf)
    assert rf.BELOW_MIN == math.nextafter(1e-12, 0.0)
    assert rf.NEGATIVE == -5e-324


class _Everywhere(ReferenceAdapter):
    """The reference whose ``render`` raises ``exc`` on every scene."""

    exc: Exception = SkipCheck("no scene")

    def render(self, scene_path, width, height):
        raise self.exc


def test_an_adapter_skipping_every_scene_is_skipped():
    (r,) = run_checks(_Everywhere(), [NAME])
    assert r.status == "skipped", r.message
    assert all(p.name in r.message for p in PAIRS)


def test_an_adapter_refusing_every_scene_fails_on_the_legal_neighbours():
    impl = _Everywhere()
    impl.exc = ValueError("refused")
    (r,) = run_checks(impl, [NAME])
    assert r.status == "failed" and r.message.startswith(f"{len(PAIRS)} of {len(PAIRS)} pairs")
    assert "legal neighbour" in r.message and r.counterexample["pair"] == PAIRS[0].name
    assert r.counterexample["legal_scene"] == scenes.to_toml(PAIRS[0].legal)


def test_a_crash_is_no_refusal():
    impl = _Everywhere()
    impl.exc = TypeError("boom")
    (r,) = run_checks(impl, [NAME])
    assert r.status == "failed"
    assert "crashed with TypeError: boom, which is no ValueError refusal" in r.message


class _SkipsTori(ReferenceAdapter):
    """The reference skipping every scene with a torus."""

    def render(self, scene_path, width, height):
        if any(o["shape"] == "torus" for o in scenes.read_scene(scene_path)["objects"]):
            raise SkipCheck("no torus here")
        return super().render(scene_path, width, height)


def test_a_skipped_pair_is_named_never_passed():
    (r,) = run_checks(_SkipsTori(), [NAME])
    assert r.status == "passed" and r.cases == len(PAIRS) - 1
    assert "torus_horn skipped: no torus here" in r.message
    assert {s["scene"]: s["status"] for s in r.scenes}["torus_horn"] == "skipped"


@pytest.mark.parametrize("control", rp.forbidden_scene_controls(), ids=lambda c: c.name)
def test_control_fails_the_check(control):
    (r,) = run_checks(control, [NAME])
    assert r.status == "failed", r.message
    failed = {s["scene"] for s in r.scenes if s["status"] == "failed"}
    expected = {
        "AttenuationRangeSkipped": {"attenuation_above_max", "attenuation_below_min",
                                    "attenuation_one_bad_of_three"},
        "HornTorusAccepted": {"torus_horn"},
        "TorusNeighbourRefused": {"torus_horn"},
    }[type(control).__name__]
    assert failed == expected


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.forbidden_scene_controls(), ids=lambda c: c.name)
def test_control_fails_exactly_this_check_in_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by == {NAME}


def test_mitsuba_skips_a_rectangle_below_float32_resolution():
    from optics_checks.adapters.mitsuba_scene import _resolvable_in_float32

    thin = st.primitives(rf.rectangle(math.nextafter(rf.S_EDGE, math.inf))["objects"][1],
                         np.zeros(3))[0]
    with pytest.raises(st.Inexpressible, match="float32"):
        _resolvable_in_float32(1, thin.to_world)
    square = st.primitives(scenes.rectangle([0, 0, 0], [1, 0, 0], [0, 1, 0], "m"),
                           np.zeros(3))[0]
    _resolvable_in_float32(0, square.to_world)


@pytest.mark.parametrize("coeffs", [[1.0, -5e-324, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1e300],
                                    [1.0, 0.0, -1e-12], [-0.0, 0.0, 1.0], [1.0, -0.0, 0.0],
                                    [1e-12, 0.0, 1e12], [0.0, 0.0, 0.0], [-0.0, -0.0, -0.0],
                                    [5e-324, 0.0, 0.0], [1.0, 0.5, 2e12]])
def test_function_mutant_924_refuses_what_the_reader_refuses(coeffs):
    """Function-level mutant 924 (``nonnegative=False`` in ``read_attenuation``) is
    equivalent: the range rule refuses every negative coefficient (nonzero, below 1e-12),
    and -0.0 passes both; the same vectors are refused (benchmarks/mutation.py, VERDICTS)."""
    from optics_checks.controls import _source_patched
    from reference_tracer.fields import Table
    from reference_tracer.lights import attenuation

    mutant = _source_patched(attenuation.read_attenuation, "nonnegative=True",
                             "nonnegative=False", "mutant 924")

    def verdict(read):
        try:
            return read(Table({"attenuation": coeffs}, "lights[0]"))
        except ValueError:
            return "refused"

    assert verdict(mutant) == verdict(attenuation.read_attenuation)


@pytest.mark.parametrize("capability", ["render_png", "render_preview"])
@pytest.mark.parametrize("pair", PAIRS, ids=lambda p: p.name)
def test_the_reference_files_refuse_the_same_scenes(pair, capability, tmp_path):
    """The protocol's promise holds for the reference's own files too: ValueError (its
    SceneError), not the command line's exit status 2 as a RuntimeError."""
    write = getattr(ReferenceAdapter(), capability)
    bad = scenes.write_scene(tmp_path / "forbidden.toml", pair.forbidden)
    with pytest.raises(ValueError):
        write(str(bad), rf.W, rf.H, str(tmp_path / "bad.png"))
    assert not (tmp_path / "bad.png").exists()
    good = scenes.write_scene(tmp_path / "legal.toml", pair.legal)
    write(str(good), rf.W, rf.H, str(tmp_path / "good.png"))
    assert (tmp_path / "good.png").is_file()
