"""PNG plots of the lab comparisons (matplotlib, an optional extra: ``[plots]``).

Figures are drawn with the Agg canvas directly (no pyplot, no global backend switch)
and written atomically: to a temporary file in the target directory, then
:func:`os.replace`, so a failed run never leaves a partial PNG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..files import atomic_write
from .snell import refraction_angle


class PlotUnavailable(RuntimeError):
    """matplotlib is not installed."""


def _figure(rows: int, height: float):
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - depends on the environment
        raise PlotUnavailable("matplotlib is not installed; no plot written "
                              "(pip install 'reference-tracer[plots]')") from None
    fig = Figure(figsize=(7.0, height), layout="constrained")
    FigureCanvasAgg(fig)
    if rows == 2:
        axes = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1.4))
    else:
        axes = [fig.subplots(1, 1)]
    return fig, axes


def save_atomic(fig, path: str | Path) -> None:
    """Write ``fig`` as PNG to ``path`` via a temporary file and :func:`os.replace`."""
    atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=110))


def snell_figure(result, simulation=None):
    """Measured points with error bars, the fitted Snell curves, and the residuals."""
    fig, (ax, ax_r) = _figure(2, 6.5)
    n = result.n
    x = np.linspace(0.0, 90.0, 721)
    ax.plot(x, np.degrees(refraction_angle(np.radians(x), n, "in")), color="C0", lw=1.2,
            label=f"Snell, air → block (n = {n:.4f})")
    if result.critical_deg is not None:  # the block → air curve ends at θc, at 90°
        x = np.sort(np.append(x, result.critical_deg))
    ax.plot(x, np.degrees(refraction_angle(np.radians(x), n, "out")), color="C1", lw=1.2,
            label="Snell, block → air")
    if result.critical_deg is not None:
        ax.axvline(result.critical_deg, color="C1", ls=":", lw=1.0,
                   label=f"critical angle {result.critical_deg:.2f}°")
    for direction, color in (("in", "C0"), ("out", "C1")):
        pts = [r for r in result.rows if r["direction"] == direction
               and r["refraction_deg"] is not None]
        if pts:
            xerr = [r["incidence_err_deg"] for r in pts]
            yerr = [r["refraction_err_deg"] for r in pts]
            ax.errorbar([r["incidence_deg"] for r in pts], [r["refraction_deg"] for r in pts],
                        xerr=xerr, yerr=yerr, fmt="o", ms=4, color=color, capsize=2,
                        label=f"measured, {direction}")
            ax_r.errorbar([r["incidence_deg"] for r in pts], [r["residual_deg"] or 0.0
                                                              for r in pts],
                          yerr=[r["sigma_eff_deg"] or 0.0 for r in pts], fmt="o", ms=4,
                          color=color, capsize=2)
    tir = [r for r in result.rows if r["refraction_deg"] is None]
    if tir:
        ax.plot([r["incidence_deg"] for r in tir], [90.0] * len(tir), "x", color="C3", ms=7,
                label="no refracted ray (TIR)")
    bad = [r for r in result.rows if r["flag"] not in ("ok", "tir")]
    if bad:
        ax.plot([r["incidence_deg"] for r in bad],
                [r["refraction_deg"] if r["refraction_deg"] is not None else 90.0 for r in bad],
                "o", ms=12, mfc="none", mec="C3", label="flagged")
    if simulation is not None:
        sim = [r for r in simulation.rows if r["traced_deg"] is not None]
        ax.plot([r["incidence_deg"] for r in sim], [r["traced_deg"] for r in sim], "+",
                color="k", ms=8, label="traced (reference tracer)")
    title = f"{Path(result.path).name}: n = {n:.4f}"
    if result.n_sigma is not None:
        title += f" ± {result.n_sigma:.4f}"
    ax.set_title(title)
    ax.set_ylabel("refraction angle (°)")
    ax.set_xlim(0, 90)
    ax.set_ylim(0, 95)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    ax_r.axhline(0.0, color="k", lw=0.8)
    ax_r.set_xlabel("incidence angle (°)")
    ax_r.set_ylabel("residual (°)")
    ax_r.grid(alpha=0.3)
    return fig


def critical_figure(result):
    """Each reading's ``n = 1/sin θc`` with its error bar, and the fitted n."""
    fig, (ax,) = _figure(1, 4.0)
    rows = result.rows
    k = [r["row"] for r in rows]
    ax.errorbar(k, [r["n_row"] for r in rows], yerr=[r["n_row_sigma"] for r in rows], fmt="o",
                capsize=3, label="n = 1/sin θc per reading")
    ax.axhline(result.n, color="C1", label=f"fit n = {result.n:.4f}")
    if result.n_sigma:
        ax.axhspan(result.n - result.n_sigma, result.n + result.n_sigma, color="C1", alpha=0.2)
    bad = [r for r in rows if r["flag"] != "ok"]
    if bad:
        ax.plot([r["row"] for r in bad], [r["n_row"] for r in bad], "o", ms=12, mfc="none",
                mec="C3", label="flagged")
    ax.set_xlabel("data row")
    ax.set_ylabel("refractive index")
    ax.set_title(f"{Path(result.path).name}: critical angle {result.critical_deg:.2f}°")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def mirrors_figure(result):
    """Counted images and the exact rule against the hinge angle; textbook curve too."""
    fig, (ax,) = _figure(1, 4.5)
    rows = result.rows
    th = np.linspace(20.0, 180.0, 400)
    ax.plot(th, 360.0 / th - 1.0, color="0.6", lw=1.0, label="textbook 360/θ − 1")
    ax.plot([r["angle_deg"] for r in rows], [r["expected"] for r in rows], "s", mfc="none",
            mec="C0", ms=9, label="exact rule (§7)")
    ax.plot([r["angle_deg"] for r in rows], [r["measured"] for r in rows], "o", color="C1",
            ms=4, label="counted")
    bad = [r for r in rows if r["flag"] != "ok"]
    if bad:
        ax.plot([r["angle_deg"] for r in bad], [r["measured"] for r in bad], "o", ms=14,
                mfc="none", mec="C3", label="disagrees")
    top = max(max(r["measured"] for r in rows), max(r["expected"] for r in rows))
    ax.set_ylim(0, top + 2)
    ax.set_xlabel("hinge angle θ (°)")
    ax.set_ylabel("images")
    ax.set_title(f"{Path(result.path).name}: two-mirror image count")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def plot_writer(kind: str, result, simulation=None):
    """``write(file)`` drawing the figure of ``kind`` (snell, critical, mirrors, prism)
    as PNG (for :func:`~optics_checks.files.write_together`).

    Raises
    ------
    PlotUnavailable
        matplotlib is missing.
    """
    from .prism import figure as prism_figure

    make = {"snell": snell_figure, "critical": critical_figure, "mirrors": mirrors_figure,
            "prism": prism_figure}[kind]
    fig = make(result, simulation) if kind == "snell" else make(result)
    return lambda f: fig.savefig(f, format="png", dpi=110)


def write_plot(kind: str, result, path: str | Path, simulation=None) -> None:
    """Draw the figure of ``kind`` and write it atomically (:func:`plot_writer`)."""
    atomic_write(path, plot_writer(kind, result, simulation))


__all__ = ["PlotUnavailable", "plot_writer", "save_atomic", "write_plot"]
