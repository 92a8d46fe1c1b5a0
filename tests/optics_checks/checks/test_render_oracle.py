"""render_oracle: seeded random scenes against an independent oracle of the chapter model.

The reference, the float32 peer and centred supersamplers pass; the oracle agrees with a
hand-written closed form; the scenes exercise every image field of the format's registry
that the oracle models (written over a range, or left to its default); the control fails
exactly this check over the render group."""

from __future__ import annotations

import math

import numpy as np
import pytest
from render_group import failed_over_render_group

from benchmarks import render_coverage as rc
from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_oracle as ro

#: Registry fields the random scenes do not model, and why: the sampled area lights'
#: points depend on a seeded placement (render_area_light's bound), so only the
#: ``grid`` strategy (shaded from the centre) is drawn; its ``samples`` does not apply.
OUT_OF_SCOPE = ("lights.sphere.", "lights.tube.samples", "lights.tube.strategy",
                "lights.window.samples", "lights.window.strategy")


#: Both slow: the quick loop's test_light_points_and_attenuation.py::
#: test_reference_passes_in_both_precisions[ReferenceAdapter] runs render_oracle on the
#: float64 reference too and requires it passed (~1.1 CPU-s once, not twice).
@pytest.mark.slow
@pytest.mark.parametrize("impl", [ReferenceAdapter(), Reference32Adapter()],
                         ids=["float64", "float32"])
def test_reference_and_float32_pass(impl):
    (res,) = run_checks(impl, ["render_oracle"])
    assert res.status == "passed", res.message
    assert res.worst_error < res.bound


@pytest.mark.parametrize("key,scene,why", [
    ("radius", "oracle_bounds_low", "falloff must be >= radius"),
    pytest.param("falloff", "oracle_bounds_high", "falloff must be <= 90",
                 marks=pytest.mark.slow)])  # the same failure path as radius's, which stays quick
def test_a_reader_that_refuses_a_legal_range_end_fails(key, scene, why):
    # a POV-Ray spot's radius read 0.001 above a falloff of 0, or a falloff of 90 read as
    # 90.09: the perturbed reference refuses the range-end scene (its own validation);
    # that is this check's failure, named with the scene, not an error of the run
    (res,) = run_checks(rp.FieldPerturbed("lights.spot", key, 0.001), ["render_oracle"])
    assert res.status == "failed", res.message
    assert res.counterexample["scene"] == scene
    assert res.counterexample["raised"] == "SceneError" and why in res.counterexample["reason"]
    assert f"{scene}: the implementation raised SceneError on a legal scene" in res.message
    statuses = {r["scene"]: r["status"] for r in res.scenes}
    assert statuses[scene] == "failed" and len(statuses) == len(ro.scenes_for())


@pytest.mark.slow  # k² renders of the eight scenes (1.1-1.5 s each)
@pytest.mark.parametrize("k", [2, 4])
def test_centred_supersamplers_pass(k):
    (res,) = run_checks(rp.Supersampled(k, centred=True), ["render_oracle"])
    assert res.status == "passed", res.message


def test_oracle_matches_a_hand_closed_form():
    """One pixel of a floor under an attenuated point light with a highlight, and ambient:
    ka·P·La + C·A·[kd·P·N·L̂ + ks·(N·H)^n] (plasticity 1), docs/chapter-formulas.md §3, §6."""
    colour, ka, kd, ks, n = np.array([0.9, 0.6, 0.3]), 0.2, 0.7, 0.4, 12.0
    la, c, light, att = np.array([0.1, 0.2, 0.3]), np.array([0.5, 0.6, 0.7]), \
        np.array([0.3, 0.2, 2.0]), (1.0, 0.1, 0.02)
    sc = {"camera": {"position": [0.0, -1.0, 3.0], "look_at": [0.0, 0.0, 0.0],
                     "up": [0.0, 0.0, 1.0], "fov": 50.0},
          "image": {"width": 5, "height": 3},
          "materials": {"m": {"color": colour.tolist(), "ka": ka, "kd": kd, "ks": ks, "n": n}},
          "objects": [{"shape": "plane", "normal": [0.0, 0.0, 1.0], "material": "m"}],
          "lights": [{"type": "ambient", "color": la.tolist()},
                     {"type": "point", "position": light.tolist(), "color": c.tolist(),
                      "attenuation": list(att)}]}
    pr = ro.predict(sc)
    eye, dirs = ro.camera_rays(sc, ro.OFFSETS[:1])
    d = dirs[0, 1, 3]
    p = eye + (-eye[2] / d[2]) * d
    to = light - p
    dist = math.dist(light, p)
    l_hat, e = to / dist, -d
    h = (l_hat + e) / np.linalg.norm(l_hat + e)
    a = 1.0 / (att[0] + att[1] * dist + att[2] * dist**2)
    want = ka * colour * la + c * a * (kd * colour * l_hat[2] + ks * h[2] ** n)
    np.testing.assert_allclose(pr.centre[1, 3], want, rtol=1e-13)
    assert pr.judged.all()  # a smooth floor: every footprint takes one ray tree


