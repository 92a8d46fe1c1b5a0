"""Smallest detected perturbation of the fourth round's rule-coverage checks
(docs/render-checks.md, "Rule coverage"): the bisection of
:mod:`benchmarks.render_reach_sensitivity` over this round's sweeps.

Usage::

    nice -n 10 python benchmarks/render_rule_sensitivity.py [--sweeps NAME,NAME]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.render_reach_sensitivity import _field, _fmt, smallest  # noqa: E402
from optics_checks.adapters import reference_perturbed as rp  # noqa: E402

#: name -> (check, perturbation text, δ -> implementation)
SWEEPS: dict[str, tuple[str, str, Callable[[float], object]]] = {
    "defaults_point_colour": ("render_light_defaults", "point colour default [1 − δ, 1, 1]",
                              lambda d: rp.LightDefaultColour("point", 1.0 - d)),
    "defaults_ambient_colour": ("render_light_defaults",
                                "ambient colour default [1 − δ, 1, 1]",
                                lambda d: rp.LightDefaultColour("ambient", 1.0 - d)),
    "defaults_sphere_colour": ("render_light_defaults", "sphere colour default [1 − δ, 1, 1]",
                               lambda d: rp.LightDefaultColour("sphere", 1.0 - d)),
    "eye_inner_index": ("render_eye_inner_solid", "every relative index × (1 + δ)",
                        lambda d: rp.EtaScaled(1.0 + d)),
    "tir_medium_index": ("render_tir_medium", "every relative index × (1 + δ)",
                         lambda d: rp.EtaScaled(1.0 + d)),
    "nested_nine_index": ("render_nested_nine", "every relative index × (1 + δ)",
                          lambda d: rp.EtaScaled(1.0 + d)),
    "remainder_filter_kt": ("render_grid_remainder", "kt × (1 − δ)",
                            _field("materials", "kt")),
    "remainder_light_colour": ("render_grid_remainder", "light colour × (1 − δ)",
                               _field("lights.tube", "color")),
    "pixel_tree_kr": ("render_pixel_tree", "kr × (1 − δ)", _field("materials", "kr")),
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweeps", default=",".join(SWEEPS), help="comma-separated sweep names")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.sweeps.split(",") if n.strip()]
    bad = [n for n in names if n not in SWEEPS]
    if bad:
        print(f"render_rule_sensitivity.py: unknown sweep {bad[0]!r} (known: "
              f"{', '.join(SWEEPS)})", file=sys.stderr)
        return 2
    print("| check | perturbation | smallest detected δ | largest passed δ |")
    print("|---|---|---|---|")
    for n in names:
        check, text, make = SWEEPS[n]
        passed, failed = smallest(check, make)
        print(f"| `{check}` | {text} | {_fmt(failed)} | {_fmt(passed)} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
