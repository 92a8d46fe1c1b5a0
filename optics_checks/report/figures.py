"""The pictures of each check in a report, written beside ``index.html``.

For a render check, each image the implementation rendered is shown next to the reference
tracer's render of the same scene file (the project's oracle, bit-checked against
POV-Ray), with the |Δ| map and FLIP's error map and mean between them; a failing check's
own diagnostic (its image with the prediction or the failing pixels drawn over it) is
shown as well. An implementation with ``sample_sphere`` gets the sampling histograms.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from . import images
from .run import RecordedRun, Rendered

#: Renders shown per check (the rest are counted, not drawn).
MAX_RENDERS = 6
#: Samples of the sampling plot (seed 1, the chi-square test's first seed).
PLOT_SAMPLES = 200_000


@dataclasses.dataclass
class Panel:
    """One captioned picture, ``src`` relative to the report folder."""

    src: str
    caption: str


@dataclasses.dataclass
class Figure:
    """A row of panels about one scene (or one plot)."""

    title: str
    panels: list[Panel]
    note: str = ""


def _stem(*parts: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in "-".join(parts))


def _reference_renderer(run: RecordedRun):
    """The reference adapter's ``render`` (None when unavailable)."""
    from ..adapters.reference import ReferenceAdapter

    if getattr(run.subject, "is_reference", False) \
            or type(getattr(run.subject, "impl", None)) is ReferenceAdapter:
        return None  # the implementation is the reference: compare with itself
    ref = ReferenceAdapter()
    return getattr(ref, "render", None)


def _render_again(render, r: Rendered) -> np.ndarray:
    with tempfile.TemporaryDirectory(prefix="optics_checks_report_") as tmp:
        path = Path(tmp) / f"{r.scene}.toml"
        path.write_text(r.text, encoding="utf-8")
        return np.asarray(render(str(path), r.width, r.height), dtype=np.float64)


def render_figures(run: RecordedRun, out: Path, with_flip: bool) -> dict[str, list[Figure]]:
    """Write the pictures of every check into ``out/img`` and describe them, per check."""
    img_dir = out / "img"
    img_dir.mkdir(parents=True, exist_ok=True)
    figures: dict[str, list[Figure]] = {}
    reference = _reference_renderer(run)
    by_check: dict[str, list[Rendered]] = {}
    for r in run.subject.rendered:
        by_check.setdefault(r.check, []).append(r)
    for check, renders in by_check.items():
        figs = figures.setdefault(check, [])
        for i, r in enumerate(renders[:MAX_RENDERS]):
            stem = _stem(check, str(i), r.scene)
            images.write_image(img_dir / f"{stem}.png", r.image)
            ref = r.image if reference is None else _render_again(reference, r)
            images.write_image(img_dir / f"{stem}-ref.png", ref)
            top = images.write_diff(img_dir / f"{stem}-diff.png", r.image, ref)
            panels = [Panel(f"img/{stem}.png", "implementation"),
                      Panel(f"img/{stem}-ref.png", "reference tracer"),
                      Panel(f"img/{stem}-diff.png", f"|Δ|, log scale 1e-7 … {top:.3g}")]
            if with_flip:
                mean = images.write_flip(img_dir / f"{stem}-flip.png", ref, r.image)
                panels.append(Panel(f"img/{stem}-flip.png", f"FLIP (HDR), mean {mean:.4g}"))
            figs.append(Figure(f"scene {r.scene} ({r.width}×{r.height})", panels))
        if len(renders) > MAX_RENDERS:
            figs[-1].note = f"{len(renders) - MAX_RENDERS} more renders not shown"
    for check, paths in run.diagnostics.items():
        if paths:
            figures.setdefault(check, []).append(Figure(
                "the check's diagnostic: its image with the prediction / failing pixels "
                "drawn over it (magenta: predicted, green: measured)",
                [Panel(f"artifacts/{p.name}", p.name) for p in paths]))
    return figures


def sampling_figure(run: RecordedRun, out: Path) -> Figure | None:
    """Histograms of the implementation's sphere samples (None if it has no sampler);
    a figure with a note saying how to get matplotlib when it is missing."""
    if "sample_sphere" not in run.subject.capabilities:
        return None
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return Figure("sampling", [], images.PLOTS_MISSING)
    u = np.random.default_rng(1).random((PLOT_SAMPLES, 2))
    u = np.minimum(run.subject.exact(u), np.nextafter(1.0, 0.0, dtype=run.subject.dtype))
    try:
        v = run.subject.sample_sphere(u)
    except Exception as exc:  # the implementation's failure is reported by the checks
        return Figure("sampling", [], f"sample_sphere raised {type(exc).__name__}: {exc}")
    (out / "img").mkdir(parents=True, exist_ok=True)
    images.write_sampling_plot(out / "img" / "sampling.png", v)
    return Figure("sphere sampling: histograms against the uniform density",
                  [Panel("img/sampling.png", "cos θ and φ of the samples; grey: uniform ± 2σ")])
