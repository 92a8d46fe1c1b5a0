"""Reports of a run for people and CI: an HTML page, JUnit XML and the versioned JSON record.

* :mod:`.run` runs the checks while recording what the render checks rendered;
* :mod:`.html` writes ``DIR/index.html`` (self-contained: inline CSS, images beside it);
* :mod:`.images` writes the PNGs (pypng) and FLIP error maps (the ``[report]`` extra);
* :mod:`.junit` writes one ``<testcase>`` per check.

The JSON record itself is :func:`optics_checks.results.run_record`.
"""

from __future__ import annotations

from .html import write_report
from .junit import write_junit
from .run import RecordingSubject, run_recorded

__all__ = ["RecordingSubject", "run_recorded", "write_junit", "write_report"]
