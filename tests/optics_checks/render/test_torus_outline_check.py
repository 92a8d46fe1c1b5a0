"""``render_torus_outline``: an emitting torus seen from its axis, the axis written 3 and 2
long. The scenes are what the check's docstring claims (the axes non-unit and exact once
normalised, the far circle never met, the annulus inside the view, the closed form the
distance of each ray to the core circle), the reference, its float32 run and POV-Ray pass,
and the control using the axis unnormalised fails it (exactly it over the render group:
``test_solid_parts_and_sizes``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference32 import Reference32Adapter
from optics_checks.checks import render_torus_outline as to

NAME = "render_torus_outline"


@pytest.mark.parametrize("impl", [ReferenceAdapter, Reference32Adapter])
def test_reference_and_float32_pass(impl):
    (r,) = run_checks(impl(), [NAME])
    assert r.status == "passed", r.message
    assert [s["scene"] for s in r.scenes] == list(to.SCENES)


@pytest.mark.slow  # real POV-Ray renders
def test_povray_passes(povray):
    (r,) = run_checks(povray, [NAME])
    assert r.status == "passed", r.message


@pytest.mark.parametrize("name", list(to.SCENES))
def test_axis_is_written_non_unit_and_normalises_exactly(name):
    (obj,) = to.scene(name)["objects"]
    a = np.asarray(obj["axis"], dtype=np.float64)
    length = float(np.linalg.norm(a))
    assert length != 1.0 and length == round(length)
    unit = a / length
    assert np.count_nonzero(unit) == 1 and np.abs(unit).max() == 1.0  # exact
    eye = np.asarray(to.view(name).position)
    centre, _, big, small, distance, _ = to.SCENES[name]
    assert np.array_equal(eye, np.asarray(centre) + distance * unit)  # on the axis
    assert math.hypot(distance, big) > small and small < big


@pytest.mark.parametrize("name", list(to.SCENES))
def test_far_circle_is_never_met_and_the_annulus_is_inside_the_view(name):
    assert to.far_margin(name).min() > 0.0
    m = to.margin(name)
    assert not np.any(m[[0, -1], :] > 0) and not np.any(m[:, [0, -1]] > 0)
    lit = m > 0
    assert 0.2 < lit.mean() < 0.8
    assert not lit[to.H // 2 - 1 : to.H // 2 + 1, to.W // 2 - 1 : to.W // 2 + 1].any()  # hole


@pytest.mark.parametrize("name", [  # one scene stays quick: the same closed form, ~0.7 CPU-s each
    n if n == "torus_outline_z" else pytest.param(n, marks=pytest.mark.slow) for n in to.SCENES])
def test_closed_form_is_the_rays_distance_to_the_core_circle(name):
    """Independently of the meridian-plane argument: each pixel's ray sampled along its
    length, its least distance to the core circle is below r exactly where the closed
    form lights it (judged pixels, whose margin exceeds the sampling's resolution)."""
    centre, axis, big, small, distance, _ = to.SCENES[name]
    a = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    d = to.view(name).rays(to.W, to.H).reshape(-1, 3)
    eye = np.asarray(to.view(name).position) - np.asarray(centre)
    t = np.linspace(0.0, 2.0 * (distance + big + small), 4001)
    core = np.full(len(d), np.inf)
    for chunk in np.array_split(np.arange(len(d)), 8):
        p = eye + t[None, :, None] * d[chunk, None, :]
        z = p @ a
        rho = np.linalg.norm(p - z[..., None] * a, axis=-1)
        core[chunk] = np.hypot(rho - big, z).min(axis=1)
    m = to.margin(name).reshape(-1)
    step = t[1]
    clear = np.abs(m) > step
    assert clear.mean() > 0.9
    assert np.array_equal((core <= small)[clear], (m > 0)[clear])


def test_axis_used_unnormalised_fails():
    (r,) = run_checks(rp.TorusAxisAsWritten(), [NAME])
    assert r.status == "failed", r.message
    assert all(s["status"] == "failed" for s in r.scenes)


def test_the_exporter_writes_the_unit_axis():
    """POV-Ray's SDL of each torus: the matrix's second row (POV-Ray's y, the torus's
    axis) is the unit axis, its first and third unit and orthogonal (mutant 1647 writes
    a·|a| there and u × a·|a|)."""
    from reference_tracer.povray.export import SdlWriter
    from reference_tracer.shapes.torus import Torus

    for name in to.SCENES:
        (obj,) = to.scene(name)["objects"]
        _, matrix = Torus.povray(obj, SdlWriter)
        m = np.array([float(x) for x in matrix.split("<")[1].rstrip(">").split(",")])
        rows = m[:9].reshape(3, 3)
        a = np.asarray(obj["axis"], dtype=np.float64)
        assert np.array_equal(rows[1], a / np.linalg.norm(a))
        assert np.allclose(rows @ rows.T, np.eye(3), atol=1e-15)


@pytest.mark.slow  # real POV-Ray renders
def test_exporter_writing_the_axis_times_its_length_fails_under_povray(povray, monkeypatch):
    """Mutant 1647 (``Torus.povray``: a·|a| for a/|a|): the ring stretched |a|² along
    u × â, the tube |a|² thick along the axis; POV-Ray's image is no annulus."""
    from optics_checks.controls import _source_patched
    from reference_tracer.shapes.torus import Torus

    mutant = _source_patched(Torus.povray.__func__, "a = a / np.linalg.norm(a)",
                             "a = a * np.linalg.norm(a)", "mutant 1647")
    monkeypatch.setattr(Torus, "povray", mutant)  # the source keeps its @classmethod
    (r,) = run_checks(povray, [NAME])
    assert r.status == "failed", r.message
    assert all(s["status"] == "failed" for s in r.scenes), r.scenes
