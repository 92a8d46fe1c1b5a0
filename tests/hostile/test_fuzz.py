"""Short fuzz runs (the long one is ``benchmarks/fuzz.py --examples 10000``).

Every generated input must end in one of the two clean outcomes of
:mod:`hostile.harness`: a one-line rejection, or an accepted input that renders finite /
a command that succeeds. Derandomized, so the suite is deterministic.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from . import harness
from . import strategies as hs


def fuzz(n: int) -> settings:
    return settings(max_examples=n, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))


@pytest.mark.slow
@fuzz(200)
@given(hs.scene_inputs())
def test_scene_files(data):
    out = harness.scene_outcome(data)
    assert out.kind not in (harness.BAD, harness.TIMEOUT), out.detail


@fuzz(40)
@given(st.data())
@pytest.mark.slow  # fuzzing real command lines
def test_render_command_lines(data):
    from reference_tracer.cli import main

    d = Path(tempfile.mkdtemp(prefix="fuzz-cli-"))
    try:
        argv = data.draw(hs.render_argv(harness.prepare_workdir(d)))
        out = harness.command_outcome(main, argv, d, "reference-tracer")
        assert out.kind != harness.BAD, out.detail
    finally:
        shutil.rmtree(d)


@fuzz(80)
@given(hs.lab_csv(), st.booleans())
@pytest.mark.slow  # fuzzing
def test_lab_csvs(case, as_json):
    from optics_checks.cli import main

    cmd, data = case
    d = Path(tempfile.mkdtemp(prefix="fuzz-csv-"))
    try:
        (d / "data.csv").write_bytes(data)
        argv = ["lab", cmd, str(d / "data.csv"), "--no-plot"] + (["--json"] if as_json else [])
        out = harness.command_outcome(main, argv, d, "optics-checks lab")
        assert out.kind != harness.BAD, out.detail
    finally:
        shutil.rmtree(d)


def test_harness_flags_a_nan_render_as_bad(monkeypatch):
    """Negative control: the classifier must catch non-finite pixels."""
    import importlib

    import numpy as np

    render_mod = importlib.import_module("reference_tracer.render")  # not the function

    def nan_render(scene, **kw):
        h, w = scene.image.height, scene.image.width
        return np.full((h, w, 3), np.nan), None

    monkeypatch.setattr(render_mod, "render", nan_render)
    import tomli_w

    out = harness.scene_outcome(tomli_w.dumps(hs.base_scene("all-shapes")))
    assert out.kind == harness.BAD and "non-finite" in out.detail


def test_harness_flags_a_two_line_message_as_bad(tmp_path):
    def two_lines(argv):
        import sys

        print("prog: error: one\nsecond", file=sys.stderr)
        return 2

    out = harness.command_outcome(two_lines, [], tmp_path, "prog")
    assert out.kind == harness.BAD


@fuzz(30)
@given(hs.clash_argv())
def test_outputs_onto_inputs(case):
    tool, argv, target = case
    d = Path(tempfile.mkdtemp(prefix="fuzz-clash-"))
    try:
        out = harness.clash_outcome(tool, argv, target, d)
        assert out.kind == harness.REJECTED, out.detail
    finally:
        shutil.rmtree(d)


@fuzz(40)
@given(hs.campaign_text())
@pytest.mark.slow  # fuzzing
def test_campaign_files(data):
    d = Path(tempfile.mkdtemp(prefix="fuzz-campaign-"))
    try:
        out = harness.campaign_outcome(data, d)
        assert out.kind != harness.BAD, out.detail
    finally:
        shutil.rmtree(d)


@fuzz(30)
@given(st.data())
@pytest.mark.slow  # fuzzing
def test_compare_pngs(data):
    from . import readers

    a, b = data.draw(readers.png_bytes()), data.draw(readers.png_bytes())
    d = Path(tempfile.mkdtemp(prefix="fuzz-compare-"))
    try:
        out = harness.compare_outcome(a, b, data.draw(st.booleans()), d)
        assert out.kind != harness.BAD, out.detail
    finally:
        shutil.rmtree(d)


def test_harness_flags_an_accepted_clash_as_bad(tmp_path):
    """Negative control: a command that writes over its input is caught."""
    def clobber(argv):
        Path(argv[-1]).write_text("clobbered")
        return 0

    harness.MAINS["clobber"] = clobber
    try:
        out = harness.clash_outcome("clobber", ["x", "s.toml"], "s.toml", tmp_path)
    finally:
        del harness.MAINS["clobber"]
    assert out.kind == harness.BAD


def test_harness_times_a_render_by_its_cpu_seconds():
    """Negative control of the time bound: a render past the CPU limit is a timeout."""
    import copy

    import tomli_w

    data = copy.deepcopy(hs.base_scene("builtin:reference"))
    data["lights"].append({"type": "sphere", "center": [0, 0, 10], "radius": 1.0,
                           "samples": 65535})
    out = harness.scene_outcome(tomli_w.dumps(data), time_limit=0.2)
    assert out.kind == harness.TIMEOUT and "after 0.2 CPU-s" in out.detail, out
