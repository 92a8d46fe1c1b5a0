"""optics_checks: physics property checks that validate any ray-tracing implementation.

An implementation is any object with some of ``reflect``, ``refract``, ``fresnel``,
``sample_sphere`` and ``render`` (see :class:`Implementation`); checks for what it lacks
are skipped. Run them with :func:`run_checks`, the ``optics-checks`` command, or the
pytest plugin (``pytest --optics-impl package.module:object``).
"""

__version__ = "0.1.0"

from .protocol import (
    CAPABILITIES,
    Implementation,
    ImplementationError,
    SkipCheck,
    Subject,
    capabilities,
    load_implementation,
)
from .registry import Check, all_checks, groups, run_checks, select
from .results import CheckResult, format_table

__all__ = ["CAPABILITIES", "Check", "CheckResult", "Implementation", "ImplementationError",
           "SkipCheck", "Subject", "all_checks", "capabilities", "format_table", "groups",
           "load_implementation", "mirror_image_count", "run_checks", "select"]


def __getattr__(name: str):
    if name == "mirror_image_count":
        from .checks.mirrors import mirror_image_count

        return mirror_image_count
    raise AttributeError(f"module 'optics_checks' has no attribute {name!r}")
