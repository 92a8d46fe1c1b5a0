"""Counted images between two hinged mirrors against the exact rule.

The exact count (docs/verification-methods.md §7), with hinge angle θ and the object at
angle α from the first mirror (default: the bisector, α = θ/2), is

    N = ⌈(180° − α)/θ⌉ + ⌈(180° − θ + α)/θ⌉ − [360/θ is an even integer],

computed by :func:`optics_checks.checks.mirrors.mirror_image_count` (the suite's one
implementation, used here). It differs from the textbook ``360/θ − 1`` off the bisector
when 360/θ is odd and whenever 360/θ is not an integer (θ = 50° on the bisector: 8).

A row is flagged ``mismatch`` when the counted number differs from N. Positions where
``frac((180° − α)/θ) = frac(360/θ)`` (the bisector for odd 360/θ) are ``boundary``
positions: an image there lies exactly on a mirror's extension, so a real bench may
show one image more or less; the row's ``note`` says so.

Bare § numbers in this module refer to docs/verification-methods.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..checks.mirrors import mirror_image_count
from .data import MIRROR_COLUMNS, LabDataError, read_table

#: Tolerance for "is an integer" and "fractions equal" on ratios of angles.
_TOL = 1e-9


@dataclass
class MirrorsResult:
    """The per-row comparison."""

    path: str
    rows: list[dict] = field(default_factory=list)

    @property
    def mismatches(self) -> list[int]:
        return [r["row"] for r in self.rows if r["flag"] != "ok"]


def textbook_count(theta_deg: float) -> float:
    """The textbook ``360/θ − 1`` (docs/verification-methods.md §7), not rounded."""
    return 360.0 / theta_deg - 1.0


def is_boundary(theta_deg: float, alpha_deg: float) -> bool:
    """Whether α is a degenerate position: ``frac((180 − α)/θ) = frac(360/θ)`` (§7)."""
    x = (180.0 - alpha_deg) / theta_deg
    d = (x - 360.0 / theta_deg) % 1.0
    return min(d, 1.0 - d) < _TOL


def compare_mirrors(path) -> MirrorsResult:
    """Read a mirrors CSV file and compare every row with the exact image count.

    Raises
    ------
    LabDataError
        Bad data, or an ``object_angle_deg`` not strictly between 0 and ``angle_deg``.
    """
    table = read_table(path, MIRROR_COLUMNS, min_rows=1)
    out = []
    for k, r in enumerate(table.rows):
        theta = r["angle_deg"]
        alpha = r["object_angle_deg"]
        alpha = theta / 2.0 if alpha is None else alpha
        if not 0.0 < alpha < theta:
            raise LabDataError(f"{table.where(k)}: object_angle_deg {alpha:g} must be between "
                               f"0 and angle_deg {theta:g} (exclusive)")
        expected = mirror_image_count(theta, alpha)  # docs/verification-methods.md §7
        boundary = is_boundary(theta, alpha)
        ratio = 360.0 / theta
        naive = textbook_count(theta)
        flag = "ok" if r["images"] == expected else "mismatch"
        notes = []
        if abs(ratio - round(ratio)) > _TOL:
            notes.append(f"360/angle = {ratio:.4g} is not an integer")
        elif round(ratio) % 2 == 1:
            notes.append("odd 360/angle: depends on the object's position")
        if boundary:
            notes.append("boundary position: +/-1 possible")
        out.append({"row": k + 1, "line": table.lines[k], "angle_deg": theta,
                    "object_angle_deg": alpha, "bisector": math.isclose(alpha, theta / 2.0),
                    "measured": r["images"], "expected": expected, "textbook": naive,
                    "boundary": boundary, "flag": flag, "note": "; ".join(notes)})
    return MirrorsResult(table.path, out)
