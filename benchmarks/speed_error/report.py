"""The speed-against-error report: run the studies, write Markdown, JSON and PNG plots.

:func:`build_report` runs :mod:`.convergence`, :mod:`.timing` (time to error against
POV-Ray, rays per ray kind) and the scaling study, with a progress bar, and writes
``report.md``, ``results.json`` and ``convergence.png``, ``time_error.png``,
``scaling.png`` into the output directory. matplotlib (the ``plots`` extra) is needed
for the PNGs; without it the report is written without plots and says so.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import shutil
import sys
from dataclasses import asdict
from pathlib import Path

import numpy as np

from . import convergence as conv
from . import timing as tim


def machine() -> dict:
    """Date and machine: ``platform``, ``os.cpu_count()``, the CPU model, versions.

    Returns
    -------
    dict
        Human-readable fields.
    """
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "unknown"
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 1024 ** 2:.1f} GiB"
                break
    except OSError:
        pass
    return {"date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
            "platform": platform.platform(), "python": platform.python_version(),
            "numpy": np.__version__, "cpu": cpu, "cpu_count": os.cpu_count(), "memory": mem}


class _Bar:
    def __init__(self, total: int, enabled: bool):
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc="speed-error", unit="step", file=sys.stderr)

    def __call__(self, k: int = 1) -> None:
        if self.bar is not None:
            self.bar.update(k)

    def stage(self, text: str) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(text)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _steps(cc, tc, sc) -> int:
    n = conv.total_evaluations(cc)
    n += 1 + tc.repeats * len(tc.strategies) * len(tc.ns)  # alternating rounds
    if shutil.which("povray"):
        n += 1 + tc.repeats * len(tc.povray_ns)
    n += 1  # rays per kind
    n += len(sc.resolutions) + len(sc.ns) + len(sc.lights) + len(sc.depths)
    return n


def run_all(out_dir: Path, quick: bool = False, progress: bool = True) -> dict:
    """Run every study and return the results (also kept as objects under ``_objects``).

    Parameters
    ----------
    out_dir : Path
        Output directory (holds the reference cache).
    quick : bool
        The smoke configuration (seconds) instead of the full one (minutes).
    progress : bool
        Show a tqdm progress bar on standard error.

    Returns
    -------
    dict
        ``machine``, ``convergence``, ``timing``, ``rays_per_kind``, ``scaling``.
    """
    cc = conv.QUICK if quick else conv.FULL
    tc = tim.QUICK if quick else tim.FULL
    sc = tim.QUICK_SCALING if quick else tim.FULL_SCALING
    bar = _Bar(_steps(cc, tc, sc), progress)
    try:
        bar.stage("convergence")
        cres = conv.run_convergence(cc, bar)
        bar.stage("time to error")
        tres = tim.run_timing(tc, out_dir, bar)
        bar.stage("rays per kind")
        kinds = tim.rays_per_kind(tc.width, tc.height, tim.threads(tc), tc.repeats)
        tres.per_kind = kinds
        bar(1)
        bar.stage("scaling")
        scal = tim.run_scaling(sc, bar)
    finally:
        bar.close()
    return {"machine": machine(), "quick": quick,
            "convergence": {"config": asdict(cc), "series": [asdict(s) for s in cres.series],
                            "references": cres.references},
            "timing": tres.to_json(), "scaling": scal,
            "_objects": {"convergence": cres, "timing": tres}}


# Plots -----------------------------------------------------------------------------------
def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


COLORS = {"random": "tab:blue", "stratified": "tab:orange", "fibonacci": "tab:green",
          "seed-naive": "tab:red", "grid": "tab:purple", "area_light": "black"}


def plot_convergence(cres: conv.ConvergenceResult, path: Path) -> bool:
    """Log-log RMSE against N per strategy, one panel per (light, integrand)."""
    plt = _plt()
    if plt is None:
        return False
    panels = [(k, g) for k in ("sphere", "window") for g in conv.RECEIVERS[k]]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 3.0), dpi=80,
                             sharey=True)
    for ax, (kind, g) in zip(axes, panels, strict=True):
        for s in cres.series:
            if (s.light, s.integrand) != (kind, g):
                continue
            lab = s.strategy if math.isnan(s.slope) else f"{s.strategy} {s.slope:+.2f}"
            ax.loglog(s.ns, s.rmse, "o-", ms=3, color=COLORS[s.strategy], label=lab)
            if s.rmse_own_limit is not None and any(v > 0 for v in s.rmse_own_limit):
                ax.loglog(s.ns, s.rmse_own_limit, "x:", ms=3, color=COLORS[s.strategy],
                          label="grid vs own limit")
        n = np.array(cres.config.ns, dtype=float)
        ax.loglog(n, 0.5 * n ** -0.5, "k--", lw=0.6)
        ax.loglog(n, 0.5 * n ** -0.75, "k-.", lw=0.6)
        ax.set_title(f"{kind}: {g}", fontsize=9)
        ax.set_xlabel("N (light points)", fontsize=8)
        ax.legend(fontsize=6)
        ax.tick_params(labelsize=7)
    axes[0].set_ylabel("relative RMSE", fontsize=8)
    fig.suptitle("Error of the multi-point light against its limit (dashed N^-0.5, "
                 "dash-dot N^-0.75)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def plot_time_error(tres: tim.TimingResult, path: Path) -> bool:
    """RMSE against time: tracer strategies and POV-Ray's area_light grids."""
    plt = _plt()
    if plt is None:
        return False
    fig, ax = plt.subplots(figsize=(6.0, 4.2), dpi=80)
    for s in tres.config.strategies:
        pts = tres.series("tracer", s)
        ax.loglog([p.seconds for p in pts], [p.rmse for p in pts], "o-", ms=4,
                  color=COLORS[s], label=f"tracer {s}")
    pov = tres.series("povray", "area_light")
    if pov:
        ax.loglog([p.seconds for p in pov], [p.rmse for p in pov], "s-", ms=3, color="black",
                  label="POV-Ray n×n, wall (vs own ref)")
        ax.loglog([p.seconds_no_startup for p in pov], [p.rmse for p in pov], "s--", ms=3,
                  color="grey", label="POV-Ray minus start-up")
        ax.loglog([p.seconds for p in pov], [p.rmse_tracer_ref for p in pov], "s:", ms=3,
                  mfc="none", color="black", label="POV-Ray vs tracer ref (model floor)")
        h = tres.headline
        if h:
            ax.axhline(h["target_rmse"], color="k", lw=0.5)
            ax.annotate("POV-Ray 10×10", (h["povray_wall"], h["target_rmse"]), fontsize=7)
    ax.set_xlabel("seconds")
    ax.set_ylabel("RMSE (linear, clipped to [0, 1])")
    c = tres.config
    ax.set_title(f"Soft-shadow scene {c.width}×{c.height}: error against time", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def plot_scaling(scal: dict, path: Path) -> bool:
    """Time (and peak RSS) against pixels, light points, light count and ray count."""
    plt = _plt()
    if plt is None:
        return False
    fig, axes = plt.subplots(1, 4, figsize=(12.0, 3.0), dpi=80)
    spec = [("resolution", "pixels", "pixels"), ("light_points", "n", "light points N"),
            ("light_count", "lights", "lights"), ("depth", "rays", "rays (depth 1…8)")]
    for ax, (key, col, label) in zip(axes, spec, strict=True):
        rows = scal[key]["rows"]
        x = np.array([r[col] for r in rows], dtype=float)
        y = np.array([r["seconds"] for r in rows])
        fit = scal[key]["fit"]
        ax.plot(x, y, "o", color="tab:blue")
        xx = np.linspace(0, x.max(), 50)
        ax.plot(xx, fit["intercept"] + fit["slope"] * xx, "-", lw=0.8, color="tab:blue",
                label=f"linear fit R²={fit['r2']:.3f}")
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel("render s", fontsize=8)
        ax.legend(fontsize=7)
        ax.tick_params(labelsize=7)
        if key == "resolution":
            ax2 = ax.twinx()
            rss = [max(r["maxrss_kib"], r["children_maxrss_kib"]) / 1024 for r in rows]
            ax2.plot(x, rss, "s--", color="tab:red", ms=3)
            ax2.set_ylabel("peak RSS MiB", color="tab:red", fontsize=8)
            ax2.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


# Markdown ------------------------------------------------------------------------------
def _fmt(x, spec=".3g") -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return format(x, spec)


def slopes_table(cres: conv.ConvergenceResult) -> list[str]:
    """Markdown table of the fitted slopes (and errors at the largest N)."""
    lo, hi = cres.config.fit_range
    lines = [f"| light | strategy | integrand | slope (N={lo}…{hi}) | "
             f"RMSE at N={cres.config.ns[-1]} | relative bias at max N |",
             "|---|---|---|---|---|---|"]
    for s in cres.series:
        slope = (f"{s.slope:+.3f} ± {s.slope_stderr:.3f}" if not math.isnan(s.slope) else
                 "not asserted (biased rule)" + (f"; vs own limit {s.slope_own_limit:+.3f}"
                                                  if not math.isnan(s.slope_own_limit) else
                                                  "; exact vs own limit"))
        lines.append(f"| {s.light} | {s.strategy} | {s.integrand} | {slope} | "
                     f"{s.rmse[-1]:.2e} | {s.bias[-1]:+.2e} |")
    return lines


def headline_text(tres: tim.TimingResult) -> list[str]:
    """The headline ratio in words."""
    h = tres.headline
    if not h:
        return ["POV-Ray was not available: no headline ratio."]
    best = h.get("best")
    out = [f"POV-Ray's 10×10 `area_light` reaches RMSE {h['target_rmse']:.2e} (against its own "
           f"{tres.config.pov_reference_n}×{tres.config.pov_reference_n} render) in "
           f"{h['povray_wall']:.3f} s wall ({h['povray_no_startup']:.3f} s without its "
           f"{tres.povray_startup:.2f} s start-up; trace time {_fmt(h['povray_trace'])} s).", ""]
    out += [f"The tracer's times are warm `render()` calls; made symmetric, the whole-process "
            f"ratio adds the tracer's start-up ({h['tracer_startup']:.2f} s, a fresh 1×1 "
            f"process) and the other removes POV-Ray's; the headline is the worse of the two.",
            "",
            "| tracer strategy | time to that RMSE (s) | whole-process ratio | "
            "ratio without start-up | headline | extrapolated |", "|---|---|---|---|---|---|"]
    for s, v in h["strategies"].items():
        out.append(f"| {s} | {v['tracer_seconds']:.3g} | {v['ratio_whole_process']:.3g} | "
                   f"{v['ratio_no_startup']:.3g} | **{v['headline']:.3g}** | "
                   f"{'yes' if v['extrapolated'] else 'no'} |")
    if best:
        v = h["strategies"][best]
        verdict = "meets" if v["headline"] <= 0.4 else "misses"
        out += ["", f"**Headline: {v['headline']:.3g}** (best strategy `{best}`; whole-process "
                f"{v['ratio_whole_process']:.3g}, without start-up {v['ratio_no_startup']:.3g}). "
                f"Target ≤ 0.4 (issue 17): {verdict} it."]
    return out


def write_markdown(results: dict, out_dir: Path, plots: dict[str, bool]) -> Path:
    """Write ``report.md`` from :func:`run_all`'s results."""
    cres: conv.ConvergenceResult = results["_objects"]["convergence"]
    tres: tim.TimingResult = results["_objects"]["timing"]
    scal = results["scaling"]
    m = results["machine"]
    tc = tres.config
    L = ["# Speed against error", "",
         f"Measured {m['date']} on {m['cpu']} ({m['cpu_count']} CPUs, {m['memory']}), "
         f"{m['platform']}, Python {m['python']}, numpy {m['numpy']}"
         + (f", POV-Ray {tres.povray_version}" if tres.povray_version else "") + ".",
         "Configuration: " + ("**quick smoke run** (tiny sizes; numbers are not meaningful)"
                              if results["quick"] else "full"), ""]
    L += ["## 1. Convergence of the multi-point light", "",
          "Estimator: the tracer's own lights (`illuminate`), "
          "`E_N = Σ factor·max(0, n·wi)·V` at receivers on a plane, V from an opaque "
          "half-plane (analytic). Reference: the estimator's own limit, "
          "`analytic.shell_irradiance` (sphere; semi-analytic, 1-D quad) and "
          "`analytic.window_irradiance` (window; dblquad, no emitter cosine). "
          f"Relative RMSE over {cres.config.seeds} seeds (the light's `seed`) and the "
          "receivers; slope by `scipy.stats.linregress` on log-log. `grid` is POV-Ray's "
          "centre-shaded rule: its error against the chapter's limit is a bias, reported, "
          "not fitted; its error against its own limit is shown too.", ""]
    L += slopes_table(cres)
    if plots.get("convergence"):
        L += ["", "![error vs N](convergence.png)"]
    L += ["", "## 2. Time to error against POV-Ray", "",
          f"Soft-shadow reference scene (`{tim.SCENE}`: sphere light R = 2 at (0, 0, 10), "
          f"attenuation [1, 0, 0.005]) at {tc.width}×{tc.height}, {tim.threads(tc)} "
          f"worker(s) / POV-Ray `+WT{tim.threads(tc)}`. Tracer error: RMSE against "
          f"{tc.reference_points} stratified points (cached in `cache/`). Tracer time: "
          f"`render()` wall time in a warm process (scene parsing and the Python start-up "
          f"excluded), median of {tc.repeats}. POV-Ray: `area_light <4,0,0>, "
          "<0,4,0>, n, n circular orient` (a disc facing the point: the closest stand-in for "
          "the sphere; POV-Ray shades from the centre, docs/povray-semantics.md §4), exported by "
          "`reference_tracer.povray`, whole-process wall time, median of "
          f"{tc.repeats}; its error is against its own {tc.pov_reference_n}×"
          f"{tc.pov_reference_n} render (`rmse own`) and, as a model-difference floor, "
          "against the tracer's reference (`rmse vs tracer ref`).", ""]
    L += headline_text(tres)
    L += ["", "| renderer | strategy | N | seconds | rmse own | rmse vs tracer ref | "
          "POV-Ray trace s | shadow rays |", "|---|---|---|---|---|---|---|---|"]
    for p in tres.points:
        sh = p.stats.get("shadow_rays")
        L.append(f"| {p.renderer} | {p.strategy} | {p.n}"
                 + (f" ({p.grid}×{p.grid})" if p.grid else "")
                 + f" | {p.seconds:.3f} | {p.rmse:.2e} | {_fmt(p.rmse_tracer_ref, '.2e')} | "
                 f"{_fmt(p.trace_seconds)} | {sh if sh is not None else '–'} |")
    if tres.povray_notes:
        L += ["", "POV-Ray export notes (what differs from the tracer's model):", ""]
        L += [f"* {n}" for n in tres.povray_notes]
    if plots.get("time_error"):
        L += ["", "![error vs time](time_error.png)"]
    L += ["", f"**float32 against float64**: {tres.float32}.", "",
          "**Rays per second per ray kind** (tracer, marginal cost from renders differing in "
          "one kind):", "", "| kind | rays | seconds | rays/s |", "|---|---|---|---|"]
    for k, v in tres.per_kind.items():
        L.append(f"| {k} | {v['rays']} | {v['seconds']:.3f} | {v['rays_per_second']:.3g} |")
    pov = [p for p in tres.points if p.renderer == "povray" and p.trace_seconds]
    if pov:
        p = max(pov, key=lambda q: q.n)
        tot = (p.stats.get("rays") or 0) + (p.stats.get("shadow_rays") or 0)
        L += ["", f"POV-Ray for comparison ({p.grid}×{p.grid}): {tot} rays incl. shadow in "
              f"{p.trace_seconds} s trace = {tot / p.trace_seconds:.3g} rays/s."]
    L += ["", "## 3. Scaling", "",
          f"Each configuration in a fresh subprocess, {scal['rss_check']['workers']} worker; "
          "peak RSS of the render process "
          "(`VmHWM`; `resource.getrusage` `ru_maxrss` is inherited across `exec` on Linux, "
          "so it is used only where /proc is missing). Linear fits of render time:", "",
          "| axis | slope | intercept s | R² |", "|---|---|---|---|"]
    units = {"resolution": "s/pixel", "light_points": "s/point", "light_count": "s/light",
             "depth": "s/ray"}
    for key in ("resolution", "light_points", "light_count", "depth"):
        f = scal[key]["fit"]
        L.append(f"| {key} | {f['slope']:.3g} {units[key]} | {f['intercept']:.3g} | "
                 f"{f['r2']:.4f} |")
    L += ["", "| size | N | render s | peak RSS MiB |", "|---|---|---|---|"]
    for r in scal["resolution"]["rows"]:
        peak = max(r["maxrss_kib"], r["children_maxrss_kib"]) / 1024
        L.append(f"| {r['width']}×{r['height']} | {scal['resolution']['n']} | "
                 f"{r['seconds']:.2f} | {peak:.0f} |")
    rc = scal["rss_check"]
    L += ["", f"Peak RSS at {rc['width']}×{rc['height']}: **{rc['peak_mib']:.0f} MiB** "
          f"(limit {rc['limit_mib']:.0f} MiB: {'within' if rc['ok'] else 'EXCEEDED'})."]
    if plots.get("scaling"):
        L += ["", "![scaling](scaling.png)"]
    if not any(plots.values()):
        L += ["", "_matplotlib is not installed (`pip install reference-tracer[plots]`): "
              "no plots._"]
    path = out_dir / "report.md"
    path.write_text("\n".join(L) + "\n", encoding="utf-8")
    return path


def build_report(out_dir: str | Path, quick: bool = False, progress: bool = True) -> Path:
    """Run the studies and write ``report.md``, ``results.json`` and the PNGs.

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created).
    quick : bool
        Smoke configuration.
    progress : bool
        Show a progress bar.

    Returns
    -------
    Path
        The Markdown report.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = run_all(out, quick=quick, progress=progress)
    objs = results["_objects"]
    plots = {"convergence": plot_convergence(objs["convergence"], out / "convergence.png"),
             "time_error": plot_time_error(objs["timing"], out / "time_error.png"),
             "scaling": plot_scaling(results["scaling"], out / "scaling.png")}
    path = write_markdown(results, out, plots)
    data = {k: v for k, v in results.items() if k != "_objects"}
    (out / "results.json").write_text(json.dumps(data, indent=1, default=float), encoding="utf-8")
    return path
