"""benchmarks/bench_scaling.py --stages: a fresh tracer process reports every stage."""

from __future__ import annotations

import sys

from benchmarks.bench_scaling import ROOT, main, stages


def test_stages_of_a_small_scene_are_all_reported(tmp_path):
    got = stages(20, 1, tmp_path, sys.executable, ROOT)
    assert list(got) == ["import", "read", "nesting guard", "TOML parse (with the guard)",
                         "validation", "integrator + World + BVH",
                         "render, 1 worker (with its World)"]
    assert all(v >= 0.0 for v in got.values())
    assert got["render, 1 worker (with its World)"] > 0.0  # a real render ran


def test_stages_option_prints_one_line(capsys):
    assert main(["--stages", "12", "--runs", "1"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and out[0].startswith("N=12, CPU s, median of 1: import ")
