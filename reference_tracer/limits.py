"""Documented limits of every input: the ranges the renderer can honour.

One place for the numbers that scene validation, the command line and the docs
(``docs/hostile-input.md``) share. Each limit says what it protects: the maths (a value
outside the range gives infinities or NaN), the memory budget (an input that would
allocate more than the budget is refused before anything is allocated) or the time a
render can take. Values are chosen from what the maths needs, not from what the
fuzzer happened to find.
"""

from __future__ import annotations

#: Largest scene file read (bytes): room for MAX_OBJECTS one-line objects (a sphere is
#: ~130 bytes as tomli_w writes it). tomllib parses about 1 MB/s, so a file at the cap
#: is rejected or read in about 16 s; the scenes shipped are a few kB.
MAX_SCENE_BYTES = 16 << 20

#: Deepest nesting of arrays and inline tables ``[`` ``{`` in a scene file. A scene
#: needs 3 (``[[objects]]`` with a vector); tomllib recurses once per level.
MAX_NESTING = 32

#: Every number in a scene is 0 or has a magnitude in ``[MIN_MAGNITUDE, MAX_MAGNITUDE]``:
#: squares and fourth powers of coordinates (quartic roots of a torus) stay far from
#: overflow (1e120 ≪ 1.8e308) and from the subnormal range (1e-120 ≫ 2.2e-308).
MAX_MAGNITUDE = 1e30
MIN_MAGNITUDE = 1e-30

#: Coordinates and lengths of the camera and the objects are at most this many times
#: the scene's scale (the camera's distance to ``look_at``): a hit point at that
#: distance from the origin is still known to 2.2e-16 · 1e6 ≈ 2e-10 of the scale.
MAX_COORDINATE_RATIO = 1e6

#: Horizontal field of view, degrees. Below the minimum the image plane distance
#: ``(W/H)/(2 tan(fov/2))`` makes neighbouring pixels' directions differ by less than
#: about 1e-7 relative (a flat image of one value); at 180 it is 0.
MIN_FOV_DEG = 1e-3
MAX_FOV_DEG = 179.0

#: Spotlight cone (chapter profile): the profile divides by ``1 − cos(θ/2)``, which
#: is 0 in float64 below about 2e-6 degrees; 1e-3 keeps it above 3e-14.
MIN_SPOT_ANGLE_DEG = 1e-3

#: Attenuation coefficients ``[C_const, C_lin, C_quad]``: each 0 or in this range, so
#: ``1/(C_const + C_lin·d + C_quad·d²)`` stays below 1e12 wherever ``C_const > 0``.
MIN_ATTENUATION = 1e-12
MAX_ATTENUATION = 1e12

#: Colours (material colour, light colour, background, ambient) and material
#: coefficients ``ka, kd, ks``: at most this; with ``kr, kt ≤ 1`` no ray's weight can grow
#: along a path, so sums over any number of lights and bounces stay finite.
MAX_COLOR = 1e6

#: Index of refraction: relative indices n1/n2 stay within 1e6.
MIN_IOR = 1e-3
MAX_IOR = 1e3

#: Phong exponent ``n`` (and POV-Ray spot ``tightness``): ``cos^n`` underflows to 0 well
#: before the cap, so larger values only cost time to say nothing new.
MAX_EXPONENT = 1e6

#: Light points of one multi-point light (``samples``, or ``grid`` n1·n2), and over all
#: lights: the point arrays (24 bytes a point) stay below 6 MB, and the shadow-ray work
#: per shading point stays bounded.
MAX_LIGHT_POINTS = 1 << 16
MAX_TOTAL_LIGHT_POINTS = 1 << 18

#: Memory per pixel of a render (the float64 image, its transposed copy and the 16-bit
#: PNG rows): with :data:`MAX_PIXELS` the image part stays near 1 GiB.
BYTES_PER_PIXEL = 64

