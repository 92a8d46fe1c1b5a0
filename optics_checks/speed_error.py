"""Speed against error for any renderer: ``optics-checks speed-error --impl X … --out DIR``.

Each scene (:data:`SCENES`: the soft shadow, and the ball-lens caustic of
:mod:`.speed_error_caustics`; :func:`register` adds one) is rendered by each implementation
at increasing sample counts. The error of every render is the RMSE, over the scene's
measured rows (the caustic: radii), against the **closed-form prediction of the model
the renderer implements** (never against another renderer's image):

* ``chapter`` (the reference tracer: the window light's N points, stratified): the limit
  ``kd·P·C·E`` with E the chapter's window-light integral, no emitter cosine
  (:func:`optics_checks.analytic.window_irradiance`, docs/chapter-formulas.md §10);
* ``grid`` (POV-Ray's ``area_light`` n×n): the limit of POV-Ray's rule, shading from the
  light's centre times the grid's visibility (:func:`optics_checks.analytic.grid_limit`);
* ``physical`` (Mitsuba, Cycles, LuxCore: the window as the renderer's rectangular area
  light of radiance C, samples per pixel): ``ρ/π·L·E`` with E Lambert's polygon formula on
  the part of the window the receiver sees past the occluder
  (:func:`optics_checks.analytic.polygon_lambert`).

Every render runs in a fresh subprocess, timed twice: the whole process (start-up, imports
and scene translation included) and the render call alone. The convergence slope is the
``scipy.stats.linregress`` slope of log RMSE against log samples (−½ for plain Monte Carlo,
steeper for stratified sampling; a renderer whose error levels off is biased against its
model). Output: ``DIR/index.html`` (one log-log plot and one table per scene),
``DIR/results.json`` and the PNGs.
"""

from __future__ import annotations

import html
import json
import math
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import safe_io

from .speed_error_caustics import CausticScene, Unsupported

#: Model of each implementation name speed-error knows how to drive.
MODELS = {"reference": "chapter", "povray": "grid", "mitsuba": "physical",
          "cycles": "physical", "luxcore": "physical"}
#: Python packages of the production renderers (their child may run in another Python).
PEER_PACKAGES = {"cycles": "bpy", "luxcore": "pyluxcore"}
#: Sample counts: light points (chapter), grid side n (grid), samples per pixel (physical).
COUNTS = {"chapter": (4, 16, 64, 256), "grid": (2, 4, 8, 16),
          "physical": (4, 16, 64, 256)}


