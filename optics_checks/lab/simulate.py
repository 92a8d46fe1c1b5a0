"""The lab bench traced with the reference tracer.

The bench: a semicircular block, a :class:`~reference_tracer.shapes.HalfCylinder` of
index ``n`` and radius :data:`RADIUS`, axis along z through the origin, flat face in the
plane y = 0 with outward normal +y (the block is y ≤ 0). The ray box sends one ray
toward the centre of the flat face (the origin) in the xy plane, at the row's incidence
angle θi from the flat face's normal:

* ``in`` rows: from the air side (y > 0) onto the flat face, direction
  ``(sin θi, −cos θi, 0)``; the refracted ray then leaves through the curved face along a
  radius, undeviated;
* ``out`` rows: from outside the curved face, aimed at the centre, direction
  ``(sin θi, cos θi, 0)``: it enters along a radius (normal incidence, no deviation) and
  meets the flat face from inside, where it refracts out or is totally reflected.

:func:`reference_tracer.paths.trace_path` follows the ray; the traced refraction angle is
the angle between the direction leaving the flat face and the face's normal line. It is
compared with Snell's law (formula sheet §11) and must agree to :data:`SNELL_TOL` rad;
a TIR row must reflect, at the angle of incidence (law of reflection, §11).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from reference_tracer.paths import Segment, trace_path
from reference_tracer.scene import Scene, parse_scene

#: Radius of the block (cm, say; only ratios matter) and half its thickness.
RADIUS = 5.0
HALF_HEIGHT = 1.0

#: Largest accepted |traced − Snell| and curved-face deviation, radians.
SNELL_TOL = 1e-9

#: Incidence angles this close to 90° graze the flat face and are not traced (radians).
GRAZING = 1e-9


class SimulationMismatch(RuntimeError):
    """The tracer disagrees with Snell's law (a tracer bug, not bad data)."""


@dataclass
class SimulationResult:
    """Per-row traced angles and the worst disagreement with Snell's law."""

    n: float
    rows: list[dict] = field(default_factory=list)
    worst_rad: float = 0.0
    worst_row: int | None = None


def bench_scene(n: float) -> Scene:
    """The bench as an in-memory scene: one half-cylinder of index ``n`` in air."""
    return parse_scene({
        "camera": {"position": [0.0, 4.0 * RADIUS, 2.0 * RADIUS], "look_at": [0.0, 0.0, 0.0]},
        "image": {"width": 64, "height": 48, "max_depth": 8},
        "materials": {"acrylic": {"color": [0.9, 0.95, 1.0], "kt": 1.0, "ior": float(n),
                                  "kd": 0.0, "ka": 0.0, "ks": 0.0}},
        "objects": [{"shape": "half_cylinder", "base": [0.0, 0.0, -HALF_HEIGHT],
                     "top": [0.0, 0.0, HALF_HEIGHT], "radius": RADIUS,
                     "flat_normal": [0.0, 1.0, 0.0], "material": "acrylic"}],
    }, source="<lab bench>")


def _angle_to_normal(d: np.ndarray) -> float:
    """Angle between unit ``d`` and the flat face's normal line (the y axis), radians."""
    return math.atan2(math.hypot(d[0], d[2]), abs(d[1]))


