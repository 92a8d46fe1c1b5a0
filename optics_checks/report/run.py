"""Running the checks for a report: what each check rendered and saved is kept, per check.

:class:`RecordingSubject` is a :class:`~optics_checks.protocol.Subject` whose ``render``
also keeps the scene text and the image, labelled with the check that asked for it (the
render checks write one file per scene, named after it). Failure diagnostics the checks
save (their image with the prediction drawn over it) are collected from the artefact
directory, which :func:`run_recorded` points at the report's own folder.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np

import safe_io

from ..protocol import Subject
from ..registry import run_check, select
from ..results import CheckResult


@dataclasses.dataclass
class Rendered:
    """One image an implementation rendered for a check."""

    check: str
    scene: str  # the scene's name (file stem)
    text: str  # the scene file's TOML, to render it again with another renderer
    width: int
    height: int
    image: np.ndarray


class RecordingSubject(Subject):
    """A :class:`Subject` that keeps every render, labelled with :attr:`current` (a check)."""

    def __init__(self, impl: object, name: str | None = None):
        super().__init__(impl, name)
        self.current = ""
        self.rendered: list[Rendered] = []

    def render(self, scene_path: str | Path, width: int, height: int) -> np.ndarray:
        img = super().render(scene_path, width, height)
        text = safe_io.read_text(scene_path)
        self.rendered.append(Rendered(self.current, Path(scene_path).stem, text, width, height,
                                      np.array(img, dtype=np.float64)))
        return img


@dataclasses.dataclass
class RecordedRun:
    """Results of a run plus, per check, its renders and the diagnostics it saved."""

    subject: RecordingSubject
    results: list[CheckResult]
    seconds: float
    diagnostics: dict[str, list[Path]]


def run_recorded(subject: RecordingSubject, only: Iterable[str] | None,
                 artifacts: Path, timeout: float | None = None) -> RecordedRun:
    """Run the selected checks on ``subject``, saving failure artefacts into ``artifacts``;
    ``timeout`` is each check's limit in seconds (as for ``registry.run_checks``).

    ``$OPTICS_CHECKS_ARTIFACTS`` is set to ``artifacts`` for the length of the run (and
    restored), so the checks' diagnostics land beside the report.
    """
    from ..checks._imaging import ARTIFACTS_ENV

    artifacts.mkdir(parents=True, exist_ok=True)
    old = os.environ.get(ARTIFACTS_ENV)
    os.environ[ARTIFACTS_ENV] = str(artifacts)
    results, diagnostics = [], {}
    start = time.perf_counter()
    try:
        for chk in select(only):
            before = set(artifacts.iterdir())
            subject.current = chk.name
            results.append(run_check(chk, subject, timeout))
            diagnostics[chk.name] = sorted(p for p in set(artifacts.iterdir()) - before
                                           if p.name.endswith("-diagnostic.png"))
    finally:
        if old is None:
            os.environ.pop(ARTIFACTS_ENV, None)
        else:
            os.environ[ARTIFACTS_ENV] = old
    return RecordedRun(subject, results, time.perf_counter() - start, diagnostics)
