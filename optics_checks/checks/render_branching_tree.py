"""A ray tree that branches at every hit for 15 levels: every one of its rays is traced.

Three parallel glass slabs (z ∈ [1, 2], [3, 4], [5, 6], index 1.5, 200 wide, ``kr`` and
``kt`` both > 0, white, ``ka`` > 0, no ``kd``, ``ks``) above the eye, which looks up (+z)
through a narrow field (10°); ambient A, no background, ``max_depth`` = 15
(docs/chapter-formulas.md §11's recursion: level 1 is the camera ray, each reflection or
refraction one level). Every hit spawns a reflected child (weight × kr) and a refracted
one (× S = kt entering a slab, the slab being white; leaving it × 1 under the ``object``
filter convention, × S under ``surface``, docs/scene-format.md). Across parallel faces
the direction only alternates between two angles (n·sin θ is conserved, no face reflects
totally), so which face a ray meets next depends only on the region it is in (air below,
a slab, a gap, air above) and whether it goes up or down, never on the pixel. The pixel
is therefore the same for every pixel and given by a dynamic programme over (region,
direction, level) of the summed weights of the rays that meet a face, each hit adding
its ambient term:

    v = ka·A·Σ_{L ≤ 15} Σ_{rays of level L that hit} w,   w = kr^i·kt^j (j the weighted
                                                             refractions),

rays leaving the top slab upward or the lowest downward meet nothing (black). With these
slabs a pixel's level 15 holds 2,069 hitting rays and its tree 4,645: sixteen pixels make
a generation of about 33,000 rays, more than a tracer that traces a generation at once may
hold in memory (the reference splits such a generation by pixel ranges; ``ray_cap`` is
about 26,700 here). A shadowless grid light of colour 0 shades nothing (kd = ks = 0): it
only raises the reference's per-ray memory estimate so that sixteen pixels suffice (a
level more, 16, is the largest tree the reference renders: 2^16 − 1 rays a pixel).

The value is the same over every pixel's footprint, so centre sampling and area averaging
agree. Pass: every pixel within :func:`._imaging.pixel_tolerance` of v. Skips where the
adapter declares ``render_limits["chapter_shading"]`` or ``["fresnel_free_glass"]``.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine
from ._imaging import View, convention, pixel_tolerance, render_all, require_render_model
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_weights import per_channel

W = H = 4
KR, KT, KA, IOR = 0.4, 0.6, 0.05, 1.5
AMBIENT = (0.3, 0.5, 0.7)
SLABS = 3  # z ∈ [2k + 1, 2k + 2]
DEPTH = 15
VIEW = View((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), 10.0)


def scene(filter_convention: str = "object") -> dict:
    """The three slabs above the upward-looking eye, the ambient light and the shadowless
    black grid light."""
    return scenes.scene(
        VIEW.table(), scenes.image(W, H, max_depth=DEPTH),
        {"slab": scenes.material([1.0, 1.0, 1.0], ka=KA, kr=KR, kt=KT, ior=IOR)},
        [scenes.box([0.0, 0.0, 2.0 * k + 1.5], [200.0, 200.0, 1.0], "slab")
         for k in range(SLABS)],
        [scenes.ambient_light(list(AMBIENT)),
         {**scenes.window_grid_light([0.0, 0.0, -5.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
                                     [4, 4], [0.0, 0.0, 0.0]), "shadows": False}],
        filter_convention)


def tree(filter_convention: str = "object", slabs: int | None = None,
         depth: int | None = None, start: int = 0) -> tuple[float, list[int]]:
    """(Σ of the weights of the rays that meet a face, the number of such rays per level)
    of one camera ray's tree: a dynamic programme over the 2·``slabs`` + 1 regions (0: the
    air below the slabs, odd: in a slab, even: a gap, the last: above them), rays going up
    or down, the camera ray going up from region ``start`` (even). A refracted ray entering
    a slab is weighted by S = kt (white), one leaving it by 1 (``object``: filtered once
    per object) or S (``surface``), docs/scene-format.md ``[shading]``."""
    slabs = SLABS if slabs is None else slabs  # read at call time (tests patch them)
    depth = DEPTH if depth is None else depth
    regions = 2 * slabs + 1
    into = np.arange(regions) % 2 == 0  # refracting out of region r enters a slab
    leave = 1.0 if filter_convention == "object" else KT
    t_out = np.where(into, KT, leave)  # the refracted weight leaving region r
    up, down = np.zeros(regions), np.zeros(regions)  # summed weights per region
    n_up, n_down = np.zeros(regions, int), np.zeros(regions, int)  # ray counts
    up[start], n_up[start] = 1.0, 1
    total, counts = 0.0, []
    for _level in range(depth):  # a ray at level DEPTH is shaded, its children are not
        up[-1] = down[0] = 0.0  # leaving the stack: no hit
        n_up[-1] = n_down[0] = 0
        total += up.sum() + down.sum()
        counts.append(int(n_up.sum() + n_down.sum()))
        # an up ray in region r meets the face between r and r + 1: reflected down in r,
        # refracted up into r + 1; a down ray in r: reflected up in r, refracted into r − 1
        # (a ray at the depth limit has no children, docs/chapter-formulas.md §11)
        nu, nd = np.zeros(regions), np.zeros(regions)
        nu[1:] += (t_out * up)[:-1]
        nd[:-1] += KR * up[:-1]
        nu[1:] += KR * down[1:]
        nd[:-1] += (t_out * down)[1:]
        cu, cd = np.zeros(regions, int), np.zeros(regions, int)
        cu[1:] += n_up[:-1] + n_down[1:]
        cd[:-1] += n_up[:-1] + n_down[1:]
        up, down, n_up, n_down = nu, nd, cu, cd
    return total, counts


@check("render_branching_tree", "render", {"render"},
       "three glass slabs with kr and kt: a tree branching at every hit to max_depth 15 "
       "(2,069 rays at level 15 per pixel) is traced whole: every pixel = ka·A·Σ w over "
       "the hits (a dynamic programme over region and direction)")
def render_branching_tree(s: Subject) -> Outcome:
    return judge_tree(s, "branching_tree", scene, KA)


def judge_tree(s: Subject, stem: str, make_scene, ka: float, slabs: int | None = None,
               depth: int | None = None, start: int = 0) -> Outcome:
    """Render ``make_scene(filter_convention)`` (scene ``stem``) and judge every pixel
    against ``ka·A·Σ w`` of :func:`tree` (``slabs``, ``depth``, ``start``): the body of
    this check and of ``render_pixel_tree``."""
    require_chapter_shading(s)
    require_render_model(s, "fresnel_free_glass")
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    img = render_all(s, {stem: make_scene(conv)})[stem]
    total, counts = tree(conv, slabs, depth, start)
    pred = np.broadcast_to(ka * np.asarray(AMBIENT) * total, img.shape)
    part = per_channel(s, f"render_{stem}", img, np.abs(img - pred),
                       pixel_tolerance(s, pred), "|pixel − ka·A·Σ w|",
                       {"value": img, "predicted": pred})
    out = combine(part, notes=[f"Σ w = {total:.6g} over {sum(counts):,} hits per pixel, "
                               f"{counts[-1]:,} at level {len(counts)}"])
    out.scenes = [scene_result(stem, part)]
    return out
