"""Law of reflection: equal angles, coplanarity, unit length, reflecting twice gives d."""

from __future__ import annotations

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome, worst_case
from ._common import dot, norm, refraction_table, unit

#: Error bound in units of the unit roundoff: ``d − 2(d·n)n`` rounds about 6 times and the
#: inputs are unit only to within ~2u.
C_REFLECT = 32.0


def _reflect(s: Subject) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    tab = refraction_table(s.dtype.name)
    d, n = tab["d"], tab["n"]
    return d, n, s.reflect(d, n)


@check("reflection_angle", "reflection", {"reflect"},
       "angle of reflection equals angle of incidence (cos θr = cos θi, r on the incident side)")
def reflection_angle(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    err = np.abs(dot(r, n) / norm(r) + dot(unit(d), n))
    return worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r}, "|cos θr − cos θi|")


@check("reflection_coplanar", "reflection", {"reflect"},
       "reflected direction lies in the plane of d and n: |(d × n)·r| = 0")
def reflection_coplanar(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    err = np.abs(dot(np.cross(unit(d), n), r)) / norm(r)
    return worst_case(err, C_REFLECT * s.u, {"d": d, "n": n, "r": r}, "|(d×n)·r|")


@check("reflection_unit", "reflection", {"reflect"}, "reflected direction has unit length")
def reflection_unit(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    return worst_case(np.abs(norm(r) - 1.0), C_REFLECT * s.u, {"d": d, "n": n, "r": r},
                      "||r| − 1|")


@check("reflection_involution", "reflection", {"reflect"},
       "reflecting r back (normal −n, on its side) returns d")
def reflection_involution(s: Subject) -> Outcome:
    d, n, r = _reflect(s)
    back = s.reflect(s.exact(r), -n)
    err = np.max(np.abs(back - d), axis=1)
    return worst_case(err, 2 * C_REFLECT * s.u, {"d": d, "n": n, "r": r, "back": back},
                      "|reflect(r, −n) − d|")
