"""Smallest detected perturbation of the image-output and reach checks (docs/render-checks.md).

Each sweep is a wrong implementation parametrised by an amount δ (an encoder of
:class:`optics_checks.controls.WrongEncoding`, or a perturbed reference renderer of
:mod:`optics_checks.adapters.reference_perturbed`) and the one check meant to catch it;
the amount is bisected on a log scale between a passing and a failing one, to a factor
2^¼ (the check's verdict is assumed monotonic in δ, as each sweep is built to be).

Usage::

    nice -n 10 python benchmarks/render_reach_sensitivity.py [--sweeps NAME,NAME]
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from optics_checks import controls, run_checks  # noqa: E402
from optics_checks.adapters import reference_perturbed as rp  # noqa: E402
from optics_checks.files import srgb  # noqa: E402


def _encoder(**rule) -> object:
    return type("Swept", (controls.WrongEncoding,), rule)()


def _srgb_exponent(delta: float) -> Callable:
    def curve(v):
        v = np.maximum(v, 0.0)
        return np.where(v <= 0.0031308, 12.92 * v,
                        1.055 * np.power(v, 1.0 / (2.4 * (1.0 + delta))) - 0.055)
    return staticmethod(curve)


def _field(section: str, key: str) -> Callable[[float], object]:
    """δ -> the reference reading ``section.key`` wrong by δ (``FieldPerturbed``: a number
    or colour × (1 − δ), a point or direction moved by δ·max(|v|, 1))."""
    return lambda d: rp.FieldPerturbed(section, key, d)


#: name -> (check, perturbation text, δ -> implementation)
SWEEPS: dict[str, tuple[str, str, Callable[[float], object]]] = {
    "png_gamma": ("render_png_encoding", "16-bit file holds x^(1/(1 + δ))",
                  lambda d: _encoder(curve=staticmethod(
                      lambda v, d=d: np.power(np.maximum(v, 0.0), 1.0 / (1.0 + d))))),
    "png_scale": ("render_png_encoding", "codes x·65535·(1 + δ)",
                  lambda d: _encoder(scale=1.0 + d)),
    "png_rounding": ("render_png_encoding", "floor(x·65535 + ½ − δ)",
                     lambda d: _encoder(offset=0.5 - d)),
    "preview_exponent": ("render_preview_encoding", "sRGB exponent 2.4·(1 + δ)",
                         lambda d: _encoder(output="preview", curve=_srgb_exponent(d))),
    "preview_scale": ("render_preview_encoding", "codes sRGB(x)·255·(1 + δ)",
                      lambda d: _encoder(output="preview", scale=1.0 + d,
                                         curve=staticmethod(srgb))),
    "camera_medium_index": ("render_camera_in_glass", "every relative index × (1 + δ)",
                            lambda d: rp.EtaScaled(1.0 + d)),
    "overlap_index": ("render_media_overlap", "every relative index × (1 + δ)",
                      lambda d: rp.EtaScaled(1.0 + d)),
    "generations_kr": ("render_generations", "kr × (1 − δ)",
                       _field("materials", "kr")),
    "generations_ka": ("render_generations", "ka × (1 − δ)",
                       _field("materials", "ka")),
    "grid_filter_kt": ("render_grid_light", "kt × (1 − δ)",
                       _field("materials", "kt")),
    "grid_axis1": ("render_grid_light", "window axis1 moved by δ·max(|axis1|, 1)",
                   _field("lights.window", "axis1")),
    "grid_light_colour": ("render_grid_light", "light colour × (1 − δ)",
                          _field("lights.window", "color")),
    "tangent_grid_colour": ("render_grid_tangent", "grid light colour × (1 − δ)",
                            _field("lights.window", "color")),
    "tangent_sphere_colour": ("render_grid_tangent", "sphere light colour × (1 − δ)",
                              _field("lights.sphere", "color")),
    "spot_default_tightness": ("render_spot_cone", "tightness default 0 → δ",
                               lambda d: rp.SpotDefaultTightness(d)),
    "tree_kr": ("render_branching_tree", "kr × (1 − δ)",
                _field("materials", "kr")),
    "tree_kt": ("render_branching_tree", "kt × (1 − δ)",
                _field("materials", "kt")),
    # the fourth round's rule-coverage checks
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
    # the held-out 40's live rules (fifth round)
    "background_row_bg": ("render_background_row", "δ × background added to hit rays",
                          lambda d: rp.BackgroundOnHits(d)),
    "background_row_near_colour": ("render_background_row", "point colour × (1 − δ)",
                                   _field("lights.point", "color")),
    "background_row_grid_colour": ("render_background_row", "1 × 4 grid colour × (1 − δ)",
                                   _field("lights.window", "color")),
    # the random-scene oracle (sixth round): fields of every scene it draws
    "oracle_kd": ("render_oracle", "kd × (1 − δ)", _field("materials", "kd")),
    "oracle_kt": ("render_oracle", "kt × (1 − δ)", _field("materials", "kt")),
    "oracle_ior": ("render_oracle", "ior × (1 + δ)", _field("materials", "ior")),
    "oracle_n": ("render_oracle", "shininess n × (1 − δ)", _field("materials", "n")),
    "oracle_spot_angle": ("render_oracle", "chapter spot angle × (1 − δ)",
                          _field("lights.spot", "angle")),
    "oracle_window_colour": ("render_oracle", "window grid colour × (1 − δ)",
                             _field("lights.window", "color")),
    # eighth round: the class scenes and the Fibonacci fit
    "oracle_unseen_tir": ("render_oracle", "TIR weight δ where no hit of a generation transmits",
                          lambda d: rp.TirWeightWithoutTransmission(d)),
    "area_fibonacci_ratio": ("render_area_light", "Fibonacci ratio φ × (1 + δ)",
                             lambda d: rp.FibonacciRatioScaled(d)),
}


def fails(check: str, impl: object) -> bool:
    (r,) = run_checks(impl, [check])
    return not r.ok


def smallest(check: str, make: Callable[[float], object], lo: float = 1e-9,
             hi: float = 1.0) -> tuple[float | None, float | None]:
    """(largest passed, smallest failed) amounts, a factor 2^¼ apart (None: not bracketed)."""
    if not fails(check, make(hi)):
        return hi, None
    if fails(check, make(lo)):
        return None, lo
    while math.log2(hi / lo) > 0.25:
        mid = math.sqrt(lo * hi)
        if fails(check, make(mid)):
            hi = mid
        else:
            lo = mid
    return lo, hi


def _fmt(x: float | None) -> str:
    return "—" if x is None else f"{x:.2g}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweeps", default=",".join(SWEEPS), help="comma-separated sweep names")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.sweeps.split(",") if n.strip()]
    bad = [n for n in names if n not in SWEEPS]
    if bad:
        print(f"render_reach_sensitivity.py: unknown sweep {bad[0]!r} (known: "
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
