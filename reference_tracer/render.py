"""Render a scene: split the image into tiles, trace them on worker processes, gather.

Tiles are runs of consecutive pixels small enough that the float64 temporaries of a
tile stay in the 2 MiB L2 cache (docs/performance-anchors.md §3: 300k-ray temporaries
already exceed it). Each pixel's value depends only on its own rays, summed in a fixed
order, so the image is bit-identical whatever the number of workers or the tile size.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import sys
import time
from pathlib import Path

import numpy as np

from .camera import primary_rays
from .integrator import Integrator
from .scene import Scene, load_scene
from .stats import RenderStats
from .world import World

#: Pixels per tile (one camera ray each): 16384 rays × 3 float64 rows = 384 KiB per
#: vector, a few of them alive at once in the 2 MiB L2 (measured best of 4096…32768 on
#: the reference scene: 0.80 s against 0.98 s for 4096).
TILE_PIXELS = 16384

#: Tile for scenes with extended lights, whose shadow-ray batches are 16 light points
#: per shading point (lights/base.py): 4096 pixels keep a batch near 65k rays.
TILE_PIXELS_AREA = 4096

#: Below this many pixels a worker pool costs more than it saves.
MIN_PIXELS_FOR_POOL = 40_000

_INTEGRATOR: Integrator | None = None


def _render_tile(bounds: tuple[int, int]) -> tuple[int, np.ndarray, RenderStats]:
    a, b = bounds
    integ = _INTEGRATOR
    img = integ.image
    pixels = np.arange(a, b, dtype=np.int64)
    o, d = primary_rays(integ.scene.camera, img.width, img.height, pixels)
    stats = RenderStats()
    with np.errstate(**integ.errstate):
        acc = integ.render_pixels(o, d, pixels, b - a, a, stats)
    return a, acc, stats


def _tiles(n_pix: int, tile_pixels: int, workers: int) -> list[tuple[int, int]]:
    """Pixel ranges ``[a, b)`` covering the image: ``tile_pixels`` each, except the last
    ``workers·tile_pixels`` pixels, cut in half-size tiles so that the workers finish
    together (the image does not depend on the tiling; 1.3 % less wall time on the
    64-point sphere light at 320×240 on two workers, 30 alternating pairs)."""
    tiles, a = [], 0
    while a < n_pix:
        size = tile_pixels if n_pix - a > workers * tile_pixels else max(1, tile_pixels // 2)
        tiles.append((a, min(a + size, n_pix)))
        a += size
    return tiles


def _worker_signals() -> None:
    """Workers leave Ctrl-C to the parent (which stops the pool and reports it on one
    line) and die quietly on SIGTERM (no inherited handler, no traceback per worker)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def with_overrides(scene: Scene, width: int | None = None, height: int | None = None,
                   max_depth: int | None = None, precision: str | None = None) -> Scene:
    """A copy of ``scene`` with its image size, recursion depth or precision replaced."""
    changes = {k: v for k, v in (("width", width), ("height", height), ("max_depth", max_depth),
                                 ("precision", precision)) if v is not None}
    if not changes:
        return scene
    return dataclasses.replace(scene, image=dataclasses.replace(scene.image, **changes))


def render(scene: Scene, *, workers: int | None = None, tile_pixels: int | None = None,
           progress: bool = False, world: type[World] = World) -> tuple[np.ndarray, RenderStats]:
    """Render ``scene`` to a linear image of shape (H, W, 3), in the scene's precision
    (float64 unless ``[image] precision`` says float32).

    Parameters
    ----------
    workers : int, optional
        Worker processes; default one per core (a single process for small images).
    tile_pixels : int, optional
        Pixels per tile; default :data:`TILE_PIXELS`, or :data:`TILE_PIXELS_AREA` when a
        light has several points. The image does not depend on it.
    progress : bool
        Show a progress bar on standard error when it is a terminal and the render
        lasts more than a second.
    world : type, optional
        The ray-query class (a :class:`~reference_tracer.world.World` subclass; the
        golden checks pass one that emulates POV-Ray's distance tolerances).
    """
    global _INTEGRATOR
    start = time.perf_counter()
    img = scene.image
    n_pix = img.width * img.height
    if tile_pixels is None:
        extended = any(light.shadow_rays_per_point > 1 for light in scene.lights)
        tile_pixels = TILE_PIXELS_AREA if extended else TILE_PIXELS
    if workers is None:
        workers = 1 if n_pix < MIN_PIXELS_FOR_POOL else (os.cpu_count() or 1)
    tiles = _tiles(n_pix, tile_pixels, workers)
    _INTEGRATOR = Integrator(scene, world)
    out = np.empty((n_pix, 3), dtype=_INTEGRATOR.dtype)  # the image's own layout: no copy
    stats = RenderStats(workers=workers)
    bar = None
    if progress and sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=n_pix, unit="px", unit_scale=True, delay=1.0, leave=False)
    try:
        if workers > 1 and len(tiles) > 1:
            import multiprocessing  # only a pooled render needs it (start-up time)

            ctx = multiprocessing.get_context("fork")
            with ctx.Pool(workers, initializer=_worker_signals) as pool:
                for a, acc, st in pool.imap_unordered(_render_tile, tiles):
                    out[a : a + acc.shape[1]] = acc.T
                    stats.add(st)
                    if bar is not None:
                        bar.update(acc.shape[1])
        else:
            for tile in tiles:
                a, acc, st = _render_tile(tile)
                out[a : a + acc.shape[1]] = acc.T
                stats.add(st)
                if bar is not None:
                    bar.update(acc.shape[1])
    finally:
        _INTEGRATOR = None
        if bar is not None:
            bar.close()
    stats.seconds = time.perf_counter() - start
    return out.reshape(img.height, img.width, 3), stats


def render_file(path: str | Path, width: int, height: int) -> np.ndarray:
    """Linear (H, W, 3) float64 image of a scene file: the optics_checks ``render`` protocol."""
    scene = with_overrides(load_scene(path), width=width, height=height)
    return render(scene)[0]
