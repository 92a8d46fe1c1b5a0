"""The lab bench traced by an implementation, through the protocol.

The bench: a semicircular block (shape ``half_cylinder``) of index ``n`` and radius
:data:`RADIUS`, axis along z through the origin, flat face in the plane y = 0 with
outward normal +y (the block is y ≤ 0). The ray box sends one ray toward the centre of
the flat face (the origin) in the xy plane, at the row's incidence angle θi from the flat
face's normal:

* ``in`` rows: from the air side (y > 0) onto the flat face, direction
  ``(sin θi, −cos θi, 0)``; the refracted ray then leaves through the curved face along a
  radius, undeviated;
* ``out`` rows: from outside the curved face, aimed at the centre, direction
  ``(sin θi, cos θi, 0)``: it enters along a radius (normal incidence, no deviation) and
  meets the flat face from inside, where it refracts out or is totally reflected.

Any implementation with the protocol's ``intersect``, ``refract`` and ``reflect``
(:mod:`optics_checks.protocol`; ``--impl``, default the reference tracer) traces the
row: ``intersect`` finds where the ray meets the block, ``refract`` (or ``reflect`` under
total internal reflection) turns it at each face, with the bench's normals (known here
from its geometry). The traced refraction angle is the angle between the direction
leaving the flat face and the face's normal line; it is compared with Snell's law
(docs/chapter-formulas.md §11) and must agree to :func:`tolerance`; a TIR row must
reflect, at the angle of incidence (law of reflection, docs/chapter-formulas.md §11).

Bare § numbers in this module refer to docs/chapter-formulas.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..protocol import Subject

#: Radius of the block (cm, say; only ratios matter) and half its thickness.
RADIUS = 5.0
HALF_HEIGHT = 1.0

#: Largest accepted |traced − Snell| and curved-face deviation for a float64
#: implementation, radians (see :func:`tolerance`).
SNELL_TOL = 1e-9

#: Incidence angles this close to 90° graze the flat face and are not traced (radians).
GRAZING = 1e-9

#: Capabilities the simulation needs.
REQUIRES = frozenset({"intersect", "refract", "reflect"})

#: The bench block in the project's scene format (what ``intersect`` receives).
BLOCK = {"shape": "half_cylinder", "base": [0.0, 0.0, -HALF_HEIGHT],
         "top": [0.0, 0.0, HALF_HEIGHT], "radius": RADIUS, "flat_normal": [0.0, 1.0, 0.0]}

_FLAT_NORMAL = np.array([0.0, 1.0, 0.0])


def tolerance(subject: Subject) -> float:
    """Accepted angle error: :data:`SNELL_TOL` in float64, ``2**20·u`` when coarser.

    Away from the critical angle the traced angle is well conditioned, so a correct
    implementation lands within a few hundred roundings ``u`` of its precision; 1e-9 rad
    is about 10⁷ u in float64 and 2²⁰ u ≈ 6e-2 mrad in float32.
    """
    return max(SNELL_TOL, 2.0**20 * subject.u)


class SimulationMismatch(RuntimeError):
    """The implementation disagrees with Snell's law (its bug, not bad data)."""


class SimulationUnavailable(RuntimeError):
    """The implementation lacks a capability the simulation needs."""


@dataclass
class SimulationResult:
    """Per-row traced angles and the worst disagreement with Snell's law."""

    n: float
    implementation: str = "reference_tracer"
    tolerance: float = SNELL_TOL
    rows: list[dict] = field(default_factory=list)
    worst_rad: float = 0.0
    worst_row: int | None = None


def _angle_to_normal(d: np.ndarray) -> float:
    """Angle between unit ``d`` and the flat face's normal line (the y axis), radians."""
    return math.atan2(math.hypot(d[0], d[2]), abs(d[1]))


