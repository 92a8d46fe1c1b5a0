"""``reference-tracer golden check --report DIR``: the golden cases as one HTML page.

Each case is a row of four pictures, tracer | POV-Ray | |Δ| | FLIP, with its tolerance
class, status and numbers; the pixels the class does not compare are marked in cyan on
the |Δ| map (``exact-contact``: pixels that differ and that POV-Ray's distance tolerances
explain, :func:`reference_tracer.povray.tolerances.contact_pixels`; ``masked``: pixels
outside the agreement mask, :func:`reference_tracer.povray.golden.agreement_mask`).
The page is self-contained (inline CSS, PNGs beside it, no URL outside the folder).

FLIP (NVIDIA's perceptual difference; PyPI ``flip-evaluator``, the ``[report]`` extra)
runs in HDR mode on the linear images with its exposure range pinned to
:data:`FLIP_HDR_PARAMETERS` (left automatic, FLIP picks ranges such as 1.4 → 24 stops on
mostly black images). Without FLIP the page says how to install it.
"""

from __future__ import annotations

import html
import os
import tempfile
from pathlib import Path

import numpy as np

from ..compare import LSB2, heatmap, pixel_error
from ..image import atomic_write, quantize, read_png, srgb_encode
from ..render import render
from . import golden
from .tolerances import contact_pixels

#: FLIP HDR exposures: one per stop, from 2 stops under to 6 over a linear white of 1.
FLIP_HDR_PARAMETERS = {"startExposure": -2.0, "stopExposure": 6.0, "numExposures": 9}
#: Colour of the pixels a tolerance class leaves out of the comparison.
EXCLUDED_RGB = (0.0, 1.0, 1.0)
FLIP_MISSING = ("FLIP maps need the report extra: pip install 'reference-tracer[report]' "
                "(PyPI flip-evaluator)")

CSS = """
body{font:14px/1.45 system-ui,sans-serif;margin:0;color:#1d2330;background:#f6f7f9}
header{padding:18px 28px;background:#1d2330;color:#fff}header h1{margin:0;font-size:20px}
main{padding:12px 28px 40px}
table{border-collapse:collapse;background:#fff;font-size:13px}
th,td{border:1px solid #d8dce3;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#eceff4}td.num{text-align:right;font-family:ui-monospace,monospace}
.pass{background:#1e7d32;color:#fff}.fail{background:#c62828;color:#fff}
.status{padding:1px 7px;border-radius:3px;font-weight:600;font-size:12px}
section{background:#fff;border:1px solid #d8dce3;border-radius:6px;padding:10px 14px;
margin:12px 0}
.figrow{display:flex;flex-wrap:wrap;gap:10px}figure{margin:0}
figure img{image-rendering:pixelated;width:200px;border:1px solid #ccc;background:#000}
figcaption{font-size:12px;color:#555;max-width:200px}.note{color:#7a5b00}
"""


def _png8(path: Path, rgb01: np.ndarray) -> None:
    import png

    q = quantize(np.clip(rgb01, 0.0, 1.0), 8)
    h, w, _ = q.shape
    writer = png.Writer(w, h, bitdepth=8, greyscale=False)
    atomic_write(path, lambda fh: writer.write_array(fh, q.reshape(-1)))


def excluded_pixels(c: golden.Case, root: Path, ours: np.ndarray, pov: np.ndarray
                    ) -> np.ndarray:
    """(H, W) bool: the pixels the case's tolerance class does not compare."""
    scene = c.load(root)
    if c.tolerance == "masked":
        return ~golden.agreement_mask(scene, c.mask)
    if c.tolerance == "exact-contact":
        return (pixel_error(ours, pov) > LSB2 + 1e-12) & contact_pixels(scene).any
    return np.zeros(ours.shape[:2], dtype=bool)


def flip_hdr(reference: np.ndarray, test: np.ndarray) -> tuple[np.ndarray, float] | None:
    """FLIP error map (magma, H×W×3) and mean, HDR mode, pinned exposures; None without FLIP."""
    try:
        import flip_evaluator as flip
    except ImportError:
        return None
    err, mean, _ = flip.evaluate(np.ascontiguousarray(reference, dtype=np.float32),
                                 np.ascontiguousarray(test, dtype=np.float32), "HDR",
                                 parameters=dict(FLIP_HDR_PARAMETERS))
    return np.asarray(err), float(mean)


