"""Write the synthetic example data sets shipped next to this script.

Run ``python optics_checks/lab/data/make_examples.py`` to regenerate them (the output
is deterministic). They are **synthetic**, made from known truth with Gaussian noise
(:mod:`optics_checks.lab.synthetic`), from one ``numpy.random.Generator`` seeded with
:data:`SEED`, drawn in the order below:

``snell_acrylic.csv``
    n = 1.49 (acrylic). 10 ``in`` rows, true incidence 5°, 10°, …, 50°; then 4 ``out``
    rows with a refracted ray (true incidence 10°, 20°, 30°, 40°) and 3 TIR rows (45°,
    50°, 60°; θc = 42.16°), refraction left empty. Each recorded angle = true angle +
    N(0, 0.5°²) reading error, rounded to 0.1°; both uncertainty columns say 0.5.
``critical_acrylic.csv``
    n = 1.49: 6 readings of θc = asin(1/1.49) = 42.155° + N(0, 0.5°²), rounded to 0.1°,
    ``critical_err_deg`` 0.5.
``mirrors_hinged.csv``
    No noise: hinge angles 90, 72 (bisector and 20° off it), 60, 50 (non-integer
    360/θ: 8 images on the bisector), 45, 40, 30 and 100 (object at 10°: 3 images), counts from
    the exact rule (docs/verification-methods.md §7), except row 6 (45°): counted 8 instead
    of 7, a deliberate miscount that the command flags.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from optics_checks.checks.mirrors import mirror_image_count
from optics_checks.lab.synthetic import critical_rows, csv_text, snell_rows

SEED = 20240908
N_ACRYLIC = 1.49
HERE = Path(__file__).resolve().parent

SNELL_COLUMNS = ["incidence_deg", "refraction_deg", "incidence_err_deg", "refraction_err_deg",
                 "direction"]

#: (hinge angle, object angle or None for the bisector); row 6 is miscounted (+1).
MIRRORS = [(90, None), (72, None), (72, 20), (60, None), (50, None), (45, None), (40, None),
           (30, None), (100, 10)]
MISCOUNTED_ROW = 6


def main() -> None:
    rng = np.random.default_rng(SEED)
    snell = snell_rows(N_ACRYLIC, range(5, 55, 5), rng, 0.5, 0.5, "in", 0.1)
    snell += snell_rows(N_ACRYLIC, [10, 20, 30, 40, 45, 50, 60], rng, 0.5, 0.5, "out", 0.1)
    (HERE / "snell_acrylic.csv").write_text(csv_text(SNELL_COLUMNS, snell), encoding="utf-8")

    crit = critical_rows(N_ACRYLIC, 6, rng, 0.5, 0.1)
    (HERE / "critical_acrylic.csv").write_text(
        csv_text(["critical_deg", "critical_err_deg"], crit), encoding="utf-8")

    rows = []
    for k, (theta, alpha) in enumerate(MIRRORS, start=1):
        a = theta / 2 if alpha is None else alpha
        count = mirror_image_count(theta, a) + (1 if k == MISCOUNTED_ROW else 0)
        rows.append({"angle_deg": theta, "images": count, "object_angle_deg": alpha})
    (HERE / "mirrors_hinged.csv").write_text(
        csv_text(["angle_deg", "images", "object_angle_deg"], rows), encoding="utf-8")


if __name__ == "__main__":
    main()
