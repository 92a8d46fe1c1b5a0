"""Time to error on the soft-shadow reference scene, against POV-Ray, and scaling.

**The scene** is ``reference-sphere-light-N`` (the chapter's reference scene lit by a
sphere light R = 2 at (0, 0, 10), attenuation [1, 0, 0.005]; docs/chapter-formulas.md §10) at a
modest size. The tracer renders it with each placement strategy and several N; each
render is timed (median of ``repeats``) and its RMSE is taken against a converged
render of the same scene (``reference_points`` stratified points, cached in the output
directory). Images are clipped to [0, 1] before the RMSE (POV-Ray's PNG is).

**POV-Ray** has no spherical multi-point light. The closest equivalent is an
``area_light <4,0,0>, <0,4,0>, n, n circular orient`` at the sphere's centre: a disc of
radius 2 that always faces the shading point (a sphere's silhouette), exported by
:mod:`reference_tracer.povray` from the same scene with the light replaced by a
``grid`` window light (``approximate=True``: the exporter's notes are kept), with
``circular orient`` added. It is not the same estimator: POV-Ray shades from the
centre and multiplies by a weighted visibility (docs/povray-semantics.md §4), samples a flat disc,
and filters transparent objects per surface. So two errors are reported for each
POV-Ray point: ``rmse_own`` against POV-Ray's own converged render (``pov_reference_n``
× same grid), the error that convergence removes; and ``rmse_tracer_ref`` against the
tracer's converged reference, which adds the model difference (a floor).

The timed renders of both renderers alternate in rounds (:func:`run_timing`), so a
drift of the machine's speed does not fall on one of them.

**Headline**: the tracer's time to reach POV-Ray's 10×10 ``rmse_own`` (log-log
interpolation of the tracer's time against its RMSE, per strategy) divided by POV-Ray's
10×10 time from the same run, with POV-Ray's whole-process wall time and with its
fixed start-up (a 1×1 render of an empty scene) subtracted.

**Scaling**: each configuration renders in a fresh subprocess that reports its render
time and ``resource.getrusage`` peak RSS.
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

#: The built-in scene the study renders (its light is replaced per run).
SCENE = "reference-sphere-light-100"
LIGHT_INDEX = 1  # lights[0] is the ambient light


@dataclass(frozen=True)
class TimingConfig:
    """Sizes and sample counts of the time-to-error study."""

    width: int = 320
    height: int = 240
    strategies: tuple[str, ...] = ("random", "stratified", "fibonacci", "seed-naive")
    ns: tuple[int, ...] = (4, 16, 64, 256)
    reference_points: int = 2048
    repeats: int = 3
    povray_ns: tuple[int, ...] = tuple(range(2, 17))
    pov_reference_n: int = 64
    workers: int | None = None  # None: one per core (POV-Ray gets +WT of the same count)


QUICK = TimingConfig(width=48, height=36, strategies=("random", "stratified"), ns=(1, 4, 16),
                     reference_points=64, repeats=1, povray_ns=(2, 4, 10), pov_reference_n=16)
FULL = TimingConfig()


def threads(cfg: TimingConfig) -> int:
    """Worker processes for the tracer and ``+WT`` threads for POV-Ray."""
    return cfg.workers or os.cpu_count() or 1


def scene_dict(name: str = SCENE) -> dict:
    """The built-in scene as a TOML dictionary.

    Parameters
    ----------
    name : str
        Built-in scene name.

    Returns
    -------
    dict
        The parsed TOML.
    """
    res = resources.files("reference_tracer.scenes") / f"{name}.toml"
    return tomllib.loads(res.read_text(encoding="utf-8"))


def with_light(d: dict, width: int, height: int, light: dict | list[dict],
               max_depth: int | None = None) -> dict:
    """A copy of ``d`` at ``width × height`` with its area light(s) replaced by ``light``.

    Parameters
    ----------
    d : dict
        Scene dictionary.
    width, height : int
        Image size.
    light : dict or list of dict
        Replacement light table(s) (the ambient light is kept).
    max_depth : int, optional
        Override the recursion depth.

    Returns
    -------
    dict
        The new scene dictionary.
    """
    out = copy.deepcopy(d)
    out["image"]["width"], out["image"]["height"] = width, height
    if max_depth is not None:
        out["image"]["max_depth"] = max_depth
    base = out["lights"][:LIGHT_INDEX]
    out["lights"] = base + (copy.deepcopy(light) if isinstance(light, list) else [dict(light)])
    return out


def sphere_light(strategy: str, n: int, seed: int = 1) -> dict:
    """The reference scene's sphere light with ``n`` points placed by ``strategy``."""
    return {"type": "sphere", "center": [0, 0, 10], "radius": 2, "samples": n,
            "strategy": strategy, "seed": seed, "attenuation": [1, 0, 0.005]}


