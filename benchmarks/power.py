"""Monte Carlo power and false-alarm rate of the sphere-sampling checks.

For each bias family of :data:`optics_checks.controls.BIAS_FAMILIES` (density ∝ 1 + ε·P₂(z);
a mixture (1 − ε)·uniform + ε·θ-uniform; azimuth density ∝ 1 + ε cos φ) and each ε, the
biased sampler is run ``--runs`` times on fresh seeds (4 × 10⁶ samples per run, exactly
the suite's sample plan) and judged by the suite's statistical checks at the suite's
Šidák level (:func:`optics_checks.checks.sampling.statistical_verdict`). The power is the
fraction of runs in which at least one statistical check fails; ε = 0 (the reference
sampler) gives the false-alarm rate. Clopper–Pearson 95 % intervals (scipy) and the
normal-approximation power of the most sensitive test are printed next to each figure.
The deterministic ``sampling_jacobian`` verdict (no randomness: power 0 or 1) is given
once per row.

Usage::

    nice -n 10 python benchmarks/power.py [--runs 100] [--null-runs 300]
                                          [--eps 0.0025,0.005,0.01] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np
from scipy import stats

from optics_checks import controls, run_checks
from optics_checks.checks import sampling as S
from optics_checks.protocol import Subject


def _interval(k: int, n: int) -> tuple[float, float]:
    ci = stats.binomtest(k, n).proportion_ci(0.95, method="exact")
    return float(ci.low), float(ci.high)


def one_run(impl: object, seed0: int) -> dict[str, list[float]]:
    """The p-values of the statistical checks in one run on seeds ``seed0 .. seed0 + 3``."""
    sts = []
    for k in range(len(S.SAMPLE_SEEDS)):
        u = S.draw_u(seed0 + k, S.SAMPLES, np.dtype(np.float64))
        sts.append(S.sphere_statistics(impl.sample_sphere(u)))
    return S.statistical_pvalues(sts)


def normal_power(family: str, eps: float, alpha: float) -> float:
    """Normal-approximation power of the most sensitive single test (for comparison)."""
    n = S.SAMPLES * len(S.SAMPLE_SEEDS)
    if family == "azimuth tilt":  # E cos φ = ε/2, Var 1/2: χ²(8) with λ = N ε²/2
        crit = stats.chi2.isf(alpha / 2, 2 * len(S.AZIMUTH_ORDERS))
        return float(stats.ncx2.sf(crit, 2 * len(S.AZIMUTH_ORDERS), n * eps * eps / 2))
    mean = eps / 5 if family == "P2 tilt" else eps / 4  # E P₂ under the bias
    shift = mean / math.sqrt(S.LEGENDRE_VAR[2] / n)
    z = stats.norm.isf(alpha / 2)
    return float(stats.norm.sf(z - shift) + stats.norm.cdf(-z - shift))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100, help="runs per (family, ε)")
    ap.add_argument("--null-runs", type=int, default=300, help="runs of the unbiased sampler")
    ap.add_argument("--eps", default="0.0025,0.005,0.01", help="comma-separated ε values")
    ap.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    args = ap.parse_args(argv)
    try:
        eps_list = [float(e) for e in args.eps.split(",") if e.strip()]
    except ValueError:
        print(f"power.py: --eps must be comma-separated numbers, got {args.eps!r}",
              file=sys.stderr)
        return 2
    if args.runs < 1 or args.null_runs < 1 or not eps_list:
        print("power.py: --runs and --null-runs must be >= 1 and --eps non-empty",
              file=sys.stderr)
        return 2
    alpha = S.sidak_alpha()
    rows = []
    start = time.perf_counter()
    base = 10_000_000
    plan = [("none (false alarm)", 0.0, args.null_runs)]
    plan += [(fam, e, args.runs) for fam in controls.BIAS_FAMILIES for e in eps_list]
    for b, (family, eps, runs) in enumerate(plan):
        impl = controls.biased(family, eps) if eps else controls.biased("P2 tilt", 0.0)
        hits, by_check, family_p = 0, {}, []
        for r in range(runs):
            pvals = one_run(impl, base + 1000 * b + 10 * r)
            failed = [k for k, ps in pvals.items() if min(ps) < alpha]
            flat = [p for ps in pvals.values() for p in ps]
            family_p.append(1 - (1 - min(flat)) ** len(flat))  # Šidák-adjusted run p-value
            hits += bool(failed)
            for k in failed:
                by_check[k] = by_check.get(k, 0) + 1
        (jac,) = run_checks(Subject(impl), ["sampling_jacobian"])
        lo, hi = _interval(hits, runs)
        rows.append({"family": family, "eps": eps, "runs": runs, "detected": hits,
                     "rate": hits / runs, "ci95": [lo, hi], "by_check": by_check,
                     "normal_approx": normal_power(family, eps, alpha) if eps else None,
                     "jacobian": jac.status,
                     "calibration": {a: float(np.mean(np.array(family_p) < a))
                                     for a in (0.5, 0.1, 0.01)}})
        print(f"{family:>22}  ε = {eps:<7g} {hits:>4}/{runs:<4} = {hits / runs:.3f} "
              f"[{lo:.3g}, {hi:.3g}]  jacobian {jac.status}  by check {by_check}  "
              f"({time.perf_counter() - start:.0f} s)", flush=True)
    print()
    print(f"Šidák per-test level α' = {alpha:.3g} (family-wise α = {S.ALPHA:g} over "
          f"{round(math.log(1 - S.ALPHA) / math.log(1 - alpha))} p-values); "
          f"{S.SAMPLES * len(S.SAMPLE_SEEDS):.0e} samples per run")
    print()
    print("| bias family | ε | runs | detected by the statistical checks | 95 % interval | "
          "normal approx. | sampling_jacobian |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        approx = "—" if r["normal_approx"] is None else f"{r['normal_approx']:.4g}"
        print(f"| {r['family']} | {r['eps']:g} | {r['runs']} | {r['detected']}/{r['runs']} = "
              f"{r['rate']:.3f} | [{r['ci95'][0]:.3g}, {r['ci95'][1]:.3g}] | {approx} | "
              f"{r['jacobian']} |")
    null = rows[0]["calibration"]
    print()
    print("Calibration of the unbiased runs: fraction of runs whose Šidák-adjusted p-value is "
          "below a (should be ≈ a): " + ", ".join(f"a = {a:g}: {v:.3f}" for a, v in null.items()))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"alpha_sidak": alpha, "alpha": S.ALPHA, "rows": rows}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
