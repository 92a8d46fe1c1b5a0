"""Shared machinery of the render-physics checks: camera model, rendering, tolerances, artefacts.

* :class:`View` is the project's camera (docs/scene-format.md ``[camera]``; POV-Ray 3.7's,
  docs/povray-semantics.md §1): a pinhole sampled at pixel centres with a horizontal field
  of view. Checks predict pixel positions with :meth:`View.rays` and :meth:`View.project`,
  written here from the documented formulas (no implementation is imported).
* :func:`render_all` writes scene dicts (:mod:`optics_checks.scenes`) to a temporary
  directory and renders them through the protocol; images are cached in the run context
  (:class:`optics_checks.context.RunContext`, one per run), so :mod:`.render_energy_bound`
  re-reads the other checks' images.
* :func:`pixel_tolerance` is the tolerance of a rendered value: half the implementation's
  declared output step (``render_quantum``, 1/65535 for a 16-bit PNG, 0 for a float image)
  plus 64 single-precision roundings of the value (POV-Ray's colours are float32).
* :func:`save_failure` writes the image (16-bit linear PNG) and an annotated 8-bit
  diagnostic with the predicted edges drawn in, to the run context's artefact directory
  (the CLI's ``--artifacts DIR`` or the report's folder, else a fresh temporary directory;
  never the working directory), and records them as the check's ``artefacts``. The
  rendered scene it shows (the same image, else the one ``name`` ends with) is judged
  failed, so the checks' per-scene results
  (:meth:`optics_checks.context.RunContext.take_scenes`) need no code in the checks.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import scenes
from ..context import context_of
from ..files import write_linear_png16, write_preview_png8
from ..protocol import ProtocolError, Subject
from ..registry import SceneRefused, SkipCheck
from ..results import Outcome, worst_case

#: Relative tolerance of a rendered value: 64 roundings of float32 (2⁻²⁴ each).
REL_TOL = 64.0 * 2.0**-24



@dataclass(frozen=True)
class View:
    """A pinhole camera: ``position``, ``look_at``, ``up`` (sky) and horizontal ``fov`` (deg)."""

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]
    up: tuple[float, float, float]
    fov: float

    def table(self) -> dict[str, Any]:
        """The scene file's ``[camera]`` table."""
        return scenes.camera(self.position, self.look_at, self.up, self.fov)

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Unit view direction ``d``, right ``r = d × up / |…|`` and up ``u = r × d``."""
        d = np.subtract(self.look_at, self.position, dtype=np.float64)
        d /= np.linalg.norm(d)
        r = np.cross(d, np.asarray(self.up, dtype=np.float64))
        r /= np.linalg.norm(r)
        return d, r, np.cross(r, d)

    def focal(self, width: int, height: int) -> float:
        # docs/povray-semantics.md §1: dl = (W/H) / (2 tan(fov/2)), image plane of width W/H
        return (width / height) / (2.0 * math.tan(math.radians(self.fov) / 2.0))

    def rays(self, width: int, height: int) -> np.ndarray:
        """Unit directions (H, W, 3) through the pixel centres.

        Pixel (col i, row j from the top): ``x0 = (i + ½)/W − ½``, ``y0 = ½ − (j + ½)/H``,
        direction ``normalize(dl·d + x0·(W/H)·r + y0·u)`` (docs/povray-semantics.md §1).
        """
        d, r, u = self.basis()
        aspect = width / height
        x0 = (np.arange(width) + 0.5) / width - 0.5
        y0 = 0.5 - (np.arange(height) + 0.5) / height
        v = (self.focal(width, height) * d[None, None, :]
             + (x0 * aspect)[None, :, None] * r[None, None, :]
             + y0[:, None, None] * u[None, None, :])
        return v / np.linalg.norm(v, axis=2, keepdims=True)

    def project(self, points: np.ndarray, width: int, height: int) -> np.ndarray:
        """Continuous pixel coordinates (N, 2) = (col, row) of world points (N, 3).

        The inverse of :meth:`rays`: a pixel centre projects to integer (i, j).
        """
        d, r, u = self.basis()
        v = np.atleast_2d(np.asarray(points, dtype=np.float64)) - np.asarray(self.position)
        depth = v @ d
        dl = self.focal(width, height)
        x0 = dl * (v @ r) / depth / (width / height)
        y0 = dl * (v @ u) / depth
        return np.stack([(x0 + 0.5) * width - 0.5, (0.5 - y0) * height - 0.5], axis=1)

    def floor_points(self, width: int, height: int, z: float = 0.0) -> np.ndarray:
        """Where each pixel's ray meets the plane ``z`` (H, W, 3); NaN where it never does."""
        dirs = self.rays(width, height)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (z - self.position[2]) / dirs[..., 2]
        t = np.where(t > 0, t, np.nan)
        return np.asarray(self.position)[None, None, :] + t[..., None] * dirs

    def footprint(self, width: int, height: int, z: float = 0.0) -> float:
        """Size of one pixel on the plane ``z`` at the image centre (a top-down view is
        uniform: the floor is parallel to the image plane)."""
        dist = abs(self.position[2] - z)
        return 2.0 * dist * math.tan(math.radians(self.fov) / 2.0) / width