def grid_light(n: int) -> dict:
    """A 4 × 4 ``grid`` window light at the sphere's centre (POV-Ray's ``area_light``)."""
    return {"type": "window", "center": [0, 0, 10], "axis1": [4, 0, 0], "axis2": [0, 4, 0],
            "strategy": "grid", "grid": [n, n], "attenuation": [1, 0, 0.005]}


def render_tracer(d: dict, workers: int) -> tuple[np.ndarray, float, dict]:
    """Render a scene dictionary; return the image, the render wall time and the stats."""
    from reference_tracer.render import render
    from reference_tracer.scene import parse_scene

    scene = parse_scene(d)
    t0 = time.perf_counter()
    img, st = render(scene, workers=workers)
    return img, time.perf_counter() - t0, st.as_dict()


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    """RMSE over pixels and channels of two linear images, both clipped to [0, 1]."""
    return float(np.sqrt(np.mean((np.clip(a, 0, 1) - np.clip(b, 0, 1)) ** 2)))


# POV-Ray ---------------------------------------------------------------------------------
def povray_sdl(d: dict) -> tuple[str, list[str]]:
    """SDL for the scene with a ``grid`` light, made a disc facing each point.

    Uses the exporter (:func:`reference_tracer.povray.export_scene`, approximate) and
    appends ``circular orient`` to the ``area_light`` (docs/povray-semantics.md §4: a square-to-disc
    map of the grid, and axes turned to face the shading point).

    Parameters
    ----------
    d : dict
        Scene dictionary whose area light uses the ``grid`` strategy.

    Returns
    -------
    (str, list of str)
        The SDL and the exporter's approximation notes.
    """
    from reference_tracer.povray import export_scene
    from reference_tracer.scene import parse_scene

    ex = export_scene(parse_scene(d), approximate=True)
    sdl, k = re.subn(r"(area_light <[^>]*>, <[^>]*>, \d+, \d+)", r"\1 circular orient", ex.sdl)
    if k != 1:
        raise RuntimeError("expected exactly one area_light in the exported SDL")
    return sdl, ex.notes + ["area_light made `circular orient` (a disc facing the point) "
                            "to stand in for the sphere light"]


@dataclass
class PovrayRun:
    """One POV-Ray process: its wall time, trace time, counters and the image."""

    wall: float
    trace: float | None
    rays: int | None
    shadow_rays: int | None
    image: np.ndarray | None = field(default=None, repr=False)


def run_povray(sdl: str, width: int, height: int, n_threads: int, workdir: Path) -> PovrayRun:
    """Render SDL with POV-Ray and time the whole process.

    The command is the project's one (:func:`reference_tracer.povray.run.povray_command`:
    ``-D -A +FN16 File_Gamma=1.0``) with ``+WT<n_threads>``.

    Parameters
    ----------
    sdl : str
        Scene text.
    width, height : int
        Image size.
    n_threads : int
        POV-Ray render threads.
    workdir : Path
        A scratch directory.

    Returns
    -------
    PovrayRun
        Timing, POV-Ray's statistics and the linear image.
    """
    from reference_tracer.image import read_png
    from reference_tracer.povray.run import PovrayResult, parse_statistics, povray_command

    exe = shutil.which("povray")
    if exe is None:
        raise RuntimeError("POV-Ray not installed")
    pov, png = workdir / "scene.pov", workdir / "out.png"
    pov.write_text(sdl, encoding="utf-8")
    if png.exists():
        png.unlink()
    cmd = [exe, *povray_command(str(pov), str(png), width, height, threads=n_threads)[1:]]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=workdir)
    wall = time.perf_counter() - t0
    log = proc.stdout + proc.stderr
    if proc.returncode != 0 or not png.exists():
        tail = " | ".join(log.strip().splitlines()[-3:])
        raise RuntimeError(f"POV-Ray failed (exit {proc.returncode}): {tail}")
    res = parse_statistics(log, PovrayResult(cmd, ""))
    return PovrayRun(wall, res.trace_seconds, res.rays, res.shadow_rays, read_png(png))