@dataclass(frozen=True)
class SoftShadowScene:
    """A Lambertian floor z = 0 under a window light past an opaque half-plane occluder.

    The camera looks straight down from below the occluder, so every pixel is floor; the
    measured rows cross the penumbra. ``samples`` is substituted per render. The chapter
    and grid scenes use no attenuation (POV-Ray exports no pure 1/d²); a physical area
    light falls off radiometrically whatever the attenuation.
    """

    name: str
    albedo: float = 0.5
    window_centre: tuple[float, float, float] = (0.0, 0.0, 2.0)
    window_size: float = 1.0
    occluder_height: float = 1.0
    occluder_edge: float = 0.0
    camera_height: float = 0.9
    fov: float = 60.0
    width: int = 64
    height: int = 48
    rows: tuple[int, ...] = (12, 24, 36)

    def scene(self, model: str, count: int) -> dict[str, Any]:
        """The project-format scene dict for ``model`` at sample count ``count``."""
        a = self.window_size
        light: dict[str, Any] = {"type": "window", "center": list(self.window_centre),
                                 "axis1": [a, 0.0, 0.0], "axis2": [0.0, -a, 0.0],
                                 "color": [1.0, 1.0, 1.0], "attenuation": [1.0, 0.0, 0.0]}
        if model == "grid":
            light["grid"] = [count, count]
            light["strategy"] = "grid"
        else:
            light["samples"] = count
            light["strategy"] = "stratified"
        z = self.occluder_height
        return {
            "camera": {"position": [0.0, 0.0, self.camera_height], "look_at": [0.0, 0.0, 0.0],
                       "up": [0.0, 1.0, 0.0], "fov": self.fov},
            "image": {"width": self.width, "height": self.height, "max_depth": 2},
            "materials": {"floor": {"color": [self.albedo] * 3, "ka": 0.0, "kd": 1.0,
                                    "ks": 0.0},
                          "black": {"color": [0.0, 0.0, 0.0], "ka": 0.0, "kd": 0.0,
                                    "ks": 0.0}},
            "objects": [
                {"shape": "plane", "normal": [0.0, 0.0, 1.0], "point": [0.0, 0.0, 0.0],
                 "material": "floor"},
                {"shape": "box", "center": [self.occluder_edge - 50.0, 0.0, z + 0.005],
                 "size": [100.0, 100.0, 0.01], "material": "black"}],
            "lights": [light]}

    def model(self, impl: str) -> str:
        """The closed-form model ``impl`` is held to (:data:`MODELS`)."""
        return MODELS[impl]

    def counts(self, model: str) -> tuple[int, ...]:
        return COUNTS[model]

    def samples(self, model: str, count: int) -> int:
        return samples_of(model, count)

    def error(self, img: np.ndarray, model: str) -> float:
        """RMSE of the measured rows against :meth:`prediction`."""
        got = img[list(self.rows)].mean(axis=-1)
        return float(np.sqrt(np.mean((got - self.prediction(model)) ** 2)))

    def floor_points(self) -> np.ndarray:
        """Floor points (R, W, 3) seen through the pixel centres of :attr:`rows`."""
        t = math.tan(math.radians(self.fov) / 2.0)
        x = (2.0 * (np.arange(self.width) + 0.5) / self.width - 1.0) * t
        # rows count from the top; the image plane is h/w as tall as it is wide
        y = (1.0 - 2.0 * (np.asarray(self.rows) + 0.5) / self.height) * t \
            * self.height / self.width
        h = self.camera_height
        xx, yy = np.meshgrid(x * h, y * h)
        return np.stack([xx, yy, np.zeros_like(xx)], -1)

    def prediction(self, model: str) -> np.ndarray:
        """Predicted values (R, W) of the measured rows under ``model``."""
        from . import analytic

        occ = analytic.HalfPlaneOccluder(height=self.occluder_height, edge=self.occluder_edge)
        c = np.asarray(self.window_centre)
        a = self.window_size
        a1, a2 = np.array([a, 0.0, 0.0]), np.array([0.0, a, 0.0])
        n = np.array([0.0, 0.0, 1.0])
        pts = self.floor_points()
        out = np.zeros(pts.shape[:2])
        corners = np.array([c - a1 / 2 - a2 / 2, c + a1 / 2 - a2 / 2, c + a1 / 2 + a2 / 2,
                            c - a1 / 2 + a2 / 2])
        for idx in np.ndindex(out.shape):
            p = pts[idx]
            if model == "chapter":
                out[idx] = self.albedo * analytic.window_irradiance(
                    c, a1, a2, p, n, (1.0, 0.0, 0.0), occ)
            elif model == "grid":
                out[idx] = self.albedo * analytic.grid_limit(c, a1, a2, p, n, (1.0, 0.0, 0.0),
                                                             occ)
            else:  # the part of the window seen past the edge, Lambert's formula
                seen = analytic._clip_polygon(corners, p, occ.plane_normal(p))
                e = analytic.polygon_lambert(1.0, seen, p, n) if len(seen) >= 3 else 0.0
                out[idx] = self.albedo / math.pi * e
        return out


#: Scenes by name; :func:`register` adds more. A scene has ``name``, ``model(impl)`` (raising
#: :class:`.speed_error_caustics.Unsupported` with the reason), ``counts(model)``,
#: ``samples(model, count)``, ``scene(model, count)`` and ``error(image, model)``.
SCENES: dict[str, Any] = {}


def register(scene: Any) -> Any:
    """Add a scene to :data:`SCENES` (by its ``name``) and return it."""
    SCENES[scene.name] = scene
    return scene


register(SoftShadowScene("window-edge"))
register(CausticScene("ball-lens"))


# -- one render in this process (the subprocess side) ---------------------------------------
def render_once(impl: str, scene_dict: dict, count: int) -> np.ndarray:
    """The image of ``scene_dict`` by ``impl`` at sample count ``count`` (see :data:`MODELS`)."""
    from .scenes import write_scene

    if "photons" in scene_dict:  # the caustic scene (speed_error_caustics)
        from .speed_error_caustics import render_caustic

        return render_caustic(impl, scene_dict, count)
    model = MODELS[impl]
    w, h = scene_dict["image"]["width"], scene_dict["image"]["height"]
    if model != "physical":
        from .protocol import load_implementation

        adapter = load_implementation(impl)
        with tempfile.TemporaryDirectory() as tmp:
            path = write_scene(Path(tmp) / "scene.toml", scene_dict)
            return np.asarray(adapter.render(str(path), w, h), np.float64)
    from .adapters.scene_translation import translate

    if impl == "mitsuba":
        import mitsuba

        from .adapters.mitsuba_scene import scene_dict as mitsuba_dict

        mitsuba.set_variant("scalar_rgb")
        sc = mitsuba.load_dict(mitsuba_dict(scene_dict, w, h, spp=count, physical=True))
        return np.array(mitsuba.render(sc), np.float64)[..., :3]
    tr = translate(scene_dict, w, h, physical=True)
    if impl == "cycles":  # this process is already fresh: render in it, not in a grandchild
        from .adapters import cycles

        return cycles._render_here(tr, count, cycles.SEED)
    from .adapters import luxcore

    # the screen window moved one pixel down: LuxCore's one-pixel vertical shift
    # (docs/peers.md) would otherwise add a floor to the error
    return luxcore._render_here(tr, count, luxcore.SEED, True)


