"""The catalogue of hard numerical cases, as data: one :class:`Case` per named case.

Inputs are literal numbers (or explicit float64 formulas of a few literals, evaluated
once at import). Every case states why it is hard, where it comes from, the quantity
measured and its bound in terms of the unit roundoff ``u`` of the implementation's
declared dtype and the case's condition number. Sources are the issue threads and papers
of docs/verification-methods.md §2–§4. The generated families (self-intersection) are
described here and drawn in :mod:`optics_checks.stability.spawned`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..shapes import ORACLES


@dataclasses.dataclass(frozen=True)
class Case:
    """One named hard case.

    Attributes
    ----------
    id : str
        Kebab-case name, unique over the catalogue.
    family : str
        Family (one check per family): ``quadratic``, ``sphere``, ``refraction``,
        ``fresnel``, ``vectors``, ``cylinder_cone``, ``torus``, ``quartic``,
        ``self_intersection``; ``robustness`` holds inputs outside the protocol's domain
        (opt-in check ``robustness_refraction``).
    why : str
        One line: why the case is hard.
    source : str
        Paper or bug thread the case comes from.
    quantity : str
        What is measured.
    bound : str
        The bound, as a formula in ``u`` and the case's conditioning.
    data : dict
        The inputs (literal numbers), plus case options (see the family evaluators).
    """

    id: str
    family: str
    why: str
    source: str
    quantity: str
    bound: str
    data: dict[str, Any]


def _unit(v) -> list[float]:
    v = np.asarray(v, dtype=np.float64)
    return (v / np.linalg.norm(v)).tolist()


def _at_angle(theta: float, n=(0.0, 0.6, 0.8), tangent=(1.0, 0.0, 0.0)) -> list[float]:
    """Unit direction toward a surface of normal ``n`` at incidence ``theta`` (float64)."""
    n, tg = np.asarray(n), np.asarray(tangent)
    return _unit(math.sin(theta) * tg - math.cos(theta) * n)


_QUAD = "relative error of each real root"
_QUAD_BOUND = ("ρ₁/|x| per simple root, ρ₁ = C·u·Σ|a_k||x|^k/|p'(x)| (Wilkinson); a cluster of "
               "m roots within ρ: ρ_m = (C·u·Σ|a_k||x̄|^k/|p^(m)(x̄)/m!|)^(1/m); C = 32")
_HIT = "|t − t*| of the nearest hit t > 0 (a wrong hit/miss is an infinite error)"
_HIT_BOUND = ("C·u·(t* + X)·κ, C = 16, X the position scale of the ray, κ = 1 + 1/|cos| at the "
              "hit (sensitivity of t to a perpendicular displacement); hit or miss is free only "
              "within C·u·X of tangency")
_REFR = "max |t − t*| of the transmitted direction, and the TIR flag"
_REFR_BOUND = ("C·u·(1 + η + (1 + η²)/cos θt), C = 16 (≡ relative error of cos θt ≤ "
               "C·u·(1+η²)/cos²θt); the TIR flag is free within |k| ≤ 8u(1 + η²), "
               "k = 1 − η² sin²θi")
_FRES = "|R − R*|"
_FRES_BOUND = ("C·u·(1 + |∂R/∂cos θt|·(1 + η²)/max(cos θt, √u)), C = 32 (checks.energy."
               "fresnel_bound)")
_NORM = "max component error of v/|v|"
_NORM_BOUND = "C·u, C = 8 (well conditioned: normalising is exact up to a few roundings)"

#: Position of the critical angle of η = 1.5 (glass to air).
_TC = math.asin(1 / 1.5)

CASES: tuple[Case, ...] = (
    # --- quadratic solver (solve_quadratic) -------------------------------------------
    Case("quadratic-small-root-2e4", "quadratic",
         "naive (−b ± √Δ)/2a cancels for the small root: relative error 8.6e-9 in float64, "
         "exactly 0 in float32",
         "Numerical Recipes §5.6; pbrt-v4 Quadratic; docs/verification-methods.md §0",
         _QUAD, _QUAD_BOUND, {"coeffs": [1.0, -2e4, 1.0]}),
    Case("quadratic-b-zero", "quadratic",
         "b = 0 with a sign() returning 0 gives q = 0 and the root c/q = inf",
         "arborx/ArborX PR #461", _QUAD, _QUAD_BOUND, {"coeffs": [1.0, 0.0, -4.0]}),
    Case("quadratic-huge-b-1e10", "quadratic",
         "|b| ≫ |ac|: the naive small root −1e-10 evaluates to exactly 0",
         "docs/verification-methods.md §4 row 5 (|b| ≫ |ac|)", _QUAD, _QUAD_BOUND,
         {"coeffs": [1.0, 1e10, 1.0]}),
    Case("quadratic-double-root", "quadratic",
         "Δ = 0 exactly: a double root must not be lost to a strict Δ > 0 test",
         "docs/verification-methods.md §4 row 5 (disc = 0)", _QUAD, _QUAD_BOUND,
         {"coeffs": [1.0, -2.0, 1.0]}),
    Case("quadratic-double-zero", "quadratic",
         "b = c = 0: the double root 0, where q = 0 and c/q is 0/0; a solver must report 0 "
         "(once or twice: a double root may be reported 1..2 times) and no other root",
         "docs/verification-methods.md §4 row 5 (disc = 0)", _QUAD, _QUAD_BOUND,
         {"coeffs": [1.0, 0.0, 0.0]}),
    # near-double roots at |b| ~ 1e-3..1e-2: (b/2)² − c cancels to 1e-13 of (b/2)², so the
    # discriminant needs its compensation (the error terms of both products); found by
    # the eighth stop's mutation triage (benchmarks/mutation_sizes.py triage-roots)
    *(Case(f"quadratic-near-double-{k}", "quadratic",
           "a near-double root, (b/2)² − c ≈ 1e-13·(b/2)²: an uncompensated or "
           "wrongly compensated discriminant moves both roots far outside the backward "
           "bound", "docs/verification-methods.md §4 row 5 (disc = 0)", _QUAD, _QUAD_BOUND,
           {"coeffs": coeffs})
      for k, coeffs in enumerate(([1.0, -0.015145602316630051, 5.734731738337739e-05],
                                  [1.0, -0.006516643388554482, 1.0616660263397709e-05],
                                  [1.0, -0.0013806186918244997, 4.7652699305379823e-07]))),
    # --- sphere intersection (intersect) ------------------------------------------------
    Case("sphere-far-small-1e7", "sphere",
         "r = 0.1 seen from 1e7: the naive discriminant b² − c is exactly 0 even in float64",
         "ziotom78/pytracer #22 / PR #23; mmp/pbrt-v3 #265; RTG ch. 7",
         _HIT, _HIT_BOUND + "; X = r (an axis-aligned ray: the plane shift is exact)",
         {"shape": {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.1},
          "o": [-1e7, 0.095, 0.0], "d": [1.0, 0.0, 0.0], "x_scale": "object"}),
    Case("sphere-far-oblique-1e5", "sphere",
         "a unit sphere 1e5 away along a generic direction: b² and c are 1e10, the "
         "answer lives in their difference",
         "mitsuba3 #61; appleseed #1049", _HIT, _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "sphere", "center": [3.0, -2.0, 1.0], "radius": 1.0},
          "o": (np.array([3.0, -2.0, 1.0]) - 1e5 * np.array(_unit([2, 3, 6]))
                + 0.5 * np.array(_unit([3, -2, 0]))).tolist(),
          "d": _unit([2, 3, 6])}),
    Case("sphere-from-centre-b-zero", "sphere",
         "a ray from the centre has b = o·d = 0: a sign(0) = 0 quadratic returns inf/NaN",
         "arborx/ArborX PR #461 (through the geometry)", _HIT, _HIT_BOUND + "; X = r",
         {"shape": {"shape": "sphere", "center": [1.0, 2.0, 3.0], "radius": 2.0},
          "o": [1.0, 2.0, 3.0], "d": _unit([1, -2, 2]), "x_scale": "object"}),
    Case("sphere-limb-graze-1e-6", "sphere",
         "impact parameter h = r(1 − 1e-6): a near-double root, t is √-sensitive to h",
         "RTG ch. 7 (Haines et al.); ANARI-SDK PR #362 sphere_tangent", _HIT,
         _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0},
          "o": [-10.0, 1.0 - 1e-6, 0.0], "d": [1.0, 0.0, 0.0]}),
    Case("sphere-limb-graze-1e-12", "sphere",
         "h = r(1 − 1e-12): r² − h² = 2e-12 must come from (r − h)(r + h), not b² − c",
         "RTG ch. 7; pbrt-v4 Sphere::BasicIntersect", _HIT, _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0},
          "o": [-10.0, 1.0 - 1e-12, 0.0], "d": [1.0, 0.0, 0.0]}),
    Case("sphere-limb-miss-1e-8", "sphere",
         "h = r(1 + 1e-8) must miss: a tolerant discriminant test reports a phantom hit",
         "POV-Ray sphere EPSILON (docs/verification-methods.md §3.3)", _HIT,
         _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0},
          "o": [-10.0, 1.0 + 1e-8, 0.0], "d": [1.0, 0.0, 0.0]}),
    # --- refraction (refract) ----------------------------------------------------------
    *(Case(f"refract-critical-{side}-{tag}", "refraction",
           f"θc {'−' if side == 'minus' else '+'} {tag} rad inside glass: cos θt = √k with "
           f"k ≈ {'' if side == 'minus' else '−'}2.2·{tag}; relative error of cos θt grows "
           "like u/cos²θt" + ("" if side == "minus" else " (TIR required)"),
           "docs/verification-methods.md §4 row 6 and the float32 table there (false TIR at "
           "1e-9); RTIOW #559/#732", _REFR, _REFR_BOUND,
           {"d": _at_angle(_TC + (-off if side == "minus" else off)),
            "n": [0.0, 0.6, 0.8], "eta": 1.5})
      for side in ("minus", "plus") for tag, off in (("1e-6", 1e-6), ("1e-9", 1e-9))),
    Case("refract-grazing-1e-8", "refraction",
         "θi = 90° − 1e-8 from air into glass: cos θi ≈ 1e-8, θt at the critical angle",
         "docs/verification-methods.md §4 row 6; glm PR #1452", _REFR, _REFR_BOUND,
         {"d": _at_angle(math.pi / 2 - 1e-8), "n": [0.0, 0.6, 0.8], "eta": 1 / 1.5}),
    Case("refract-grazing-exact", "refraction",
         "d exactly tangent (cos θi = 0) from the less dense side: must transmit at θc, "
         "not report TIR or NaN", "optics_checks tir_critical_angle; Bifrost3D PR #40",
         _REFR, _REFR_BOUND, {"d": [1.0, 0.0, 0.0], "n": [0.0, 0.0, 1.0], "eta": 1 / 1.5}),
    Case("refract-eta-one", "refraction",
         "η = 1 (index matched): t must equal d to rounding, at any angle",
         "Mitsuba 3 test_fresnel η = 1; docs/verification-methods.md §1.4", _REFR, _REFR_BOUND,
         {"d": _at_angle(1.2), "n": [0.0, 0.6, 0.8], "eta": 1.0}),
    Case("refract-eta-large-100", "refraction",
         "η = 100: terms of size η² = 1e4 cancel to give k = 0.75",
         "docs/verification-methods.md §4 row 6 (extreme η)", _REFR, _REFR_BOUND,
         {"d": _at_angle(math.asin(0.005)), "n": [0.0, 0.6, 0.8], "eta": 100.0}),
    Case("refract-eta-small-0.01", "refraction",
         "η = 0.01 at 80°: the transmitted ray hugs the normal, t ≈ −n + 0.01·d⊥",
         "docs/verification-methods.md §4 row 6 (extreme η)", _REFR, _REFR_BOUND,
         {"d": _at_angle(math.radians(80)), "n": [0.0, 0.6, 0.8], "eta": 0.01}),
    Case("refract-normal-incidence", "refraction",
         "d = −n exactly: sin θi = 0, t = −n exactly for every η (no 0/0 in a tangent frame)",
         "pbrt-v4 bsdfs_test; Mitsuba test_dielectric", _REFR, _REFR_BOUND,
         {"d": [0.0, -0.6, -0.8], "n": [0.0, 0.6, 0.8], "eta": 1.5}),
    Case("refract-normal-wrong-side", "robustness",
         "n on the transmitted side (d·n > 0): the physical answer uses the face-forwarded "
         "normal; a formula that trusts the sign bends the ray the wrong way",
         "pbrt-v4 Refract (flips n when cos θi < 0); RTIOW #713", _REFR,
         _REFR_BOUND + "; η stays n_i/n_t (the protocol's definition), n is face-forwarded",
         {"d": _at_angle(0.6), "n": [0.0, -0.6, -0.8], "eta": 1 / 1.33}),
    # --- Fresnel (fresnel) ---------------------------------------------------------------
    Case("fresnel-grazing-exact", "fresnel",
         "cos θi = 0 from air: R → 1, but r_s, r_p are 0/0-prone formulas there",
         "Mitsuba fresnel.h special case; TransferMatrix.jl #44", _FRES, _FRES_BOUND,
         {"cos_i": 0.0, "eta": 1 / 1.5}),
    Case("fresnel-grazing-1e-8", "fresnel",
         "cos θi = 1e-8: R = 1 − O(1e-8), the slope ∂R/∂cos θi is large",
         "docs/verification-methods.md §4 row 7", _FRES, _FRES_BOUND,
         {"cos_i": 1e-8, "eta": 1 / 1.5}),
    Case("fresnel-tiny-cos-1e-300", "fresnel",
         "cos θi = 1e-300: products like η·cos θi underflow toward subnormals",
         "docs/verification-methods.md §4 row 7 (cos θi = 1e−300)", _FRES, _FRES_BOUND,
         {"cos_i": 1e-300, "eta": 1 / 1.5}),
    Case("fresnel-eta-one-grazing", "fresnel",
         "η = 1 and cos θi = 0: R is 0/0, genuinely ambiguous — reference and Mitsuba 0, "
         "pbrt 1; either is accepted here and only here",
         "pbrt-v4 FrDielectric(0, 1) = 1; Mitsuba fresnel.h; docs/verification-methods.md §0",
         _FRES, _FRES_BOUND + "; accepted values {0, 1}",
         {"cos_i": 0.0, "eta": 1.0, "accept": [0.0, 1.0]}),
    Case("fresnel-eta-one", "fresnel",
         "η = 1 at 60°: no interface, R = 0 exactly (an implementation special-casing "
         "grazing must not leak here)", "Mitsuba 3 test_fresnel (η = 1 → F ≡ 0)",
         _FRES, _FRES_BOUND, {"cos_i": 0.5, "eta": 1.0}),
    Case("fresnel-eta-near-one", "fresnel",
         "η = 1 + 1e-12: R ≈ 1e-25, computed from differences of nearly equal terms",
         "docs/verification-methods.md §4 row 7 (η = 1 ± 1e−12)", _FRES, _FRES_BOUND,
         {"cos_i": 0.5, "eta": 1.0 + 1e-12}),
    Case("fresnel-critical-minus-1e-9", "fresnel",
         "1e-9 rad below the critical angle: R → 1 like √k, continuity into TIR",
         "docs/verification-methods.md §4 row 6(e) (F continuous → 1); yocto-gl #452",
         _FRES, _FRES_BOUND, {"cos_i": math.cos(_TC - 1e-9), "eta": 1.5}),
    # --- vectors (normalize) -------------------------------------------------------------
    Case("normalize-tiny", "vectors",
         "components 1e-200 (float32: 1e-25): |v|² underflows to 0 and v/|v| is inf/NaN",
         "KhronosGroup/WebGL #3697; greggman/wgpu-matrix #38; "
         "docs/verification-methods.md §4 row 8",
         _NORM, _NORM_BOUND,
         {"v": {"float64": [1e-200, -2e-200, 2e-200], "float32": [1e-25, -2e-25, 2e-25]}}),
    Case("normalize-huge", "vectors",
         "components 1e200 (float32: 1e30): |v|² overflows to inf and v/|v| is 0",
         "docs/verification-methods.md §4 row 8 (float32 normalize(v, v, v) at 1e20 gives 0)",
         _NORM, _NORM_BOUND,
         {"v": {"float64": [1e200, 2e200, -2e200], "float32": [1e30, 2e30, -2e30]}}),
    Case("normalize-subnormal", "vectors",
         "subnormal components (3, 4, 0)·min_subnormal: only a scaled norm gets (0.6, 0.8, 0)",
         "docs/verification-methods.md §4 row 8 (components to 1e−45)", _NORM, _NORM_BOUND,
         {"v": {"float64": [3 * 5e-324, 4 * 5e-324, 0.0],
                "float32": [3 * 1.401298464324817e-45, 4 * 1.401298464324817e-45, 0.0]}}),
    Case("normalize-subnormal-diagonal", "vectors",
         "equal subnormal components (1, 1, 1)·min_subnormal: |v| rounds to 2·min_subnormal, "
         "so v/|v| is (0.5, 0.5, 0.5); only the components scaled first give 1/√3",
         "docs/verification-methods.md §4 row 8 (components to 1e−45)", _NORM, _NORM_BOUND,
         {"v": {"float64": [5e-324, 5e-324, 5e-324],
                "float32": [1.401298464324817e-45] * 3}}),
    Case("normalize-subnormal-pair", "vectors",
         "two equal subnormal components (1, −1, 0)·min_subnormal: |v| rounds to "
         "min_subnormal itself, so v/|v| is (1, −1, 0), √2 long",
         "docs/verification-methods.md §4 row 8 (components to 1e−45)", _NORM, _NORM_BOUND,
         {"v": {"float64": [5e-324, -5e-324, 0.0],
                "float32": [1.401298464324817e-45, -1.401298464324817e-45, 0.0]}}),
    Case("normalize-largest-finite", "vectors",
         "every component the largest finite float: |v|² and even max|v_i|·√3 overflow",
         "docs/verification-methods.md §4 row 8 (components to 3e38)", _NORM, _NORM_BOUND,
         {"v": {"float64": [1.7976931348623157e308] * 3,
                "float32": [3.4028234663852886e38] * 3}}),
    Case("normalize-largest-finite-negative", "vectors",
         "every component negative and near the largest finite float: |v| itself overflows, "
         "and a rescale by the largest signed component (not magnitude) reverses the vector",
         "docs/verification-methods.md §4 row 8 (components to 3e38)", _NORM, _NORM_BOUND,
         {"v": {"float64": [-1.7976931348623157e308, -1e308, -1.5e308],
                "float32": [-3.4028234663852886e38, -2e38, -3e38]}}),
    Case("normalize-tiny-negative", "vectors",
         "every component negative and tiny (1e-200; float32: 1e-25): |v|² underflows, "
         "and a rescale by the largest signed component (negative, so no rescale) leaves "
         "v itself, 1e-200 long",
         "docs/verification-methods.md §4 row 8", _NORM, _NORM_BOUND,
         {"v": {"float64": [-1e-200, -2e-200, -2e-200], "float32": [-1e-25, -2e-25, -2e-25]}}),
    # --- cylinders and cones (intersect) -------------------------------------------------
    Case("cylinder-axis-view", "cylinder_cone",
         "a ray exactly along the axis: A = |d⊥|² = 0, the wall quadratic divides by 0",
         "NVIDIA/VisRTX #73; mccode-dev/McCode #986; ANARI-SDK PR #362 cylinder_axis_view",
         _HIT, _HIT_BOUND + "; X = |o − base|",
         {"shape": {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [0.0, 0.0, 2.0],
                    "radius": 0.5}, "o": [0.1, 0.2, -5.0], "d": [0.0, 0.0, 1.0]}),
    Case("cylinder-axis-inside", "cylinder_cone",
         "axis-parallel ray from inside the solid: must exit through the cap, not NaN",
         "ANARI-SDK PR #362 cylinder_interior; celeritas PR #627", _HIT, _HIT_BOUND,
         {"shape": {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [0.0, 0.0, 2.0],
                    "radius": 0.5}, "o": [0.1, 0.2, 1.0], "d": [0.0, 0.0, 1.0]}),
    Case("cylinder-near-axis-1e-12", "cylinder_cone",
         "1e-12 rad from the axis: A = 1e-24, the wall roots are at ±1e12 and q/A overflows",
         "celeritas-project/celeritas PR #627; docs/verification-methods.md §4 row 11", _HIT,
         _HIT_BOUND, {"shape": {"shape": "cylinder", "base": [0.0, 0.0, 0.0],
                                "top": [0.0, 0.0, 2.0], "radius": 0.5},
                      "o": [0.1, 0.2, 1.0], "d": _unit([1e-12, 0.0, 1.0])}),
    Case("cylinder-cap-rim", "cylinder_cone",
         "aimed exactly at the rim circle: wall and cap roots coincide, one may be dropped "
         "or the rim counted twice", "VisRTX PR #334 (rim never over-counts); "
                                     "docs/verification-methods.md §4 row 11", _HIT, _HIT_BOUND,
         {"shape": {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [0.0, 0.0, 2.0],
                    "radius": 0.5}, "o": [3.5, 0.0, 5.0], "d": _unit([-1.0, 0.0, -1.0])}),
    Case("cylinder-perpendicular", "cylinder_cone",
         "a ray perpendicular to the axis: d·â = 0, a slab test divides 0 by 0",
         "RenderKit/ospray #302", _HIT, _HIT_BOUND,
         {"shape": {"shape": "cylinder", "base": [0.0, 0.0, 0.0], "top": [0.0, 0.0, 2.0],
                    "radius": 0.5}, "o": [-5.0, 0.3, 1.0], "d": [1.0, 0.0, 0.0]}),
    Case("cone-apex-axis-view", "cylinder_cone",
         "along the axis into the apex: w = o × d = 0, a double root at the singular point",
         "ANARI-SDK PR #362 cone_apex_view; VisRTX #333", _HIT,
         _HIT_BOUND + "; κ = 1 + 1/k at the apex (k = r/H)",
         {"shape": {"shape": "cone", "base": [0.0, 0.0, 0.0], "apex": [0.0, 0.0, 2.0],
                    "radius": 1.0}, "o": [0.0, 0.0, 5.0], "d": [0.0, 0.0, -1.0],
          "kappa": 3.0}),
    Case("cone-apex-oblique", "cylinder_cone",
         "through the apex at 10° to the axis from outside: the first hit is the apex itself",
         "ANARI-SDK PR #362 (apex singularity + near-parallel flank rays); raysect #8", _HIT,
         _HIT_BOUND + "; κ = 1 + 1/sin(angle to the nearest generator) ≤ 5",
         {"shape": {"shape": "cone", "base": [0.0, 0.0, 0.0], "apex": [0.0, 0.0, 2.0],
                    "radius": 1.0},
          "o": (np.array([0.0, 0.0, 2.0]) - 3.0 * np.array(
              [math.sin(math.radians(10)), 0.0, -math.cos(math.radians(10))])).tolist(),
          "d": [math.sin(math.radians(10)), 0.0, -math.cos(math.radians(10))],
          "kappa": 5.0}),
    Case("cone-parallel-generator", "cylinder_cone",
         "parallel to a generator line: A = 0, only the linear root exists",
         "docs/verification-methods.md §4 row 12; ANARI-SDK PR #362", _HIT, _HIT_BOUND,
         {"shape": {"shape": "cone", "base": [0.0, 0.0, 0.0], "apex": [0.0, 0.0, 2.0],
                    "radius": 1.0}, "o": [-0.6, 0.0, 3.0], "d": _unit([0.5, 0.0, -1.0])}),
    Case("cone-base-rim", "cylinder_cone",
         "through the base rim: wall and cap meet at an edge", "VisRTX PR #334", _HIT,
         _HIT_BOUND,
         {"shape": {"shape": "cone", "base": [0.0, 0.0, 0.0], "apex": [0.0, 0.0, 2.0],
                    "radius": 1.0}, "o": [3.0, 0.0, -2.0], "d": _unit([-1.0, 0.0, 1.0])}),
    Case("cone-base-axis-view", "cylinder_cone",
         "along the axis from below the base: axis-parallel, hits the cap at its centre",
         "ANARI-SDK PR #362 cone_axis_view", _HIT, _HIT_BOUND,
         {"shape": {"shape": "cone", "base": [0.0, 0.0, 0.0], "apex": [0.0, 0.0, 2.0],
                    "radius": 1.0}, "o": [0.0, 0.0, -3.0], "d": [0.0, 0.0, 1.0]}),
    # --- torus (intersect) ---------------------------------------------------------------
    *(Case(f"torus-far-{tag}", "torus",
           f"through the tube from {tag} away: quartic coefficients scale like D⁴; a textbook "
           f"solver has t errors of 1e-5..1e-2 at 1e3 and finds 0 of 4 roots at 1e5",
           "docs/verification-methods.md §3.2, §3.4; POV-Ray torus.cpp (move closer)", _HIT,
           _HIT_BOUND + "; X = |o − c|",
           {"shape": {"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
                      "major_radius": 1.0, "minor_radius": 0.25},
            "o": [-dist, -0.07, 0.1], "d": _unit([dist, 0.07, 0.0])})
      for tag, dist in (("1e3", 1e3), ("1e5", 1e5))),
    *(Case(f"torus-inner-tangent-{tag}", "torus",
           f"inside the tube toward the inner equator, {tag} from tangent: the exit is one of "
           f"two roots ±√(2(R − r)δ) merging as δ → 0 (a near-double root)",
           "docs/verification-methods.md §3.2(2), §3.4 (2 of 4 roots found at δ = 1e-8)", _HIT,
           _HIT_BOUND,
           {"shape": {"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
                      "major_radius": 1.0, "minor_radius": 0.25},
            "o": [0.75 - delta, -0.8, 0.0], "d": [0.0, 1.0, 0.0]})
      for tag, delta in (("1e-6", 1e-6), ("1e-8", 1e-8))),
    Case("torus-axis-through-hole", "torus",
         "along the axis through the hole from 1e3: a biquadratic with no real root (miss)",
         "docs/verification-methods.md §3.2(4) (symmetric rays)", _HIT, _HIT_BOUND,
         {"shape": {"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
                    "major_radius": 1.0, "minor_radius": 0.25},
          "o": [0.0, 0.0, -1e3], "d": [0.0, 0.0, 1.0]}),
    Case("torus-equator-through-centre", "torus",
         "in the equatorial plane through the centre from 1e3: odd coefficients vanish "
         "(biquadratic), four real roots ±(R ± r)", "docs/verification-methods.md §3.2(4)", _HIT,
         _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
                    "major_radius": 1.0, "minor_radius": 0.25},
          "o": [-1e3, 0.0, 0.0], "d": [1.0, 0.0, 0.0]}),
    Case("torus-graze-top-1e-6", "torus",
         "over the top of the tube at z = r − 1e-6 from 1e3: a near-double root 1e3 away",
         "docs/verification-methods.md §3.4 (graze top, 2.1e-4 naive error)", _HIT,
         _HIT_BOUND + "; X = |o − c|",
         {"shape": {"shape": "torus", "center": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
                    "major_radius": 1.0, "minor_radius": 0.25},
          "o": [-1e3, 0.0, 0.25 - 1e-6], "d": [1.0, 0.0, 0.0]}),
)

#: The 24 hard quartics of Algorithm 1010 (Orellana & De Michele 2020, Table 1, from
#: cridemichel/quarticpp accuracytest.cpp; docs/verification-methods.md §3.1): roots or, for
#: 23–24, coefficients (highest first). ``complex(a, b)`` stands for the pair a ± bi.
QUARTIC_1010: tuple[tuple[str, dict[str, Any]], ...] = (
    ("roots spread over 9 decades", {"roots": [1e9, 1e6, 1e3, 1.0]}),
    ("four clustered roots 1e-3 apart", {"roots": [2.003, 2.002, 2.001, 2.0]}),
    ("roots near 1e50: coefficients to 1e199", {"roots": [1e53, 1e50, 1e49, 1e47]}),
    ("one huge and three O(1) roots", {"roots": [1e14, 2.0, 1.0, -1.0]}),
    ("mixed signs, 7 decades", {"roots": [-2e7, 1e7, 1.0, -1.0]}),
    ("two real, one small complex pair", {"roots": [1e7, -1e6, complex(1, 1)]}),
    ("two real, one large complex pair", {"roots": [-7.0, -4.0, complex(-1e6, 1e5)]}),
    ("two real, a pair near the real axis", {"roots": [1e8, 11.0, complex(1e3, 1)]}),
    ("two complex pairs, 7 decades apart", {"roots": [complex(1e7, 1e6), complex(1, 2)]}),
    ("two complex pairs, one near-real", {"roots": [complex(1e4, 3), complex(-7, 1e3)]}),
    ("two close complex pairs", {"roots": [complex(1.001, 4.998), complex(1.0, 5.001)]}),
    ("two complex pairs sharing a real part", {"roots": [complex(1e3, 3), complex(1e3, 1)]}),
    ("two nearly imaginary pairs", {"roots": [complex(2, 1e4), complex(1, 1e3)]}),
    ("quadruple root 1000 (Strobach)", {"roots": [1000.0] * 4}),
    ("triple root 1000 and 2^-48 (Strobach)", {"roots": [1000.0] * 3 + [2.0**-48]}),
    ("pairs 1e16 ± 1e7i and 1 ± 0.1i (Strobach)",
     {"roots": [complex(1e16, 1e7), complex(1, 0.1)]}),
    ("four real roots within 1 % (Strobach)", {"roots": [1e4, 10001.0, 10010.0, 10100.0]}),
    ("pairs 4e5 ± 300i and 3e4 ± 7e3i (Strobach)",
     {"roots": [complex(4e5, 300), complex(3e4, 7e3)]}),
    ("double root 1e30 between 1e44 and 1", {"roots": [1e44, 1e30, 1e30, 1.0]}),
    ("double root 1e7 between 1e14 and 1", {"roots": [1e14, 1e7, 1e7, 1.0]}),
    ("double root 1e7 between 1e15 and 1", {"roots": [1e15, 1e7, 1e7, 1.0]}),
    ("roots 1e154, 1e152, 10, 1: coefficients to 1e307", {"roots": [1e154, 1e152, 10.0, 1.0]}),
    ("x⁴ + x³ + x² + (3/8)x + 0.001", {"coeffs": [1.0, 1.0, 1.0, 0.375, 0.001]}),
    ("S = 1e30: roots ±S, 1, 1/S", {"coeffs": [1.0, -(1.0 + 1e-30), 1e-30 - 1e60,
                                              1e60 + 1e30, -1e30]}),
)

CASES += tuple(
    Case(f"quartic-1010-{i:02d}", "quartic", f"Algorithm 1010 case {i}: {label}",
         "Orellana & De Michele 2020 (ACM TOMS 46(2) Art. 20), Table 1; Strobach 2010 "
         "(cases 14–18); docs/verification-methods.md §3.1", _QUAD, _QUAD_BOUND, data)
    for i, (label, data) in enumerate(QUARTIC_1010, start=1))

#: Complex pairs over (or beside) a real root with the same real part, where a solver that
#: reports a complex pair as a double real root must ask whether its real part is a
#: cluster of enough roots (docs/function-checks.md §2, "Pairs as doubles"): the pair of
#: the first is far off the axis (no root), those of the others are 1e-4·|x0| off, beyond
#: the triple cluster's backward radius (~7e-5·|x0|) — each real root is to be reported
#: once per multiplicity at most. Found by the mutation triage of ``_pairs_as_double``
#: (r16); the exact roots are given, the mpmath oracle judges the
#: rounded coefficients.
PAIR_OVER_DOUBLE: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("quartic-pair-over-double", "a double root 1e-3 under the pair 1e-3 ± i (no root)",
     {"roots": [1e-3, 1e-3, complex(1e-3, 1.0)]}),
    ("quartic-pair-off-triple", "roots 2 and 3 and the pair 2 ± 2e-4i: no triple cluster",
     {"roots": [2.0, 3.0, complex(2.0, 2e-4)]}),
    ("quartic-pair-off-triple-neg", "roots −3.7 and −2.7 and the pair −3.7 ± 3.7e-4i",
     {"roots": [-3.7, -2.7, complex(-3.7, 3.7e-4)]}),
)

CASES += tuple(
    Case(cid, "quartic", label, "docs/function-checks.md §2 (Pairs as doubles)", _QUAD,
         _QUAD_BOUND, data)
    for cid, label, data in PAIR_OVER_DOUBLE)

#: A quartic whose monic quotients ``a_k/a4`` overflow though every coefficient is finite
#: (``a4 = 1e-10``, ``a2/a4 = 2e308``): the roots 1e154·(1 ± i) and ±0.5i, none real, so
#: the answer is "no root" whatever a solver does with the quotients — as long as it does
#: not compute on an infinite one (a LAPACK eigensolver refuses infs; numpy raises). Aimed
#: at the live mutants of ``quartic``'s validity mask (r18, docs/function-checks.md §4,
#: twelfth stop: roots); float32 cannot hold the coefficients (reported n/a).
QUOTIENT_OVERFLOW: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("quartic-quotient-overflow", "1e-10 t⁴ − 2e144 t³ + 2e298 t² − 5e143 t + 5e297: "
     "a2/a4 = 2e308 overflows, no real root",
     {"coeffs": [1e-10, -2e144, 2e298, -5e143, 5e297]}),
)

CASES += tuple(
    Case(cid, "quartic", label, "docs/function-checks.md §4 (twelfth stop: roots)", _QUAD,
         _QUAD_BOUND, data)
    for cid, label, data in QUOTIENT_OVERFLOW)

#: Self-intersection families: drawn by :mod:`optics_checks.stability.spawned`.
_SPAWN_BOUND = ("a NaN fails; expected miss: any finite t fails; expected hit: "
                "|t − t*| ≤ C_s·u·P/|d·n| + C·u·(t* + P)·(1 + 1/|cos_hit|), C_s = 2048 "
                "(offsets up to 2048 u·max|p_i|, "
                "pbrt/Wächter–Binder/reference style), C = 16, P = max(max|p_i|, the shape's "
                "largest coordinate)")
#: Every shape of the format with an oracle (:mod:`optics_checks.shapes`) is a case.
SPAWN_KINDS = tuple(sorted(ORACLES))
CASES += tuple(
    Case(f"self-hit-{kind.replace('_', '-')}", "self_intersection",
         f"rays spawned from {kind} hit points at scales 1e-8..1e8 under random translations "
         "(outward, grazing 1e-3..1e-6 rad, inward) must not re-hit their own surface",
         "pbrt-v4 shapes_test.cpp TestReintersectConvex (§2.4); mitsuba2 #171; "
         "mitsuba3 #1236; athas/raytracers #34",
         "t of the next crossing from the surface point (must be inf outward for convex "
         "shapes, the far side inward)", _SPAWN_BOUND, {"kind": kind})
    for kind in SPAWN_KINDS)
CASES += (
    Case("thin-shell-sphere-1e-5", "self_intersection",
         "a spherical shell 1e-5·r thick at scales 1e-8..1e8: a fixed or too large spawn "
         "epsilon skips the neighbour surface (light leaks)",
         "mitsuba3 PR #1871; RTIOW #1297/#1298; tunabrain/tantalum #3",
         "t to the neighbour surface", _SPAWN_BOUND, {"kind": "shell-sphere"}),
    Case("thin-shell-plane-1e-5", "self_intersection",
         "two parallel planes 1e-5·s apart, spawned across the gap at scales 1e-8..1e8",
         "mitsuba3 PR #1871; RTIOW #1297", "t to the neighbour plane", _SPAWN_BOUND,
         {"kind": "shell-plane"}),
    Case("thin-shell-sphere-promise", "self_intersection",
         "spherical shells at gaps 1e-8·P and the protocol's neighbour "
         "distance 2·2048·u·P (float64 4.5e-13·P): an offset larger than promised leaks",
         "optics_checks.protocol intersect_spawned; mitsuba3 PR #1871",
         "t to the neighbour surface", _SPAWN_BOUND, {"kind": "shell-sphere-promise"}),
    Case("thin-shell-plane-promise", "self_intersection",
         "parallel planes at gaps 1e-8·P and at the protocol's neighbour distance",
         "optics_checks.protocol intersect_spawned", "t to the neighbour plane",
         _SPAWN_BOUND, {"kind": "shell-plane-promise"}),
    Case("edge-half-cylinder", "self_intersection",
         "rays leaving a half-cylinder's flat face from its rim lines x = ±r (rounded "
         "points just outside the flat rectangle, still nearest the flat face), outward "
         "between the two faces, to a plane normal to ê: refining such a point along ê "
         "moves the ray",
         "pbrt-v4 shapes_test.cpp TestReintersectConvex (§2.4); mitsuba3 #1236",
         "t to the plane", _SPAWN_BOUND, {"kind": "edge-half-cylinder"}),
    Case("apex-cone-capped", "self_intersection",
         "rays from a capped cone's exact apex (ρ = 0: the wall's radial direction and "
         "normal are 0/0) outward within 0.9α of −û (a miss) and into the solid within "
         "0.9α of û (the base plane, t = H/(d̂·û)), half-angles atan(2^U(−4, 2)), scales "
         "1e-8..1e8: a refinement or normal dividing by ρ there gives NaN",
         "pbrt-v4 shapes_test.cpp TestReintersectConvex (§2.4); docs/function-checks.md §4 "
         "(twelfth stop: the cone's apex)",
         "t of the next crossing from the apex (inf outward, the base plane inward); NaN "
         "fails", _SPAWN_BOUND, {"kind": "apex-cone-capped"}),
    Case("apex-cone-open", "self_intersection",
         "rays from an open cone's exact apex, outward and into the cone within 0.9α of ∓û: "
         "every ray leaves through the open base, so every answer is a miss (a NaN is not "
         "one)",
         "pbrt-v4 shapes_test.cpp TestReintersectConvex (§2.4); docs/function-checks.md §4 "
         "(twelfth stop: the cone's apex)",
         "t of a re-hit (must be inf); NaN fails", _SPAWN_BOUND, {"kind": "apex-cone-open"}),
    Case("acne-plane-grazing", "self_intersection",
         "shadow rays leaving a plane at 1e-2, 1e-4 and 1e-6 rad elevation: a re-hit of "
         "the plane itself is shadow acne", "mitsuba2 #171; mitsuba3 #219; "
                                            "knightcrawler25/GLSL-PathTracer #35",
         "t of a re-hit (must be inf)", _SPAWN_BOUND, {"kind": "acne-plane"}),
)

FAMILIES = ("quadratic", "sphere", "refraction", "fresnel", "vectors", "cylinder_cone",
            "torus", "quartic", "self_intersection", "robustness")
#: Families outside the protocol's domain, checked only by the opt-in ``robustness`` group.
OPT_IN_FAMILIES = ("robustness",)


def by_family(family: str) -> tuple[Case, ...]:
    """The cases of one family, in catalogue order."""
    return tuple(c for c in CASES if c.family == family)


def _check_ids() -> None:
    ids = [c.id for c in CASES]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:  # pragma: no cover - catalogue bug
        raise ValueError(f"duplicate case ids {sorted(dup)}")


_check_ids()