def povray_startup(n_threads: int, workdir: Path, repeats: int = 3) -> float:
    """Median wall time of a 1×1 render of an empty scene: POV-Ray's fixed start-up cost."""
    sdl = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
    return statistics.median(run_povray(sdl, 1, 1, n_threads, workdir).wall
                             for _ in range(repeats))


def tracer_startup(workdir: Path, repeats: int = 3) -> float:
    """Median wall time of a fresh ``reference-tracer render`` process rendering 1×1 of the
    study's scene: the tracer's fixed start-up (Python, imports, parsing, writing)."""
    import tomli_w

    toml = workdir / "startup.toml"
    toml.write_text(tomli_w.dumps(with_light(scene_dict(), 1, 1, sphere_light("fibonacci", 16))),
                    encoding="utf-8")
    cmd = [sys.executable, "-m", "reference_tracer", "render", str(toml),
           "-o", str(workdir / "startup.png"), "-q"]
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls)


# The study -------------------------------------------------------------------------------
@dataclass
class Point:
    """One configuration: who, how many samples, time and error."""

    renderer: str  # "tracer" or "povray"
    strategy: str  # tracer strategy, or "area_light" for POV-Ray
    n: int  # light points (POV-Ray: n×n grid -> n*n)
    seconds: float  # tracer: render time; POV-Ray: whole-process wall
    rmse: float  # against the renderer's own converged reference
    rmse_tracer_ref: float | None = None  # POV-Ray only: against the tracer's reference
    trace_seconds: float | None = None  # POV-Ray's own trace time
    seconds_no_startup: float | None = None  # POV-Ray wall minus the empty-scene start-up
    stats: dict = field(default_factory=dict)
    grid: int | None = None  # POV-Ray grid side


@dataclass
class TimingResult:
    """The time-to-error study's output."""

    config: TimingConfig
    points: list[Point] = field(default_factory=list)
    povray_startup: float | None = None
    tracer_startup: float | None = None  # a fresh 1×1 tracer process (symmetric ratio)
    povray_notes: list[str] = field(default_factory=list)
    povray_version: str | None = None
    headline: dict = field(default_factory=dict)
    per_kind: dict = field(default_factory=dict)
    float32: str = ""

    def series(self, renderer: str, strategy: str) -> list[Point]:
        return sorted((p for p in self.points if p.renderer == renderer
                       and p.strategy == strategy), key=lambda p: p.n)

    def to_json(self) -> dict:
        d = asdict(self)
        d["config"] = asdict(self.config)
        return d


def _median_render(d: dict, workers: int, repeats: int):
    times, img, st = [], None, {}
    for _ in range(repeats):
        img, t, st = render_tracer(d, workers)
        times.append(t)
    return img, statistics.median(times), st


def _cached(path: Path, make: Callable[[], np.ndarray]) -> np.ndarray:
    if path.exists():
        return np.load(path)
    img = make()
    path.parent.mkdir(parents=True, exist_ok=True)
    np.save(path, img)
    return img


def time_to(target: float, pts: list[Point]) -> tuple[float, bool]:
    """Time to reach RMSE ``target``: log-log interpolation (or end-segment extrapolation).

    Parameters
    ----------
    target : float
        The RMSE to reach.
    pts : list of Point
        One strategy's points, any order.

    Returns
    -------
    (float, bool)
        The time, and whether it was extrapolated beyond the measured range.
    """
    pts = sorted((p for p in pts if p.rmse > 0), key=lambda p: p.seconds)
    x = np.log([p.rmse for p in pts])
    y = np.log([p.seconds for p in pts])
    lt = math.log(target)
    for i in range(len(pts) - 1):
        a, b = x[i], x[i + 1]
        if min(a, b) <= lt <= max(a, b) and a != b:
            return float(math.exp(y[i] + (lt - a) * (y[i + 1] - y[i]) / (b - a))), False
    # extrapolate with the last (or first) segment's slope
    i = len(pts) - 2 if lt < x.min() else 0
    slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i])
    j = i + 1 if lt < x.min() else i
    return float(math.exp(y[j] + (lt - x[j]) * slope)), True


