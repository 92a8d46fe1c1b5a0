"""Numerical stability on hard cases: a named catalogue run against any implementation.

The catalogue (:mod:`.catalogue`) holds the cases as data, :mod:`.oracle` and
:mod:`.spawned` compute their 50-digit mpmath answers from the exact inputs an
implementation receives, and :mod:`.checks` registers one check per family in the
``stability`` group (``optics-checks run --only stability``). The optional protocol
capabilities they use are ``intersect``, ``intersect_spawned``, ``solve_quadratic``,
``solve_quartic`` and ``normalize`` (besides ``refract`` and ``fresnel``); see
:class:`optics_checks.protocol.Implementation`.
"""

from .catalogue import CASES, FAMILIES, Case, by_family

__all__ = ["CASES", "FAMILIES", "Case", "by_family"]
