"""The render mutation killer: the render group, stopping at the first check that fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from benchmarks import mutation_render as mr
from optics_checks.registry import select


def test_the_dearest_checks_named_last_are_render_checks():
    names = {c.name for c in select(["render"])}
    assert set(mr.LAST) <= names
    # every other render check is named first, so the dearest run last
    assert set(mr.CHEAP_FIRST) | set(mr.LAST) == names
    assert "--fail-fast" in mr.KILLER


@pytest.mark.slow  # a real fail-fast run
def test_a_broken_renderer_is_killed_at_the_first_failing_check(tmp_path: Path):
    work = mr.mutation._workdir(mr.PROFILE, tmp_path / "w")
    target = work / "reference_tracer" / "render.py"
    src = target.read_text(encoding="utf-8")
    marker = "def render(scene: Scene"
    assert marker in src
    # every render raises: the first check that renders fails, and the killer stops there
    target.write_text(src.replace(marker, "def _render_unused(scene: Scene", 1)
                      + "\n\ndef render(*args, **kwargs):\n    raise RuntimeError('broken')\n",
                      encoding="utf-8")
    status, _, failing = mr.mutation.run_killer(work, 300.0, mr.KILLER)
    assert status == "killed"
    assert len(failing) == 1 and failing[0] in {c.name for c in select(["render"])}