def run_timing(cfg: TimingConfig, out_dir: Path,
               progress: Callable[[int], None] | None = None) -> TimingResult:
    """Run the time-to-error study (tracer strategies and POV-Ray grids) in one process.

    The timed renders alternate: each of ``repeats`` rounds renders every tracer
    configuration and then every POV-Ray grid once, so a drift of the machine's speed
    (±10 % over minutes on the shared 2-core kind) falls on both renderers alike; each
    point's time is the median of its rounds. The two start-ups (a 1×1 tracer process,
    POV-Ray on an empty scene) are measured once per round as well, beside the renders
    they are subtracted from or added to (three runs in a row had given the tracer's
    0.25 s and 0.33 s where 0.16–0.21 s is usual). The converged references are rendered
    (or read from the cache) first.

    Parameters
    ----------
    cfg : TimingConfig
        Sizes and counts.
    out_dir : Path
        Where the converged references are cached (``cache/*.npy``).
    progress : callable, optional
        Called with 1 after each render.

    Returns
    -------
    TimingResult
        Points, POV-Ray start-up, headline ratio.
    """
    tick = progress or (lambda k: None)
    out_dir = Path(out_dir)
    cache = out_dir / "cache"
    w, h = cfg.width, cfg.height
    nthr = threads(cfg)
    base = scene_dict()
    res = TimingResult(cfg)

    ref = _cached(cache / f"tracer-ref-{w}x{h}-stratified-{cfg.reference_points}.npy",
                  lambda: render_tracer(with_light(base, w, h, sphere_light(
                      "stratified", cfg.reference_points, seed=12345)), nthr)[0])
    tick(1)
    tracer = {(strategy, n): with_light(base, w, h, sphere_light(strategy, n))
              for strategy in cfg.strategies for n in cfg.ns}
    pov = shutil.which("povray") is not None
    with tempfile.TemporaryDirectory(prefix="speed-error-pov-") as tmp:
        work = Path(tmp)
        grids, pref = {}, None
        if pov:
            from reference_tracer.povray.run import povray_version

            res.povray_version = povray_version()
            nref = cfg.pov_reference_n

            def pov_ref():
                sdl, _ = povray_sdl(with_light(base, w, h, grid_light(nref)))
                return run_povray(sdl, w, h, nthr, work).image

            pref = _cached(cache / f"povray-ref-{w}x{h}-grid-{nref}.npy", pov_ref)
            tick(1)
            for n in cfg.povray_ns:
                grids[n] = povray_sdl(with_light(base, w, h, grid_light(n)))
                res.povray_notes = grids[n][1]
        renders: dict = {key: [] for key in tracer}
        runs: dict = {n: [] for n in grids}
        starts: dict = {"tracer": [], "povray": []}
        for _ in range(cfg.repeats):  # alternating rounds (see the doc above)
            if pov:  # both start-ups in every round too, as the renders
                starts["tracer"].append(tracer_startup(work, repeats=1))
            for key, d in tracer.items():
                renders[key].append(render_tracer(d, nthr))
                tick(1)
            if pov:
                starts["povray"].append(povray_startup(nthr, work, repeats=1))
            for n, (sdl, _) in grids.items():
                runs[n].append(run_povray(sdl, w, h, nthr, work))
                tick(1)
        if pov:
            res.povray_startup = statistics.median(starts["povray"])
            res.tracer_startup = statistics.median(starts["tracer"])
    for (strategy, n), done in renders.items():
        img, _, st = done[-1]
        t = statistics.median(r[1] for r in done)
        res.points.append(Point("tracer", strategy, n, t, rmse(img, ref), stats=st))
    for n, rs in runs.items():
        wall, r0 = statistics.median(r.wall for r in rs), rs[0]
        res.points.append(Point(
            "povray", "area_light", n * n, wall, rmse(r0.image, pref),
            rmse_tracer_ref=rmse(r0.image, ref),
            trace_seconds=statistics.median(r.trace for r in rs if r.trace is not None)
            if r0.trace is not None else None,
            seconds_no_startup=max(wall - res.povray_startup, 1e-6),
            stats={"rays": r0.rays, "shadow_rays": r0.shadow_rays}, grid=n))
    res.headline = headline(res)
    res.float32 = ("not timed here: the study times the float64 reference; the float32 "
                   "render (`[image] precision = \"float32\"`) is described in "
                   "docs/architecture.md")
    return res


