"""benchmarks/profile_render.py attributes a render's profile to its stages."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _load():
    path = ROOT / "benchmarks" / "profile_render.py"
    spec = importlib.util.spec_from_file_location("benchmarks_profile_render", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["benchmarks_profile_render"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_every_stage_is_found_in_a_soft_shadowed_render(capsys):
    import cProfile
    import pstats

    from reference_tracer.render import render, with_overrides
    from reference_tracer.scene import load_scene

    prof = _load()
    scene = with_overrides(load_scene("reference-sphere-light-5"), width=24, height=18)
    p = cProfile.Profile()
    p.enable()
    render(scene, workers=1)
    p.disable()
    seconds = prof.stage_seconds(pstats.Stats(p))
    # each stage was really matched (a renamed function would leave it at 0) and they nest
    assert all(v > 0 for v in seconds.values()), seconds
    names = {k.strip(): v for k, v in seconds.items()}
    assert names["of which transmittance"] <= names["shadow rays (Visibility.__call__)"]
    assert names["shadow rays (Visibility.__call__)"] <= names["direct light (Integrator.direct)"]
    # and the command prints every stage
    assert prof.main(["reference", "--width", "8", "--height", "6", "--top", "0"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"render [0-9.]+ s under the profiler", out)
    assert all(name.strip() in out for name in prof.STAGES)
