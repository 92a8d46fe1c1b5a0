"""The size of a render's ray tree, bounded before any ray is traced.

Each camera ray starts a tree (docs/chapter-formulas.md §11): a hit on a material with
both ``kr > 0`` and ``kt > 0`` spawns two children (reflected and refracted), so a
depth-``max_depth`` tree can have ``2^max_depth − 1`` rays, and 200 nested glass spheres
at ``max_depth = 256`` would not finish in a lifetime. :func:`tree_bound` is an upper bound
on the rays of one tree from the scene's settings alone, and :func:`check_ray_tree` refuses
a render whose bound times its pixel count passes :data:`~reference_tracer.limits.MAX_TREE_RAYS`
with one line naming the fields that make it large, and so is a tree of more than
:data:`~reference_tracer.limits.MAX_TREE_RAYS_PER_PIXEL` rays per camera ray.

The bound counts the sequences of branch choices a ray can make. A child exists only if
its weight (largest channel of its throughput) is at least ``min_weight``; along a path
with ``i`` reflections and ``j`` transmissions at branching hits the weight is at most
``a^i · t^j'``, with ``a`` the largest ``kr``, ``t`` the largest ``kt·max(color)`` and
``j' = j`` when every crossing filters (``[shading] filter = "surface"``), ``j' = ⌈(j − s)/2⌉``
when only entering does (``"object"``: every exit but ``s``, the closed transparent solids
that may hold the camera, follows an entry). Hits on other materials spawn one child,
whose weight factor is at most 1, unless total internal reflection moves ``kt`` onto a
``kr > 0`` ray (``kr + kt > 1``): then weights can grow and only the depth bounds the tree.
Not counted: under ``depth_convention = "povray"`` an index-matched crossing costs no level,
so a straight run of matched crossings (at most the surfaces one line meets) adds rays the
bound does not see.
"""

from __future__ import annotations

import math

from . import limits
from .fields import SceneError


def _factors(scene) -> tuple[float, float, bool, bool]:
    """``(a, t, branches, grows)``: the largest reflection and transmission weight
    factors, whether any material spawns two children, whether a weight can grow."""
    mats = list({id(o.material): o.material for o in scene.objects}.values())  # distinct
    a = max((m.kr for m in mats), default=0.0)
    t = max((m.kt * float(m.color.max()) for m in mats), default=0.0)
    branches = any(m.kr > 0 and m.kt > 0 for m in mats)
    grows = any(m.kr > 0 and m.kt > 0 and m.kr + m.kt > 1 for m in mats)
    return a, t, branches, grows


def tree_bound(scene) -> int:
    """An upper bound on the rays (the camera ray included) of one camera ray's tree."""
    depth = scene.image.max_depth
    a, t, branches, grows = _factors(scene)
    if not branches:
        return depth  # a chain: one child at most per hit
    mw = 0.0 if grows else scene.image.min_weight
    if mw <= 0.0:
        return (1 << depth) - 1
    solids = sum(o.material.kt > 0 and o.shape.closed for o in scene.objects)
    object_mode = scene.filter_mode == "object"
    log_mw = math.log(mw) - 1e-9  # a hair of slack against rounding of the products
    la, lt = math.log(a), math.log(t)
    total = 0
    for n in range(depth):  # n branch choices below the camera ray: level n + 1
        for i in range(n + 1):  # i reflections, j transmissions
            j = n - i
            paid = max(0, math.ceil((j - solids) / 2)) if object_mode else j
            if i * la + paid * lt >= log_mw:
                total += math.comb(n, i)
    return total


def check_ray_tree(scene, where: str = "image") -> int:
    """The bound on the render's rays (pixels × :func:`tree_bound`); refuse past
    :data:`~reference_tracer.limits.MAX_TREE_RAYS`.

    Raises
    ------
    SceneError
        Naming the fields that make the tree large and how to shrink it.
    """
    pixels = scene.image.width * scene.image.height
    per_ray = tree_bound(scene)
    total = pixels * per_ray
    if total <= limits.MAX_TREE_RAYS and per_ray <= limits.MAX_TREE_RAYS_PER_PIXEL:
        check_light_work(scene, per_ray, where)
        return total
    both = sorted({o.material.name for o in scene.objects
                   if o.material.kr > 0 and o.material.kt > 0})
    mats = ", ".join(f"materials.{n}" for n in both[:3]) + (", …" if len(both) > 3 else "")
    per = f"{per_ray:.3g}" if per_ray < 1e15 else f"about 2^{per_ray.bit_length() - 1}"
    over = (f"over the limit of {limits.MAX_TREE_RAYS_PER_PIXEL:,} rays per pixel"
            if per_ray > limits.MAX_TREE_RAYS_PER_PIXEL
            else f"over the limit of {limits.MAX_TREE_RAYS:,} rays")
    raise SceneError(
        f"{where}: the ray tree may reach {per} rays per pixel × {pixels:,} pixels, {over} "
        f"(kr > 0 and kt > 0 in {mats} branch at "
        f"every hit, up to image.max_depth = {scene.image.max_depth}, image.min_weight = "
        f"{scene.image.min_weight:g}); lower image.max_depth, raise image.min_weight or use "
        "fewer pixels")


def light_points(scene) -> int:
    """Light points shaded at each shading point: 1 per point, spot or directional light,
    ``n`` per ``n``-point light, ``n1·n2`` per grid (ambient terms are not lights here)."""
    return sum(getattr(light, "n_points", 1) for light in scene.lights)


def check_light_work(scene, per_ray: int | None = None, where: str = "image") -> int:
    """The bound on the light points a render shades (pixels × ray-tree bound × light
    points); refuse past :data:`~reference_tracer.limits.MAX_LIGHT_WORK_PER_PIXEL` per pixel
    or :data:`~reference_tracer.limits.MAX_LIGHT_WORK` in all.

    Every light point of every shading point costs its shading and, for a light that casts
    shadows, one shadow segment: the ray tree alone does not bound that work.

    Raises
    ------
    SceneError
        Naming the light with the most points and the fields that make the work large.
    """
    per_ray = tree_bound(scene) if per_ray is None else per_ray
    pixels = scene.image.width * scene.image.height
    points = light_points(scene)
    per_pixel = per_ray * points
    total = pixels * per_pixel
    if per_pixel <= limits.MAX_LIGHT_WORK_PER_PIXEL and total <= limits.MAX_LIGHT_WORK:
        return total
    big = max(scene.lights, key=lambda light: getattr(light, "n_points", 1))
    key = "grid" if getattr(big, "strategy", None) == "grid" else "samples"
    work = f"{per_ray:,} rays per pixel × {points:,} light points = {per_pixel:,} a pixel"
    over = (f"{work}, over the limit of {limits.MAX_LIGHT_WORK_PER_PIXEL:,}"
            if per_pixel > limits.MAX_LIGHT_WORK_PER_PIXEL
            else f"{work} × {pixels:,} pixels = {total:,}, over the limit of "
                 f"{limits.MAX_LIGHT_WORK:,}")
    raise SceneError(
        f"{where}: the render may shade {over} light points (the {big.kind} light's {key}: "
        f"{getattr(big, 'n_points', 1):,} points; image.max_depth = {scene.image.max_depth}); "
        "use fewer light points, lower image.max_depth or use fewer pixels")
