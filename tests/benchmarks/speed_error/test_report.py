"""Smoke test of the report (the quick configuration; timings are never asserted)."""

from __future__ import annotations

import json
import shutil

import pytest

from benchmarks.speed_error import timing
from benchmarks.speed_error.__main__ import main, measured_markdown, parser


def test_time_to_interpolates_log_log():
    pts = [timing.Point("tracer", "x", n, t, e) for n, t, e in
           [(1, 1.0, 1e-1), (4, 4.0, 1e-2), (16, 16.0, 1e-3)]]
    t, ext = timing.time_to(10 ** -1.5, pts)
    assert t == pytest.approx(2.0) and not ext
    t, ext = timing.time_to(1e-4, pts)
    assert t == pytest.approx(64.0) and ext


def test_parser():
    args = parser().parse_args(["--out", "d", "--quick", "--docs"])
    assert (args.out, args.quick, args.docs) == ("d", True, True)


def test_povray_sdl_is_a_facing_disc():
    d = timing.with_light(timing.scene_dict(), 16, 12, timing.grid_light(10))
    sdl, notes = timing.povray_sdl(d)
    assert "area_light <4, 0, 0>, <0, 4, 0>, 10, 10 circular orient" in sdl
    assert any("circular orient" in n for n in notes)


@pytest.mark.slow
def test_quick_report(tmp_path):
    out = tmp_path / "rep"
    assert main(["--out", str(out), "--quick", "--no-progress"]) == 0
    text = (out / "report.md").read_text()
    for needle in ("Speed against error", "slope", "Scaling", "float32", "peak RSS"):
        assert needle in text
    data = json.loads((out / "results.json").read_text())
    assert {"machine", "convergence", "timing", "scaling"} <= set(data)
    assert data["scaling"]["rss_check"]["ok"]
    pytest.importorskip("matplotlib")
    for name in ("convergence.png", "time_error.png", "scaling.png"):
        assert (out / name).stat().st_size > 1000
    if shutil.which("povray"):
        h = data["timing"]["headline"]
        assert h["target_rmse"] > 0 and h["tracer_startup"] > 0
        for v in h["strategies"].values():  # symmetric: the worse of the two ratios
            assert v["headline"] == max(v["ratio_whole_process"], v["ratio_no_startup"])
            assert v["ratio_whole_process"] == pytest.approx(
                (v["tracer_seconds"] + h["tracer_startup"]) / h["povray_wall"])
        assert "Headline" in text and "Target ≤ 0.4" in text
    # the converged references are cached and reused
    assert any((out / "cache").iterdir())
    md = measured_markdown(data)  # the docs' measured section, from results.json
    assert "Convergence of the sphere light" in md and "peaks at" in md