def _python(impl: str) -> str:
    """The interpreter of ``impl``'s timed child: the production renderers may live in a
    Python of their own (:func:`optics_checks.adapters.child_render.peer_python`)."""
    if impl in PEER_PACKAGES:
        from .adapters.child_render import peer_python

        return peer_python(PEER_PACKAGES[impl])[0]
    return sys.executable


def _child(argv: Sequence[str]) -> int:
    """``python -m optics_checks.speed_error IMPL SCENE_JSON COUNT OUT_NPY``: one timed render."""
    impl, scene_json, count, out = argv
    scene_dict = safe_io.read_json(scene_json, "speed-error scene")
    t0 = time.perf_counter()
    img = render_once(impl, scene_dict, int(count))
    np.save(out, img)
    print("\n" + json.dumps({"render_seconds": time.perf_counter() - t0}), flush=True)
    return 0


#: How the child's timing line begins (:func:`_child`'s JSON object).
TIMING_PREFIX = '{"render_seconds": '


# -- the study (the parent side) -----------------------------------------------------------
@dataclass
class Series:
    """One renderer on one scene: counts, RMSE, whole-process and render-only seconds."""

    impl: str
    model: str
    counts: list[int] = field(default_factory=list)
    rmse: list[float] = field(default_factory=list)
    process_s: list[float] = field(default_factory=list)
    render_s: list[float] = field(default_factory=list)
    #: Why this renderer has no series on this scene (None: it has one).
    skipped: str | None = None

    def slope(self) -> float | None:
        """Log-log slope of RMSE against samples (``scipy.stats.linregress``)."""
        from scipy.stats import linregress

        ok = [(c, e) for c, e in zip(self.counts, self.rmse, strict=True) if e > 0]
        if len(ok) < 2:
            return None
        c, e = np.log(np.array(ok, dtype=np.float64)).T
        return float(linregress(c, e).slope)


def samples_of(model: str, count: int) -> int:
    """Samples per pixel a count stands for (a grid of n is n² shadow rays)."""
    return count * count if model == "grid" else count


def measure(impl: str, scene: Any, counts: Sequence[int] | None = None,
            progress: Callable[[str], None] | None = None) -> Series:
    """Render ``scene`` by ``impl`` at each count in fresh processes; the error against its
    model (a series with ``skipped`` set when ``impl`` cannot render the scene)."""
    try:
        model = scene.model(impl)
    except Unsupported as exc:
        return Series(impl, "-", skipped=str(exc))
    series = Series(impl, model)
    with tempfile.TemporaryDirectory(prefix="speed-error-") as tmp:
        for count in counts or scene.counts(model):
            sj = Path(tmp) / "scene.json"
            sj.write_text(json.dumps(scene.scene(model, count)))
            out = Path(tmp) / "img.npy"
            t0 = time.perf_counter()
            proc = subprocess.run([_python(impl), "-m", "optics_checks.speed_error", impl,
                                   str(sj), str(count), str(out)],
                                  capture_output=True, text=True, check=False)
            whole = time.perf_counter() - t0
            if proc.returncode != 0:
                raise RuntimeError(f"{impl} at {count}: {proc.stderr.strip()[-400:]}")
            # ours is the last such line; a renderer may print around it (Mitsuba's
            # ptracer leaves its progress bar without a newline)
            at = proc.stdout.rfind(TIMING_PREFIX)
            if at < 0:
                raise RuntimeError(f"{impl} at {count}: no timing line in its output")
            inner = safe_io.parse_json(proc.stdout[at:].splitlines()[0],
                                       f"{impl}'s timing line")["render_seconds"]
            series.counts.append(scene.samples(model, count))
            series.rmse.append(scene.error(np.load(out), model))
            series.process_s.append(whole)
            series.render_s.append(inner)
            if progress:
                progress(f"{scene.name} {impl} {count}: rmse {series.rmse[-1]:.3g}, "
                         f"{whole:.2f} s whole, {inner:.2f} s render")
    return series


