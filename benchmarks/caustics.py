"""Caustic renders: the reference's photon map against POV-Ray's photons, and convergence.

``python -m benchmarks.caustics povray [--pairs N]``: the encircled-flux scene at ρ = 0.3
(docs/caustics.md §7) rendered alternately by the reference (``render``, in process,
photon map included) and by POV-Ray 3.7 (the approximate export, docs/caustics.md §9,
``+WT2``); median wall times, their ratio, and the flux each image puts within ρ.

``python -m benchmarks.caustics convergence``: bias and standard deviation of the flux
within ρ = 0.1 measured from the photon map (no image) against the photon count and the
gather radius, over seeds; the fitted slope of log(std) against log(count).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _scene(rho: float, count: int | None = None, radius: float | None = None, seed: int = 0):
    from optics_checks import scenes
    from optics_checks.checks import render_caustics as rc
    half, pixels, rg, n = rc.ENCIRCLED[rho]
    sc = rc.ball_scene(1.5, half, pixels, radius or rg, count or n)
    sc["photons"]["seed"] = seed
    return sc, scenes, rc, half


def povray(pairs: int) -> None:
    from optics_checks.checks import _ball_lens as lens
    from optics_checks.files import read_png
    from reference_tracer import render
    from reference_tracer.povray.export import export_scene
    from reference_tracer.povray.run import povray_command
    from reference_tracer.scene import load_scene

    sc, scenes, rc, half = _scene(0.3)
    # the light dimmed so that POV-Ray's PNG (clipped at 1) holds the caustic's peak
    dim = 1.0 / 4096.0
    sc["lights"][0]["color"] = [dim] * 3
    with tempfile.TemporaryDirectory() as tmp:
        path = scenes.write_scene(Path(tmp) / "ball.toml", sc)
        scene = load_scene(path)
        p0 = dim  # the screen alone: kd·C with kd = 1
        ex = export_scene(scene, approximate=True)
        pov = Path(tmp) / "ball.pov"
        pov.write_text(ex.sdl)
        out = Path(tmp) / "ball.png"
        w = scene.image.width
        cmd = povray_command(str(pov), str(out), w, w, threads=2)
        t_ref, t_pov, f_ref, f_pov = [], [], [], []
        for _ in range(pairs):
            t = time.perf_counter()
            img, _ = render(scene, workers=2)
            t_ref.append(time.perf_counter() - t)
            f_ref.append(rc.encircled(img, p0, half, 0.3))
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            t_pov.append(time.perf_counter() - t)
            f_pov.append(rc.encircled(read_png(out), p0, half, 0.3))
        m_ref, m_pov = statistics.median(t_ref), statistics.median(t_pov)
        print(f"reference {m_ref:.2f} s, POV-Ray {m_pov:.2f} s"
              f" (medians of {pairs} alternating pairs), ratio "
              f"{m_ref / m_pov:.2f}")
        print(f"flux within 0.3: reference {f_ref[0]:.4f}, POV-Ray {f_pov[0]:.4f}, closed form "
              f"{lens.encircled_fraction(0.3, 1.5, 1.5):.4f}")
        print("notes: " + "; ".join(ex.notes))


def convergence(seeds: int, counts: tuple[int, ...] = (25_000, 100_000, 400_000),
                radii: tuple[float, ...] = (0.002, 0.005)) -> None:
    from optics_checks.checks import _ball_lens as lens
    from reference_tracer.photons.caustics import photon_map
    from reference_tracer.photons.estimate import irradiance
    from reference_tracer.scene import parse_scene
    from reference_tracer.world import World

    rho = 0.1
    exact = lens.encircled_fraction(rho, 1.5, 1.5)
    # the estimator: E on a grid of points over the disc, summed × cell area
    g = np.linspace(-rho, rho, 161)
    cell = (g[1] - g[0]) ** 2
    X, Y = np.meshgrid(g, g)
    inside = (X**2 + Y**2 < rho * rho).ravel()
    pts = np.stack([X.ravel()[inside], Y.ravel()[inside], np.full(inside.sum(), 1.5)])
    nrm = np.tile([[0.0], [0.0], [-1.0]], (1, pts.shape[1]))
    rows = []
    for count in counts:
        for radius in radii:
            vals = []
            for seed in range(seeds):
                sc, *_ = _scene(rho, count, radius, seed)
                scene = parse_scene(sc)
                pm = photon_map(World(scene), scene)
                vals.append(float(irradiance(pm, pts, nrm)[0].sum() * cell / np.pi))
            rows.append((count, radius, np.mean(vals) - exact, np.std(vals, ddof=1)))
            print(f"N={count:>7} r={radius:.3f}: bias {rows[-1][2]:+.5f} std {rows[-1][3]:.5f}"
                  f" (√(F/N) = {np.sqrt(exact / count):.5f})", flush=True)
    for radius in radii:
        c = np.array([r[0] for r in rows if r[1] == radius], dtype=float)
        s = np.array([r[3] for r in rows if r[1] == radius])
        slope = np.polyfit(np.log(c), np.log(s), 1)[0]
        print(f"r={radius}: slope of log std against log N = {slope:.2f} (Monte Carlo: −0.5)")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("povray", "convergence"))
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--counts", type=int, nargs="+", default=[25_000, 100_000, 400_000])
    ap.add_argument("--radii", type=float, nargs="+", default=[0.002, 0.005])
    a = ap.parse_args(argv)
    if a.what == "povray":
        povray(a.pairs)
    else:
        convergence(a.seeds, tuple(a.counts), tuple(a.radii))
    return 0


if __name__ == "__main__":
    sys.exit(main())
