"""Optics lab comparisons: bench measurements against theory and the reference tracer.

For a laser ray box, a semicircular (half-cylinder) acrylic block and hinged mirrors:

* :func:`.snell.fit_snell`: the refractive index from incidence/refraction angle pairs
  (weighted least squares with errors in both angles, TIR rows as constraints);
* :func:`.critical.fit_critical`: the index from measured critical angles;
* :func:`.mirrors_lab.compare_mirrors`: counted images against the exact two-mirror rule;
* :func:`.simulate.simulate`: the bench traced by any implementation with ``intersect``,
  ``refract`` and ``reflect`` (the reference tracer by default).

The command line is :mod:`.cli` (``optics-checks lab ...`` or
``python -m optics_checks.lab ...``); example data sets are in ``data/``.
"""

from .cli import add_lab_parser, run_lab
from .data import LabDataError

__all__ = ["LabDataError", "add_lab_parser", "run_lab"]
