"""The pictures of each check in a report, written beside ``index.html``.

For a render check, each image the implementation rendered is shown next to the reference
tracer's render of the same scene file (the project's oracle, bit-checked against
POV-Ray), with the |Δ| map and FLIP's error map and mean between them; a failing check's
own diagnostic (its image with the prediction or the failing pixels drawn over it) is
shown as well. Each scene carries its own verdict, failing scenes first; the implementation's
image flips to the reference's on a click (A/B); the |Δ| map has its colour bar. An
implementation with ``sample_sphere`` gets 2-D (cos θ, φ) maps of its samples (observed,
expected, residual) and the 1-D histograms.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from . import images
from .run import RecordedRun, Rendered

#: Renders shown per check (the rest are counted, not drawn).
MAX_RENDERS = 6
#: FLIP maps per failing check: its first failing scene (FLIP took 7 s per 96×72 image
#: on the loaded development machine, more than most checks; |Δ| is drawn for every scene).
MAX_FLIP = 1
#: Samples of the sampling plot (seed 1, the chi-square test's first seed).
PLOT_SAMPLES = 200_000


@dataclasses.dataclass
class Panel:
    """One captioned picture, ``src`` relative to the report folder; ``ticks`` (position in
    [0, 1], label) put a colour bar under it; ``alternate`` makes it an A/B toggle with that
    second picture (``(src, caption)``)."""

    src: str
    caption: str
    ticks: list[tuple[float, str]] | None = None
    alternate: tuple[str, str] | None = None
    bar: str = "img/diff-colour-bar.png"


@dataclasses.dataclass
class Figure:
    """A row of panels about one scene (or one plot); ``status`` is the scene's verdict
    (``passed``, ``failed``, …) or ``""`` when the check does not judge scenes one by one."""

    title: str
    panels: list[Panel]
    note: str = ""
    scene: str = ""
    status: str = ""
    why: str = ""


#: The |Δ| colour bar, written once per report (:attr:`Panel.bar`'s default).
COLOUR_BAR = "img/diff-colour-bar.png"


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


def scene_statuses(result: dict[str, Any], scenes: list[str],
                   diagnostics: list[Path]) -> dict[str, tuple[str, str]]:
    """Verdict per scene of a render check: ``scene -> (status, message)``.

    From the result's ``scenes`` entries when the check reports them; else, for a check
    that passed, every scene passed; for one that failed, the scenes it saved a diagnostic
    for failed and the others passed, provided it saved one at all (the render checks save
    one per failing scene); otherwise the scenes are not judged one by one (``""``).
    """
    given = result.get("scenes")
    if given:
        return {str(e.get("scene")): (str(e.get("status", "")), str(e.get("message") or ""))
                for e in given if isinstance(e, dict)}
    status = result.get("status")
    if status in ("passed", "skipped"):
        return {sc: (status, "") for sc in scenes}
    # save_failure names a diagnostic IMPL-CHECK_SCENE-diagnostic.png
    stems = [p.name.removesuffix("-diagnostic.png") for p in diagnostics]
    if status == "failed" and stems:
        return {sc: ("failed", "diagnostic saved")
                if any(st.endswith(("_" + sc, "-" + sc)) for st in stems)
                else ("passed", "no diagnostic saved") for sc in scenes}
    return {sc: ("", "") for sc in scenes}


def render_figures(run: RecordedRun, out: Path, with_flip: bool,
                   results: dict[str, dict[str, Any]] | None = None) -> dict[str, list[Figure]]:
    """Write the pictures of every check into ``out/img`` and describe them, per check.

    ``results`` (the run record's entries by check name) give each scene its verdict; the
    reference tracer renders a scene again (once per scene and size) only for a failing
    check, a passing check of another implementation shows its renders alone;
    FLIP runs on the first failing scene of each failed check only (:data:`MAX_FLIP`; |Δ|
    shows where the others differ, and equal images need no FLIP).
    """
    results = results or {}
    img_dir = out / "img"
    img_dir.mkdir(parents=True, exist_ok=True)
    images.write_colour_bar(out / COLOUR_BAR)
    figures: dict[str, list[Figure]] = {}
    reference = _reference_renderer(run)
    again: dict[tuple[str, int, int], np.ndarray] = {}  # the same scene for several checks
    by_check: dict[str, list[Rendered]] = {}
    for r in run.subject.rendered:
        by_check.setdefault(r.check, []).append(r)
    for check, renders in by_check.items():
        figs = figures.setdefault(check, [])
        result = results.get(check, {})
        verdicts = scene_statuses(result, [r.scene for r in renders],
                                  run.diagnostics.get(check, []))
        # failing scenes first: they are what the reader came for
        shown = sorted(renders, key=lambda r: verdicts.get(r.scene, ("", ""))[0] != "failed")
        failing = result.get("status") in ("failed", "error")
        flip_here = with_flip and failing
        flipped = 0
        for i, r in enumerate(shown[:MAX_RENDERS]):
            stem = _stem(check, str(i), r.scene)
            images.write_image(img_dir / f"{stem}.png", r.image)
            status, why = verdicts.get(r.scene, ("", ""))
            if reference is not None and not failing and result.get("status") is not None:
                # a passing check: its render alone (rendering the reference again would
                # cost as much as the check did)
                figs.append(Figure(f"scene {r.scene} ({r.width}×{r.height})",
                                   [Panel(f"img/{stem}.png", "implementation")],
                                   scene=r.scene, status=status, why=why))
                continue
            if reference is None:
                ref = r.image
            else:
                key = (r.text, r.width, r.height)
                if key not in again:
                    again[key] = _render_again(reference, r)
                ref = again[key]
            images.write_image(img_dir / f"{stem}-ref.png", ref)
            top = images.write_diff(img_dir / f"{stem}-diff.png", r.image, ref)
            panels = [Panel(f"img/{stem}.png", "A: implementation (click: B)",
                            alternate=(f"img/{stem}-ref.png", "B: reference tracer (click: A)")),
                      Panel(f"img/{stem}-ref.png", "reference tracer"),
                      Panel(f"img/{stem}-diff.png", f"|Δ|, log scale 1e-7 … {top:.3g}",
                            ticks=images.diff_ticks(top))]
            if flip_here and status in ("failed", "error", "") and flipped < MAX_FLIP:
                flipped += 1
                mean = images.write_flip(img_dir / f"{stem}-flip.png", ref, r.image)
                panels.append(Panel(f"img/{stem}-flip.png", f"FLIP (HDR), mean {mean:.4g}"))
            figs.append(Figure(f"scene {r.scene} ({r.width}×{r.height})", panels,
                               scene=r.scene, status=status, why=why))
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
    """2-D (cos θ, φ) maps and 1-D histograms of the implementation's sphere samples (None
    if it has no sampler); a figure with a note saying how to get matplotlib without it."""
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
    m = images.write_sampling_maps(out / "img", v)
    images.write_sampling_plot(out / "img" / "sampling.png", v)
    counts = [(0.0, "0"), (1.0, f"{m['top']:.0f}")]
    sigma = [(0.0, f"−{m['span']:g}σ"), (0.5, "0"), (1.0, f"+{m['span']:g}σ")]
    rows, cols = m["cells"]
    return Figure("sphere sampling: 2-D maps and histograms against the uniform density", [
        Panel("img/sampling-observed.png", f"observed: {m['n']} samples (seed 1) in {rows} φ "
              f"× {cols} cos θ cells (the χ² grid); φ up, cos θ across", counts,
              bar="img/sampling-counts-bar.png"),
        Panel("img/sampling-expected.png", "expected: uniform density, equal-area cells",
              counts, bar="img/sampling-counts-bar.png"),
        Panel("img/sampling-residual.png", f"residual (obs − exp)/√exp: "
              f"{m['beyond_4_sigma']:.2%} of the cells beyond ±4σ (uniform: ~0.01 %)", sigma,
              bar="img/sampling-residual-bar.png"),
        Panel("img/sampling.png", "cos θ and φ of the samples; grey: uniform ± 2σ")],
        note="" if m["beyond_4_sigma"] < 0.01 else
        "the residual map is far from white noise: the samples are not uniform on the sphere")