def headline(res: TimingResult, grid: int = 10) -> dict:
    """Tracer time to POV-Ray's ``grid``×``grid`` error over POV-Ray's time, per strategy,
    measured symmetrically.

    The tracer's time is a warm ``render()``; POV-Ray's a whole process. The two ratios
    put both on the same footing: ``ratio_whole_process`` adds the tracer's start-up
    (a fresh 1×1 process, :func:`tracer_startup`) to its time, ``ratio_no_startup``
    removes POV-Ray's (an empty scene, :func:`povray_startup`) from POV-Ray's; the
    ``headline`` is the worse of the two.

    Parameters
    ----------
    res : TimingResult
        A study with POV-Ray points.
    grid : int
        The POV-Ray grid side to match (10: the anchors' 10×10).

    Returns
    -------
    dict
        ``target_rmse``, POV-Ray's times and, per strategy, the tracer's time, the two
        ratios and the headline; ``best`` the strategy with the lowest headline (the
        biased seed-naive excluded); empty without POV-Ray.
    """
    pov = [p for p in res.points if p.renderer == "povray" and p.grid == grid]
    if not pov:
        return {}
    p = pov[0]
    startup = res.tracer_startup or 0.0
    out = {"grid": grid, "target_rmse": p.rmse, "povray_wall": p.seconds,
           "povray_no_startup": p.seconds_no_startup, "povray_trace": p.trace_seconds,
           "tracer_startup": startup, "strategies": {}}
    for strategy in res.config.strategies:
        pts = res.series("tracer", strategy)
        if len(pts) < 2:
            continue
        t, extrap = time_to(p.rmse, pts)
        whole, bare = (t + startup) / p.seconds, t / p.seconds_no_startup
        out["strategies"][strategy] = {
            "tracer_seconds": t, "extrapolated": extrap, "ratio_whole_process": whole,
            "ratio_no_startup": bare, "headline": max(whole, bare)}
    good = {k: v for k, v in out["strategies"].items() if k != "seed-naive"}
    if good:
        out["best"] = min(good, key=lambda k: good[k]["headline"])
    return out


# Rays per second per ray kind --------------------------------------------------------------
def rays_per_kind(width: int, height: int, workers: int, repeats: int = 3) -> dict:
    """Marginal cost of each ray kind, from renders that differ in one kind only.

    ``camera``: max_depth 1, shadowless light (camera rays + shading only).
    ``shadow``: max_depth 1, N = 64 shadowed points, minus the camera-only time, per
    shadow ray. ``secondary``: max_depth 5 with a shadowless light minus max_depth 1,
    per reflected + refracted ray (their own shading included).

    Parameters
    ----------
    width, height : int
        Image size.
    workers : int
        Tracer workers.
    repeats : int
        Median of this many renders.

    Returns
    -------
    dict
        ``{kind: {"rays": int, "seconds": float, "rays_per_second": float}}``.
    """
    base = scene_dict()
    light = sphere_light("stratified", 64)
    dark = dict(sphere_light("stratified", 1), shadows=False)
    _, t_cam, s_cam = _median_render(with_light(base, width, height, dark, max_depth=1),
                                     workers, repeats)
    _, t_sh, s_sh = _median_render(with_light(base, width, height, light, max_depth=1),
                                   workers, repeats)
    _, t_sec, s_sec = _median_render(with_light(base, width, height, dark, max_depth=5),
                                     workers, repeats)
    n_sec = s_sec["reflected_rays"] + s_sec["refracted_rays"]
    out = {
        "camera": {"rays": s_cam["camera_rays"], "seconds": t_cam},
        "shadow (marginal)": {"rays": s_sh["shadow_rays"], "seconds": t_sh - t_cam},
        "reflected+refracted (marginal)": {"rays": n_sec, "seconds": t_sec - t_cam},
    }
    for v in out.values():
        v["rays_per_second"] = v["rays"] / v["seconds"] if v["seconds"] > 0 else float("nan")
    return out


# Scaling -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ScalingConfig:
    """Configurations of the scaling study (each in its own subprocess)."""

    resolutions: tuple[tuple[int, int], ...] = ((160, 120), (320, 240), (640, 480),
                                                (1280, 720), (1920, 1080))
    resolution_n: int = 4
    ns: tuple[int, ...] = (1, 4, 16, 64, 256)
    lights: tuple[int, ...] = (1, 2, 4, 8)
    depths: tuple[int, ...] = (1, 2, 3, 5, 8)
    small: tuple[int, int] = (160, 120)
    workers: int = 1
    rss_limit_mib: float = 1024.0


QUICK_SCALING = ScalingConfig(resolutions=((32, 24), (64, 48), (96, 72)), ns=(1, 4, 16),
                              lights=(1, 2), depths=(1, 5), small=(32, 24))
FULL_SCALING = ScalingConfig()