def test_a_pixel_across_a_shadow_edge_is_not_judged():
    """A floor half shadowed by a wall's edge along x = 0 below a light straight above it:
    the column of pixels whose footprint meets x = 0 is not judged, the others are."""
    sc = {"camera": {"position": [0.0, 0.0, 2.0], "look_at": [0.0, 0.0, 0.0],
                     "up": [0.0, 1.0, 0.0], "fov": 40.0},
          "image": {"width": 9, "height": 5},
          "materials": {"m": {}, "wall": {}},
          "objects": [{"shape": "plane", "normal": [0.0, 0.0, 1.0], "material": "m"},
                      {"shape": "rectangle", "corner": [0.0, -5.0, 1.0],
                       "edge1": [5.0, 0.0, 0.0], "edge2": [0.0, 10.0, 0.0],
                       "material": "wall"}],
          "lights": [{"type": "directional", "direction": [0.0, 0.0, -1.0]}]}
    # the camera at z = 2 sees the floor through the gap x < 0 and the wall's top x > 0
    pr = ro.predict(sc)
    assert not pr.judged[:, 4].any()
    assert pr.judged[:, :4].all() and pr.judged[:, 5:].all()


def test_scenes_exercise_every_modelled_field_of_the_registry():
    """Each documented image field the oracle models is written with two or more values,
    or left out (its documented default) in some scene, across the check's scenes."""
    seen: dict[str, set] = {}
    for sc in ro.scenes_for().values():
        tables = [("camera", sc["camera"]), ("image", sc["image"]),
                  ("shading", sc["shading"])]
        tables += [("materials", m) for m in sc["materials"].values()]
        tables += [(f"lights.{t['type']}", t) for t in sc["lights"]]
        for section, table in tables:
            for sec, key, index in rc.image_fields():
                if sec != section:
                    continue
                name = rc.field_name(sec, key, index)
                value = table.get(key, "default")
                if index is not None and value != "default":
                    value = value[index]
                seen.setdefault(name, set()).add(repr(value))
    wanted = [rc.field_name(*f) for f in rc.image_fields()
              if not rc.field_name(*f).startswith(OUT_OF_SCOPE)]
    dull = {f: seen.get(f) for f in wanted if len(seen.get(f, ())) < 2}
    assert not dull, dull


def test_every_scene_judges_pixels_on_transparent_objects():
    """The check judges pixels beyond the floor: over the scenes, glass (first met) and
    the rays through it are measured."""
    judged_glass = 0
    for sc in ro.scenes_for().values():
        pix = ro.chosen_pixels(sc, ro.SEED)
        pr = ro.predict(sc, pix)
        assert pr.judged.sum() >= 40
        eye, dirs = ro.camera_rays(sc, ro.OFFSETS[:1])
        flat = dirs.reshape(-1, 3)
        _, first = ro.Oracle(sc).nearest(np.broadcast_to(eye, flat.shape).copy(), flat)
        kt = np.array([sc["materials"][o["material"]].get("kt", 0.0) for o in sc["objects"]])
        glass = (first >= 0) & (kt[np.maximum(first, 0)] > 0)
        judged_glass += int((pr.judged.reshape(-1) & glass).sum())
    assert judged_glass >= 30  # 40 measured (docs/render-checks.md, render_oracle)


def test_scenes_and_pixels_are_deterministic():
    a, b = ro.scenes_for(), ro.scenes_for()
    assert a == b
    sc = a["oracle_0"]
    assert np.array_equal(ro.chosen_pixels(sc, ro.SEED), ro.chosen_pixels(sc, ro.SEED))


@pytest.mark.slow  # the whole render group on a control (4.8 s)
@pytest.mark.parametrize("control", rp.oracle_controls(), ids=lambda c: c.name)
def test_control_fails_exactly_its_checks_over_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by