def plot(scene_name: str, series: list[Series], path: Path) -> bool:
    """Log-log RMSE against samples and against render time; False without matplotlib or
    when every renderer was skipped."""
    if all(s.skipped for s in series):
        return False
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for i, s in enumerate(series):
        if s.skipped:
            continue
        col = f"C{i}"
        ax1.loglog(s.counts, s.rmse, "o-", color=col, label=f"{s.impl} ({s.model})")
        ax2.loglog(s.process_s, s.rmse, "o-", color=col, label=f"{s.impl}, whole process")
        ax2.loglog(s.render_s, s.rmse, "x--", color=col, label=f"{s.impl}, render only")
    ax1.set(xlabel="samples (light points, grid n², spp; caustics: photons, light paths)",
            ylabel="RMSE vs closed form",
            title=scene_name)
    ax2.set(xlabel="seconds", ylabel="RMSE vs closed form", title="error against time")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def write_html(out: Path, results: dict[str, list[Series]], plots: dict[str, bool]) -> Path:
    """``out/index.html``: per scene, the plot and a table with each renderer's slope."""
    parts = ["<!doctype html><meta charset='utf-8'><title>speed against error</title>",
             "<h1>Speed against error</h1><p>RMSE against each renderer's closed-form "
             "model (chapter, grid or physical; see optics_checks/speed_error.py).</p>"]
    for name, series in results.items():
        parts.append(f"<h2>{html.escape(name)}</h2>")
        if plots.get(name):
            parts.append(f"<img src='{html.escape(name)}.png' alt='{html.escape(name)}'>")
        parts.append("<table border=1><tr><th>renderer</th><th>model</th><th>slope</th>"
                     "<th>samples</th><th>RMSE</th><th>whole process s</th>"
                     "<th>render s</th></tr>")
        for s in series:
            if s.skipped:
                parts.append(f"<tr><td>{html.escape(s.impl)}</td><td colspan=6>skipped: "
                             f"{html.escape(s.skipped)}</td></tr>")
                continue
            slope = s.slope()
            rows = "<br>".join(str(c) for c in s.counts)
            parts.append(
                f"<tr><td>{html.escape(s.impl)}</td><td>{s.model}</td>"
                f"<td>{'-' if slope is None else f'{slope:.2f}'}</td><td>{rows}</td>"
                f"<td>{'<br>'.join(f'{e:.3g}' for e in s.rmse)}</td>"
                f"<td>{'<br>'.join(f'{t:.2f}' for t in s.process_s)}</td>"
                f"<td>{'<br>'.join(f'{t:.2f}' for t in s.render_s)}</td></tr>")
        parts.append("</table>")
    path = out / "index.html"
    path.write_text("\n".join(parts), encoding="utf-8")
    return path


def run(impls: Sequence[str], out: str | Path, scenes: Sequence[str] | None = None,
        progress: Callable[[str], None] | None = None) -> Path:
    """The whole study: every scene × implementation; returns ``out/index.html``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    results: dict[str, list[Series]] = {}
    for name in scenes or list(SCENES):
        results[name] = [measure(impl, SCENES[name], progress=progress) for impl in impls]
    plots = {name: plot(name, s, out / f"{name}.png") for name, s in results.items()}
    (out / "results.json").write_text(json.dumps(
        {name: [dict(vars(s), slope=s.slope()) for s in ss] for name, ss in results.items()},
        indent=1), encoding="utf-8")
    return write_html(out, results, plots)


def add_parser(sub: Any) -> None:
    """The ``speed-error`` subcommand's parser, on ``optics-checks``' subparsers."""
    p = sub.add_parser("speed-error", help="error against the closed form per sample count "
                                             "and time, for one or more renderers")
    p.add_argument("--impl", action="append", required=True, metavar="NAME",
                   help=f"a renderer (repeatable): {', '.join(MODELS)}")
    p.add_argument("--scene", action="append", metavar="NAME",
                   help="a scene (repeatable; default: all of them)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="index.html, results.json and the plots go here")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines")


def main(args: Any) -> int:
    """Run the ``speed-error`` subcommand; exit 2 on a bad ``--impl`` or ``--scene``."""
    for impl in args.impl:
        if impl not in MODELS:
            print(f"optics-checks speed-error: --impl {impl!r}: not one of "
                  f"{', '.join(MODELS)}", file=sys.stderr)
            return 2
    for name in args.scene or []:
        if name not in SCENES:
            print(f"optics-checks speed-error: --scene {name!r}: not one of "
                  f"{', '.join(SCENES)}", file=sys.stderr)
            return 2
    say = None if args.quiet else (lambda line: print(line, file=sys.stderr))
    try:
        path = run(args.impl, args.out, args.scene, progress=say)
    except (RuntimeError, ValueError) as exc:  # a render that failed or said nothing usable
        print(f"optics-checks speed-error: {str(exc).splitlines()[-1]}", file=sys.stderr)
        return 1
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(_child(sys.argv[1:]))