#: Image size (scene ``[image]`` and ``--width/--height``): each side, and the pixel
#: count. The float64 image of 2^24 pixels is 400 MB; the 16-bit PNG is written row
#: block by row block.
MAX_IMAGE_SIDE = 16384
MAX_PIXELS = 1 << 24

#: Closed transparent solids in one scene: no limit (None) — the integrator's medium
#: stack (media.py) grows whenever a ray is nested one solid deeper than it holds.
MAX_TRANSPARENT_SOLIDS: int | None = None

#: Objects and lights (not counting ambient terms) in one scene. From 64 objects on the
#: queries go through a BVH (bvh.py), logarithmic in the object count, with no per-object
#: culling masks; what bounds the objects is memory and the scene's loading time (peak
#: RSS and time at 100,000 spheres: docs/speed.md, "Many objects").
MAX_OBJECTS = 100_000
MAX_LIGHTS = 64

#: Recursion level (scene ``max_depth`` and ``--depth``).
MAX_DEPTH = 256

#: Rays of a whole render, bounded before it starts (reference_tracer/ray_tree.py): pixels
#: × the bound on one camera ray's tree. It is the largest render without branching (the
#: most pixels, each a chain of :data:`MAX_DEPTH` rays), so a branching tree may cost no
#: more than that; 200 nested glass spheres with kr, kt > 0 at max_depth 256 pass it by
#: orders of magnitude at any size and are refused at once instead of running for days.
MAX_TREE_RAYS = MAX_PIXELS * MAX_DEPTH

#: Rays of one camera ray's tree: at most MAX_DEPTH times the deepest chain (MAX_DEPTH
#: rays), so even a tiny image cannot hide an exponential tree under MAX_TREE_RAYS (at
#: 3×2 pixels that cap alone would allow 7·10⁸ rays a pixel, hours of rendering).
MAX_TREE_RAYS_PER_PIXEL = MAX_DEPTH * MAX_DEPTH

#: Light points shaded over one camera ray's tree: its ray bound (ray_tree.tree_bound) × the
#: light points of all the scene's lights (1 for a point, spot or directional light, n for
#: an n-point one, n1·n2 for a grid), checked with the ray tree (ray_tree.check_light_work).
#: Each light point of each shading point costs its direction, attenuation and highlight,
#: and a shadow segment against every object its culling keeps. Every ray of the largest
#: legal tree (MAX_TREE_RAYS_PER_PIXEL) lit by MAX_LIGHTS point lights: 2^22. Without it a
#: 3×2 image could ask for 2^16 rays a pixel × 2^18 light points (weeks of rendering).
MAX_LIGHT_WORK_PER_PIXEL = MAX_TREE_RAYS_PER_PIXEL * MAX_LIGHTS

#: Light points shaded over a whole render: pixels × the per-pixel count above. Every ray of
#: the largest legal chain render (MAX_TREE_RAYS) lit by MAX_LIGHTS point lights: 2^38, about
#: three days at the ~1 µs a light point of large batches (docs/scene-format.md, "Limits
#: of the work").
MAX_LIGHT_WORK = MAX_TREE_RAYS * MAX_LIGHTS

#: Worker processes (``--workers``): more than this only adds memory (each worker holds
#: a copy of the scene) on any machine this code will meet.
MAX_WORKERS = 256

#: Light seeds are 64-bit.
MAX_SEED = (1 << 64) - 1

#: Messages: values longer than this many characters are elided, and one message is at
#: most :data:`MAX_MESSAGE` characters (the numbers are safe_io's, shared with optics_checks).
from safe_io.text import MAX_MESSAGE, MAX_VALUE_CHARS  # noqa: E402, F401

#: Working set of one render process in bytes, the final image buffers excluded (the
#: float64 image and its 16-bit copy, 30 bytes a pixel): the integrator splits any
#: generation of rays whose temporaries would exceed a quarter of it (integrator.ray_cap),
#: and light points are shaded 16 at a time, so no legal scene needs more (tested in
#: tests/hostile/test_memory.py, measured at the maxima by benchmarks/memory.py).
MEMORY_BUDGET = 256 << 20