#: What the per-pixel closed-form checks add to their message about their bound.
PIXEL_TOLERANCE_NOTE = "; tolerance: half an output step + 64 float32 roundings per pixel"


def require_render_model(s: Subject, *limits: str) -> None:
    """Skip when the implementation declares any of ``limits`` in ``render_limits`` (a
    rule of the chapter's model it cannot express, e.g. ``chapter_shading``,
    ``fresnel_free_glass``), with the first such declared reason."""
    declared = getattr(s.impl, "render_limits", None) or {}
    for limit in limits:
        if declared.get(limit):
            raise SkipCheck(declared[limit])


def quantum(s: Subject) -> float:
    """The declared step of rendered values (``render_quantum``, default 0: float output)."""
    return float(getattr(s.impl, "render_quantum", 0.0) or 0.0)


def convention(s: Subject, name: str, default: str, allowed: Sequence[str]) -> str:
    """The implementation's declared ``conventions[name]`` (``default`` if undeclared).

    Raises
    ------
    ValueError
        For a declared value outside ``allowed``.
    """
    value = (getattr(s.impl, "conventions", None) or {}).get(name, default)
    if value not in allowed:
        raise ValueError(f"conventions[{name!r}] = {value!r}; expected one of {list(allowed)}")
    return value


def pixel_tolerance(s: Subject, value: np.ndarray | float) -> np.ndarray:
    """Allowed |rendered − predicted|: half an output step plus :data:`REL_TOL` ×
    max(|value|, 10⁻³) (the floor keeps the bound of a float renderer's black pixels > 0)."""
    v = np.abs(np.asarray(value, dtype=np.float64))
    return 0.5 * quantum(s) + REL_TOL * np.maximum(v, 1e-3)


def render_all(s: Subject, named: Mapping[str, dict[str, Any]]) -> dict[str, np.ndarray]:
    """Render scene dicts (each at its own ``image`` size) through ``s``; cached in the run
    context bound to ``s``.

    Every scene a render check writes is legal (each field inside its documented range),
    and the protocol asks for an image of each: a scene the implementation raises on is
    refused, the others are still rendered, and then
    :class:`~optics_checks.registry.SceneRefused` names every refused scene with its
    exception (the run reports the check *failed*). :class:`~optics_checks.protocol.SkipCheck`
    from an adapter (a scene it cannot render) skips the calling check, and a
    :class:`~optics_checks.protocol.ProtocolError` (a wrong shape) ends it as an ``error``.
    """
    ctx = context_of(s)
    cache = ctx.cache
    out = {}
    refused: dict[str, Exception] = {}
    with tempfile.TemporaryDirectory(prefix="optics_checks_") as tmp:
        for name, sc in named.items():
            text = scenes.to_toml(sc)
            w, h = int(sc["image"]["width"]), int(sc["image"]["height"])
            key = (text, w, h)
            if key not in cache:
                path = scenes.write_scene(Path(tmp) / f"{name}.toml", sc)
                try:
                    img = s.render(path, w, h)
                except (SkipCheck, ProtocolError):
                    raise
                except Exception as exc:  # noqa: BLE001 - a legal scene refused: a failure
                    refused[name] = exc
                    continue
                img.setflags(write=False)
                cache[key] = img
            out[name] = cache[key]
            ctx.scene_rendered(name, out[name])
    if refused:
        raise SceneRefused(refused)
    return out


