"""Running the checks for a report: what each check rendered and saved is kept, per check.

:class:`RecordingSubject` is a :class:`~optics_checks.protocol.Subject` whose ``render``
also keeps the scene text and the image, labelled with the check that asked for it (the
render checks write one file per scene, named after it). Failure diagnostics the checks
save (their image with the prediction drawn over it) are the results' ``artefacts``, saved
in the run context's artefact directory, which :func:`run_recorded` points at the
report's own folder. (``optics-checks run --report`` records the same way, in its child
process: :mod:`optics_checks.isolation`.)
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np

import safe_io

from ..context import RunContext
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
    """Run the selected checks on ``subject`` in this process, saving failure artefacts
    into ``artifacts``; ``timeout`` is each check's limit in seconds (as for
    ``registry.run_checks``)."""
    ctx = RunContext(artifacts=artifacts, timeout=timeout)
    results, diagnostics = [], {}
    start = time.perf_counter()
    for chk in select(only):
        subject.current = chk.name
        r = run_check(chk, subject, timeout, ctx)
        results.append(r)
        diagnostics[chk.name] = [artifacts / a for a in r.artefacts
                                 if a.endswith("-diagnostic.png")]
    return RecordedRun(subject, results, time.perf_counter() - start, diagnostics)