def _deviation(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two unit vectors, accurate for small angles."""
    return math.atan2(float(np.linalg.norm(np.cross(a, b))), float(np.dot(a, b)))


def _flat_hit(path: list[Segment]) -> int | None:
    """Index of the segment that ends on the flat face's centre."""
    for k, s in enumerate(path):
        if s.point is not None and float(np.max(np.abs(s.point))) < 1e-9 * RADIUS:
            return k
    return None


def trace_row(scene: Scene, direction: str, theta_i: float) -> dict:
    """Trace one ray box ray; the traced angle (None under TIR) and the checks' numbers."""
    s, c = math.sin(theta_i), math.cos(theta_i)
    d = np.array([s, -c, 0.0]) if direction == "in" else np.array([s, c, 0.0])
    path = trace_path(scene, -3.0 * RADIUS * d, d)
    k = _flat_hit(path)
    if k is None or k + 1 >= len(path):
        raise SimulationMismatch(f"the traced ray missed the centre of the flat face "
                                 f"({direction}, incidence {math.degrees(theta_i):.6g} deg)")
    at_flat, after = path[k], path[k + 1]
    # every other surface is crossed along a radius: no deviation
    pairs = zip(path[:-1], path[1:], strict=True)
    curved = max((_deviation(a.direction, b.direction) for a, b in pairs if a is not at_flat),
                 default=0.0)
    incidence = _angle_to_normal(at_flat.direction)
    traced = None if at_flat.tir else _angle_to_normal(after.direction)
    reflected = _angle_to_normal(after.direction) if at_flat.tir else None
    return {"tir": at_flat.tir, "traced": traced, "reflected": reflected,
            "incidence": incidence, "curved_deviation": curved, "segments": len(path),
            "n1": at_flat.n1, "n2": at_flat.n2}


def simulate(rows, n: float) -> SimulationResult:
    """Trace every row and compare with Snell's law.

    Parameters
    ----------
    rows : iterable of (int, str, float, float or None)
        ``(row, direction, theta_i, measured theta_r or None)``, radians.
    n : float
        Index of the block.

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationMismatch
        ``|traced − Snell| > SNELL_TOL``, a TIR disagreement, or a deviation at the
        curved face.
    """
    scene = bench_scene(n)
    result = SimulationResult(n)
    for row, direction, theta_i, measured in rows:
        entry = {"row": row, "direction": direction, "incidence_deg": math.degrees(theta_i),
                 "measured_deg": None if measured is None else math.degrees(measured),
                 "snell_deg": None, "traced": None, "traced_deg": None, "diff_rad": None}
        if theta_i > math.pi / 2 - GRAZING:
            entry["traced"] = "grazing: not traced"
            result.rows.append(entry)
            continue
        # Snell's law, formula sheet §11
        sin_r = math.sin(theta_i) / n if direction == "in" else n * math.sin(theta_i)
        snell_tir = sin_r > 1.0
        snell = None if snell_tir else math.asin(sin_r)
        entry["snell_deg"] = None if snell is None else math.degrees(snell)
        tr = trace_row(scene, direction, theta_i)
        where = f"row {row} ({direction}, incidence {math.degrees(theta_i):.6g} deg, n = {n:.9g})"
        if tr["curved_deviation"] > SNELL_TOL:
            raise SimulationMismatch(f"{where}: the ray deviated by {tr['curved_deviation']:.3g}"
                                     f" rad at the curved face (expected radial, none)")
        if abs(tr["incidence"] - theta_i) > SNELL_TOL:
            raise SimulationMismatch(f"{where}: traced incidence differs by "
                                     f"{tr['incidence'] - theta_i:.3g} rad")
        near_critical = abs(sin_r - 1.0) < 1e-12
        if tr["tir"] != snell_tir and not near_critical:
            did = "reflected" if tr["tir"] else "refracted"
            raise SimulationMismatch(f"{where}: the tracer {did} but Snell's law predicts "
                                     f"{'TIR' if snell_tir else 'refraction'}")
        if tr["tir"]:
            diff = abs(tr["reflected"] - theta_i)  # law of reflection, §11
            entry.update(traced="TIR", diff_rad=diff)
        else:
            diff = 0.0 if snell is None else abs(tr["traced"] - snell)
            entry.update(traced="refracted", traced_deg=math.degrees(tr["traced"]),
                         diff_rad=diff)
        if diff > SNELL_TOL:
            raise SimulationMismatch(f"{where}: traced angle differs from "
                                     f"{'reflection' if tr['tir'] else 'Snell'} by {diff:.3g} rad"
                                     f" (tolerance {SNELL_TOL:g})")
        if diff >= result.worst_rad:
            result.worst_rad, result.worst_row = diff, row
        result.rows.append(entry)
    return result