def _case_section(c: golden.Case, r: golden.CaseResult, root: Path, img_dir: Path) -> str:
    pov = read_png(c.paths(root)[1])
    ours = quantize(render(c.load(root), workers=1)[0]) / 65535.0
    excluded = excluded_pixels(c, root, ours, pov)
    diff = heatmap(ours, pov)
    diff[excluded] = EXCLUDED_RGB
    _png8(img_dir / f"{c.name}-tracer.png", srgb_encode(ours))
    _png8(img_dir / f"{c.name}-povray.png", srgb_encode(pov))
    _png8(img_dir / f"{c.name}-diff.png", diff)
    worst = float(pixel_error(ours, pov)[~excluded].max()) if (~excluded).any() else 0.0
    panels = [("tracer", f"{c.name}-tracer.png"), ("POV-Ray 3.7", f"{c.name}-povray.png"),
              (f"|Δ| (log, 0.5 LSB16 … max); cyan: {int(excluded.sum())} px not compared",
               f"{c.name}-diff.png")]
    flip = flip_hdr(pov, ours)
    flip_text = "–"
    if flip is not None:
        _png8(img_dir / f"{c.name}-flip.png", flip[0])
        flip_text = f"{flip[1]:.4g}"
        panels.append((f"FLIP (HDR, pinned exposures), mean {flip_text}", f"{c.name}-flip.png"))
    cmp = r.comparison
    status = "pass" if r.passed else "fail"
    facts = [("class", c.tolerance + (f" (mask {c.mask})" if c.tolerance == "masked" else "")),
             ("size", f"{c.width}×{c.height}"),
             ("compared", f"{cmp.compared} of {r.pixels} px" if cmp else "–"),
             ("worst |Δ| compared", f"{worst:.3g} ({worst * 65535:.1f} LSB16)"),
             ("within 2 LSB16", f"{100 * cmp.fraction_within:.3f} %" if cmp else "–"),
             ("POV-Ray re-render", "–" if r.povray_lsb is None else f"{r.povray_lsb} LSB16"),
             ("FLIP mean", flip_text)]
    probs = "".join(f'<p class="note">{html.escape(p)}</p>' for p in r.problems)
    figs = "".join(f'<figure><img src="img/{html.escape(src)}" alt="{html.escape(cap)}">'
                   f"<figcaption>{html.escape(cap)}</figcaption></figure>" for cap, src in panels)
    table = "".join(f"<tr><th>{k}</th><td>{html.escape(v)}</td></tr>" for k, v in facts)
    return (f'<section id="case-{html.escape(c.name)}" data-case="{html.escape(c.name)}" '
            f'data-status="{status}"><h2>{html.escape(c.name)} <span class="status {status}">'
            f"{status}</span></h2><p>{html.escape(c.exercises)}</p>"
            f'<div class="figrow"><table>{table}</table>{figs}</div>{probs}</section>')


def write_golden_report(results: list[golden.CaseResult], out: str | Path,
                        root: Path = golden.DEFAULT_ROOT) -> Path:
    """Write ``out/index.html`` and ``out/img/`` for checked golden cases; return the page."""
    out = Path(out)
    img_dir = out / "img"
    img_dir.mkdir(parents=True, exist_ok=True)
    cases = {c.name: c for c in golden.read_manifest(root).cases}
    sections = [_case_section(cases[r.name], r, root, img_dir) for r in results]
    n_pass = sum(r.passed for r in results)
    note = "" if flip_hdr(np.zeros((8, 8, 3)), np.zeros((8, 8, 3))) is not None else (
        f'<p class="note">{html.escape(FLIP_MISSING)}</p>')
    rows = "".join(
        f'<tr><td><a href="#case-{html.escape(r.name)}">{html.escape(r.name)}</a></td>'
        f"<td>{html.escape(cases[r.name].tolerance)}</td>"
        f'<td><span class="status {"pass" if r.passed else "fail"}">'
        f'{"pass" if r.passed else "fail"}</span></td>'
        f'<td class="num">{"–" if r.comparison is None else f"{r.comparison.max:.3g}"}</td>'
        f"</tr>" for r in results)
    text = (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
            f"<title>golden images</title><style>{CSS}</style></head><body><header><h1>"
            f"golden images: tracer against POV-Ray 3.7</h1><div>{n_pass} of {len(results)} "
            f"cases pass</div></header><main>{note}<table id=\"cases\"><tr><th>case</th>"
            f"<th>class</th><th>status</th><th>worst |Δ| compared</th></tr>{rows}</table>"
            f"{''.join(sections)}</main></body></html>\n")
    fd, tmp = tempfile.mkstemp(prefix=".index.html.", dir=out)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, out / "index.html")
    except BaseException:
        os.unlink(tmp)
        raise
    return out / "index.html"
