"""render_cylinder_caps, render_plane_medium and render_image_sizes: the scenes are what the
checks claim, the reference passes in both precisions, each control fails exactly its check
among the render group, and the smallest detected perturbations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from render_group import failed_over_render_group

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_falloff as falloff
from optics_checks.checks import render_image_sizes as sizes
from optics_checks.checks import render_solid_parts as parts

NEW = ["render_cylinder_caps", "render_plane_medium", "render_image_sizes", "render_half_vector"]


def test_reference_passes_in_both_precisions(reference):
    for impl in (reference, Reference32Adapter()):
        got = {r.name: (r.status, r.message) for r in run_checks(impl, NEW)}
        assert {n: v for n, v in got.items() if v[0] != "passed"} == {}


def test_cap_fills_the_view_and_its_scene_is_the_falloff_floor():
    p = falloff.VIEW.floor_points(falloff.W, falloff.H)
    assert np.hypot(p[..., 0], p[..., 1]).max() < 0.8 * parts.CAP_RADIUS
    for cap in parts.CYLINDERS:
        sc = parts.cap_scene(cap)
        (obj,) = sc["objects"]
        assert obj["shape"] == "cylinder" and obj.get("capped", True)
        z_cap = obj["top"][2] if cap == "top" else obj["base"][2]
        assert z_cap == 0.0 and sc["lights"] == falloff.scene(parts.ATTENUATION)["lights"]


def test_plane_medium_holds_the_eye_where_the_box_did():
    point, normal = parts.WATER_PLANE
    eye = np.asarray(parts.in_glass.VIEW.position)
    assert np.dot(normal, eye) < np.dot(normal, point)  # the eye is on the solid side
    sc = parts.plane_medium_scene(2.0, 2.5)
    assert sc["objects"][0]["shape"] == "plane" and sc["objects"][0]["material"] == "water"


def test_half_cylinder_medium_holds_the_eye_and_the_glass_inside_its_flat_face():
    hc = parts.WATER_HALF_CYLINDER
    base, top, f = (np.asarray(hc[k], float) for k in ("base", "top", "flat_normal"))
    point, normal = parts.WATER_PLANE
    axis = (top - base) / np.linalg.norm(top - base)
    unit = np.asarray(normal, float) / np.linalg.norm(normal)
    assert np.dot(axis, f) == 0.0 and np.array_equal(f, unit)  # flat face = the plane x = 3
    assert np.dot(f, base) == np.dot(unit, point)
    centre, size = (np.asarray(v, float) for v in parts.in_glass.GLASS)
    corners = centre + 0.5 * size * np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1)
                                              for k in (-1, 1)])
    for p in (np.asarray(parts.in_glass.VIEW.position, float), *corners):
        r = p - base
        along = np.dot(r, axis)
        assert 0.0 < along < np.linalg.norm(top - base)  # between the end caps
        assert np.linalg.norm(r - along * axis) < 0.5 * hc["radius"]  # far inside the wall
        assert np.dot(f, p) < np.dot(f, base)  # on the solid side of the flat face
    sc = parts.half_cylinder_medium_scene(2.0, 2.5)
    assert sc["objects"][0]["shape"] == "half_cylinder"
    assert sc["objects"][0]["material"] == "water"
    assert sc["objects"][1:] == parts.plane_medium_scene(2.0, 2.5)["objects"][1:]


def test_cylinder_medium_holds_the_eye_low_and_the_glass_inside_its_top_cap():
    base, top, radius = (np.asarray(v, float) for v in parts.WATER_CYLINDER)
    point, normal = parts.WATER_PLANE
    axis = (top - base) / np.linalg.norm(top - base)
    assert np.array_equal(axis, [1.0, 0.0, 0.0]) and top[0] == point[0]  # top cap = x = 3
    centre, size = (np.asarray(v, float) for v in parts.in_glass.GLASS)
    corners = centre + 0.5 * size * np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1)
                                              for k in (-1, 1)])
    eye = np.asarray(parts.in_glass.VIEW.position, float)
    for p in (eye, *corners):
        along = np.dot(p - base, axis)
        assert 0.0 < along < np.linalg.norm(top - base)
        assert np.linalg.norm(p - base - along * axis) < 0.75 * radius
    # the eye 0.5 above the base: inside only for a test of 0 < z < h, not of 1 < z < h
    assert 0.0 < np.dot(eye - base, axis) < 1.0
    sc = parts.cylinder_medium_scene(2.0, 2.5)
    assert sc["objects"][0]["shape"] == "cylinder" and sc["objects"][0]["material"] == "water"
    assert sc["objects"][1:] == parts.plane_medium_scene(2.0, 2.5)["objects"][1:]


def test_an_inside_test_blind_below_a_unit_height_lights_the_cylinder_medium(monkeypatch):
    # function-level mutant 1350 (Cylinder.contains z > 1 for z > 0), as a patch: the eye
    # taken for air, every camera ray leaves the water (the whole image lit)
    from reference_tracer.shapes import cylinder

    def blind(shape, p):
        z, _, rho = shape._parts(p)
        return (rho < shape.radius) & (z > 1.0) & (z < shape.height)

    monkeypatch.setattr(cylinder.Cylinder, "contains", blind)
    (r,) = run_checks(ReferenceAdapter(), ["render_plane_medium"])
    assert r.status == "failed" and r.message.startswith("4344 of 6912"), r.message
    assert "cylinder_medium_n2" in r.message


def test_plane_medium_normal_is_not_unit_and_its_length_would_move_the_face_past_the_emitter():
    point, normal = (np.asarray(v) for v in parts.WATER_PLANE)
    length = float(np.linalg.norm(normal))
    unit = normal / length
    assert length != 1.0 and np.array_equal(unit, [1.0, 0.0, 0.0])  # exact once normalised
    assert np.dot(unit, point) < parts.in_glass.EMITTER_X  # the face before the emitter
    # the offset with the normal's length taken in (n·p, or |n|²·(n̂·p) when the normal
    # written out is n·|n|): the face beyond the emitter, no total reflection
    for offset in (np.dot(normal, point), length ** 2 * np.dot(unit, point)):
        assert offset > parts.in_glass.EMITTER_X


def test_image_sizes_scene_every_shadow_ray_crosses_the_slab_and_no_camera_ray_does():
    lo_x = sizes.SLAB[0][0] - sizes.SLAB[1][0] / 2
    lo_z = sizes.SLAB[0][2] - sizes.SLAB[1][2] / 2
    for w, h in sizes.SIZES:
        p = sizes.VIEW.floor_points(w, h)
        assert np.all(p[..., 0] < lo_x)  # camera rays stay at x < 3 (from x = 0 down)
        z_at_slab = lo_x - p[..., 0]  # a shadow ray along (1, 0, 1)/√2 at x = 3
        assert np.all(z_at_slab > lo_z)
    v = sizes.predicted("object")
    lit = sizes.KD * sizes.COLOR * math.sqrt(0.5) + sizes.KA * sizes.COLOR * sizes.AMBIENT
    assert np.all(v < lit) and np.all(v > sizes.KA * sizes.COLOR * sizes.AMBIENT)
    assert np.all(sizes.predicted("surface") < v)


@pytest.mark.slow
@pytest.mark.parametrize("control", rp.function_reach_controls(), ids=lambda c: c.name)
def test_control_fails_exactly_its_check_in_the_render_group(control, verdict_memo):
    failed, _ = failed_over_render_group(control, verdict_memo)
    assert failed == control.caught_by


@pytest.mark.parametrize(("factor", "detected"), [(1 + 1e-5, True), (1 - 1e-5, True),
                                                   (1 + 2e-6, False)])
def test_cap_normal_scale_detected_down_to_1e_5(factor, detected):
    # a cap normal 1e-5 off unit length moves the diffuse term (~0.4 of a 0.5 pixel) by
    # ~4e-6, above the 64-rounding tolerance (3.8e-6 relative); 2e-6 is below it
    (r,) = run_checks(rp.CapNormalScaled(factor), ["render_cylinder_caps"])
    assert (r.status == "failed") is detected, r.message


class _ScaledAtSize(rp.Perturbed):
    """Every pixel of an image with exactly ``pixels`` pixels scaled by ``factor``."""

    def __init__(self, pixels: int, factor: float) -> None:
        super().__init__()
        self.pixels, self.factor, self.name = pixels, factor, f"× {factor} at {pixels} px"

    def wrap(self, render, scene_path, width, height):
        img = render(scene_path, width, height)
        return img * self.factor if width * height == self.pixels else img


@pytest.mark.parametrize(("pixels", "factor", "detected"), [
    (3, 1 + 1e-5, True), (7, 1 - 1e-5, True), (1, 1 + 1e-5, True), (3, 1 + 2e-6, False)])
def test_an_error_at_one_image_size_is_detected_down_to_1e_5(pixels, factor, detected):
    (r,) = run_checks(_ScaledAtSize(pixels, factor), ["render_image_sizes"])
    assert (r.status == "failed") is detected, r.message