_CHILD = r"""
import json, resource, sys, time
from reference_tracer.render import render
from reference_tracer.scene import parse_scene
d = json.loads(sys.stdin.read())
scene = parse_scene(d["scene"])
t0 = time.perf_counter()
img, st = render(scene, workers=d["workers"])
dt = time.perf_counter() - t0
# ru_maxrss survives exec on Linux (it would report the parent's peak): prefer VmHWM
self_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
try:
    with open("/proc/self/status") as f:
        self_kib = next(int(x.split()[1]) for x in f if x.startswith("VmHWM"))
except (OSError, StopIteration):
    pass
child_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(json.dumps({"seconds": dt, "maxrss_kib": self_kib, "children_maxrss_kib": child_kib,
                  "stats": st.as_dict()}))
"""


def measure_subprocess(d: dict, workers: int) -> dict:
    """Render a scene dictionary in a fresh Python process; time and peak RSS.

    Parameters
    ----------
    d : dict
        Scene dictionary.
    workers : int
        Tracer workers in that process.

    Returns
    -------
    dict
        ``seconds`` (render), ``maxrss_kib`` (the process's peak: ``VmHWM`` from
        ``/proc/self/status`` where available, since ``ru_maxrss`` is inherited across
        ``exec`` on Linux, else ``ru_maxrss``) and ``children_maxrss_kib``
        (the largest worker, if any), and the render stats.
    """
    proc = subprocess.run([sys.executable, "-c", _CHILD], input=json.dumps(
        {"scene": d, "workers": workers}), capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"scaling subprocess failed: {proc.stderr.strip()[-500:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _linear_fit(x, y) -> dict:
    from scipy import stats as sps

    r = sps.linregress(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    return {"intercept": float(r.intercept), "slope": float(r.slope),
            "r2": float(r.rvalue ** 2)}


def run_scaling(cfg: ScalingConfig, progress: Callable[[int], None] | None = None) -> dict:
    """Time and peak RSS against pixels, light points N, light count and depth.

    Each axis is fitted with a linear model (``scipy.stats.linregress``): time against
    pixels, against N, against the number of lights, against the shadow+secondary
    ray count over depth.

    Parameters
    ----------
    cfg : ScalingConfig
        The configurations.
    progress : callable, optional
        Called with 1 after each subprocess.

    Returns
    -------
    dict
        ``{axis: {"rows": [...], "fit": {...}}}`` and ``rss_check`` for the largest
        resolution.
    """
    tick = progress or (lambda k: None)
    base = scene_dict()
    sw, sh = cfg.small
    out: dict = {}

    rows = []
    for w, h in cfg.resolutions:
        m = measure_subprocess(with_light(base, w, h, sphere_light("stratified",
                                                                   cfg.resolution_n)),
                               cfg.workers)
        rows.append({"width": w, "height": h, "pixels": w * h, **m})
        tick(1)
    out["resolution"] = {"rows": rows, "fit": _linear_fit([r["pixels"] for r in rows],
                                                          [r["seconds"] for r in rows]),
                         "n": cfg.resolution_n}
    rows = []
    for n in cfg.ns:
        m = measure_subprocess(with_light(base, sw, sh, sphere_light("stratified", n)),
                               cfg.workers)
        rows.append({"n": n, **m})
        tick(1)
    out["light_points"] = {"rows": rows, "fit": _linear_fit([r["n"] for r in rows],
                                                            [r["seconds"] for r in rows])}
    rows = []
    for k in cfg.lights:
        lights = [sphere_light("stratified", cfg.resolution_n, seed=1 + i) for i in range(k)]
        m = measure_subprocess(with_light(base, sw, sh, lights), cfg.workers)
        rows.append({"lights": k, **m})
        tick(1)
    out["light_count"] = {"rows": rows, "fit": _linear_fit([r["lights"] for r in rows],
                                                           [r["seconds"] for r in rows])}
    rows = []
    for depth in cfg.depths:
        m = measure_subprocess(with_light(base, sw, sh, sphere_light("stratified",
                                                                     cfg.resolution_n),
                                          max_depth=depth), cfg.workers)
        st = m["stats"]
        rows.append({"depth": depth, "rays": st["total_rays"], **m})
        tick(1)
    out["depth"] = {"rows": rows, "fit": _linear_fit([r["rays"] for r in rows],
                                                     [r["seconds"] for r in rows])}
    big = out["resolution"]["rows"][-1]
    peak = max(big["maxrss_kib"], big["children_maxrss_kib"]) / 1024.0
    out["rss_check"] = {"width": big["width"], "height": big["height"], "peak_mib": peak,
                        "limit_mib": cfg.rss_limit_mib, "ok": peak <= cfg.rss_limit_mib,
                        "workers": cfg.workers}
    return out