def _deviation(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two unit vectors, accurate for small angles."""
    return math.atan2(float(np.linalg.norm(np.cross(a, b))), float(np.dot(a, b)))


def _one(a: np.ndarray) -> np.ndarray:
    return np.asarray(a, dtype=np.float64).reshape(1, 3)


def _turn(subject: Subject, d: np.ndarray, normal: np.ndarray, eta: float
          ) -> tuple[np.ndarray, bool]:
    """Direction after the interface (refracted, or reflected under TIR) and the TIR flag."""
    t, tir = subject.refract(_one(d), _one(normal), eta)
    if bool(tir[0]):
        return subject.reflect(_one(d), _one(normal))[0], True
    return t[0], False


def trace_row(subject: Subject, n: float, direction: str, theta_i: float) -> dict:
    """Trace one ray box ray; the traced angle (None under TIR) and the checks' numbers.

    Raises
    ------
    SimulationMismatch
        The ray does not meet the block where the bench's geometry says it must.
    """
    s, c = math.sin(theta_i), math.cos(theta_i)
    d = np.array([s, -c, 0.0]) if direction == "in" else np.array([s, c, 0.0])
    o = -3.0 * RADIUS * d
    where = f"({direction}, incidence {math.degrees(theta_i):.6g} deg)"
    t_hit = float(subject.intersect(BLOCK, _one(o), _one(d))[0])
    p = o + t_hit * d
    curved = 0.0
    if direction == "out":
        # enters through the curved face along a radius: normal -d on the incident side
        if not (math.isfinite(t_hit) and np.max(np.abs(p + RADIUS * d)) < 1e-9 * RADIUS):
            raise SimulationMismatch(f"the ray missed the curved face at {-RADIUS * d} {where}: "
                                     f"intersect gave t = {t_hit!r}")
        inside, _ = _turn(subject, d, -d, 1.0 / n)
        curved = _deviation(d, inside)
        d, eta, normal = inside, n, -_FLAT_NORMAL
    else:
        if not (math.isfinite(t_hit) and np.max(np.abs(p)) < 1e-9 * RADIUS):
            raise SimulationMismatch(f"the traced ray missed the centre of the flat face "
                                     f"{where}: intersect gave t = {t_hit!r}")
        eta, normal = 1.0 / n, _FLAT_NORMAL
    incidence = _angle_to_normal(d)
    after, tir = _turn(subject, d, normal, eta)
    if direction == "in":
        # leaves through the curved face along a radius: normal -after on the incident side
        curved = _deviation(after, _turn(subject, after, -after, n)[0])
    traced = None if tir else _angle_to_normal(after)
    reflected = _angle_to_normal(after) if tir else None
    return {"tir": tir, "traced": traced, "reflected": reflected,
            "incidence": incidence, "curved_deviation": curved}


def simulate(rows, n: float, subject: Subject | None = None) -> SimulationResult:
    """Trace every row with ``subject`` and compare with Snell's law.

    Parameters
    ----------
    rows : iterable of (int, str, float, float or None)
        ``(row, direction, theta_i, measured theta_r or None)``, radians.
    n : float
        Index of the block.
    subject : Subject, optional
        The implementation (needs :data:`REQUIRES`); default the reference tracer.

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationMismatch
        ``|traced − Snell|`` above :func:`tolerance`, a TIR disagreement, or a deviation
        at the curved face.
    """
    if subject is None:
        from ..protocol import load_implementation

        subject = Subject(load_implementation("reference"))
    missing = sorted(REQUIRES - subject.capabilities)
    if missing:
        raise SimulationUnavailable(f"{subject.name} lacks {', '.join(missing)}, which "
                                    f"--simulate needs")
    tol = tolerance(subject)
    result = SimulationResult(n, implementation=subject.name, tolerance=tol)
    for row, direction, theta_i, measured in rows:
        entry = {"row": row, "direction": direction, "incidence_deg": math.degrees(theta_i),
                 "measured_deg": None if measured is None else math.degrees(measured),
                 "snell_deg": None, "traced": None, "traced_deg": None, "diff_rad": None}
        if theta_i > math.pi / 2 - GRAZING:
            entry["traced"] = "grazing: not traced"
            result.rows.append(entry)
            continue
        # Snell's law, docs/chapter-formulas.md §11
        sin_r = math.sin(theta_i) / n if direction == "in" else n * math.sin(theta_i)
        snell_tir = sin_r > 1.0
        snell = None if snell_tir else math.asin(sin_r)
        entry["snell_deg"] = None if snell is None else math.degrees(snell)
        tr = trace_row(subject, n, direction, theta_i)
        where = f"row {row} ({direction}, incidence {math.degrees(theta_i):.6g} deg, n = {n:.9g})"
        if tr["curved_deviation"] > tol:
            raise SimulationMismatch(f"{where}: the ray deviated by {tr['curved_deviation']:.3g}"
                                     f" rad at the curved face (expected radial, none)")
        if abs(tr["incidence"] - theta_i) > tol:
            raise SimulationMismatch(f"{where}: traced incidence differs by "
                                     f"{tr['incidence'] - theta_i:.3g} rad")
        near_critical = abs(sin_r - 1.0) < max(1e-12, 64.0 * subject.u)
        if tr["tir"] != snell_tir and not near_critical:
            did = "reflected" if tr["tir"] else "refracted"
            raise SimulationMismatch(f"{where}: the tracer {did} but Snell's law predicts "
                                     f"{'TIR' if snell_tir else 'refraction'}")
        if tr["tir"]:
            diff = abs(tr["reflected"] - theta_i)  # law of reflection, chapter-formulas §11
            entry.update(traced="TIR", diff_rad=diff)
        else:
            diff = 0.0 if snell is None else abs(tr["traced"] - snell)
            entry.update(traced="refracted", traced_deg=math.degrees(tr["traced"]),
                         diff_rad=diff)
        if diff > tol:
            raise SimulationMismatch(f"{where}: traced angle differs from "
                                     f"{'reflection' if tr['tir'] else 'Snell'} by {diff:.3g} rad"
                                     f" (tolerance {tol:g})")
        if diff >= result.worst_rad:
            result.worst_rad, result.worst_row = diff, row
        result.rows.append(entry)
    return result