#: Colours of the diagnostic marks: prediction, measurement.
PREDICTED = (1.0, 0.0, 1.0)
MEASURED = (0.0, 1.0, 0.0)


def save_failure(s: Subject, name: str, img: np.ndarray,
                 marks: Sequence[tuple[np.ndarray, tuple[float, float, float]]] = ()) -> str:
    """Save ``img`` and an annotated diagnostic; return a sentence naming the files.

    Parameters
    ----------
    name : str
        File stem (check and scene).
    marks : sequence of (mask, rgb)
        Boolean (H, W) masks painted in the given colour on the diagnostic (e.g. the
        predicted edge in :data:`PREDICTED`).
    """
    ctx = context_of(s)
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{s.name}-{name}")
    write_linear_png16(ctx.artifact_path(f"{stem}.png"), img)
    top = float(np.max(img)) if np.max(img) > 0 else 1.0
    diag = np.clip(img / top, 0.0, 1.0).copy()
    for mask, rgb in marks:
        diag[np.asarray(mask, dtype=bool)] = rgb
    write_preview_png8(ctx.artifact_path(f"{stem}-diagnostic.png"), diag)
    about = ctx.scene_of(img, name)  # the rendered scene this diagnostic shows
    if about is not None:
        ctx.judge_scene(about, False, message=f"diagnostic {stem}-diagnostic.png")
    return f"image and diagnostic saved as {ctx.shown_dir() / stem}.png, {stem}-diagnostic.png"


def judge_pixels(s: Subject, name: str, img: np.ndarray, pred: np.ndarray, label: str
                 ) -> Outcome:
    """Every pixel of ``img`` (H, W, 3) against ``pred`` within :func:`pixel_tolerance`
    (a non-finite pixel is an infinite error), one case per pixel (its worst channel); on
    a failure the image and a diagnostic marking the failing pixels are saved as ``name``.
    Returns the :class:`~optics_checks.results.Outcome`."""
    h, w = img.shape[:2]
    err = np.where(np.isfinite(img), np.abs(img - pred), np.inf)
    tol = pixel_tolerance(s, pred)
    rows, cols = np.divmod(np.arange(h * w), w)
    out = worst_case(err.reshape(-1, 3).max(axis=1), tol.reshape(-1, 3).max(axis=1),
                     {"row": rows, "col": cols, "rendered": img.reshape(-1, 3),
                      "predicted": pred.reshape(-1, 3)}, label)
    if not out.passed:
        out.message += "; " + save_failure(s, name, img, [((err > tol).any(axis=2), PREDICTED)])
    return out


def circle_mask(view: View, width: int, height: int, centre: Sequence[float], radius: float,
                z: float = 0.0) -> np.ndarray:
    """Pixels (H, W) whose footprint the circle of ``radius`` about ``centre`` (on plane z)
    crosses: the predicted edge for a diagnostic."""
    p = view.floor_points(width, height, z)
    rho = np.hypot(p[..., 0] - centre[0], p[..., 1] - centre[1])
    return np.abs(rho - radius) <= 0.75 * view.footprint(width, height, z)


def column_mask(width: int, height: int, cols: Sequence[float],
                rows: Sequence[int] | None = None) -> np.ndarray:
    """Pixels in the (rounded) columns ``cols`` (all rows, or ``rows``): a vertical line."""
    m = np.zeros((height, width), dtype=bool)
    rr = slice(None) if rows is None else list(rows)
    for c in cols:
        if math.isfinite(c):
            m[rr, int(np.clip(round(c), 0, width - 1))] = True
    return m
