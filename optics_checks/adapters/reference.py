"""Adapter for the project's reference tracer: a door to ``reference_tracer``.

With :mod:`.reference32` (the same adapter in float32) and :mod:`.reference_povray`, the
only modules of ``optics_checks`` that import the tracer (``tests/test_architecture.py``
enforces it); the checks reach it through the protocol only.

The tracer works on structure-of-arrays batches of shape ``(3, N)``; the protocol uses
``(N, 3)``, so every call transposes in and out. Its conventions otherwise match the
protocol (``d`` toward the surface, ``eta = n_i/n_t``); the protocol's normal may lie on
either side, the tracer's ``refract`` takes the facing one, so the adapter face-forwards.

Precision is a parameter: every input is cast to the adapter's ``dtype`` and the tracer's
functions compute in the dtype of their inputs (:mod:`reference_tracer.precision`);
``render`` renders the scene at that precision. Results go back as float64 arrays.
"""

from __future__ import annotations

import numpy as np


class ReferenceAdapter:
    """The reference tracer as an :class:`optics_checks.protocol.Implementation`.

    Parameters
    ----------
    dtype : numpy float type
        Precision of every computation (float64 by default).
    """

    name = "reference_tracer"
    dtype = np.float64
    #: ``refract`` face-forwards a normal on the transmitted side: opt in to those checks.
    robustness = True

    def __init__(self, dtype=None) -> None:
        from reference_tracer import optics, precision, rays, roots, sampling, shapes, vec, world

        if dtype is not None:
            self.dtype = dtype
        self._precision = np.dtype(self.dtype).name
        self._optics, self._sampling, self._cast = optics, sampling, precision.cast_attributes
        self._rays, self._roots, self._shapes, self._vec = rays, roots, shapes, vec
        self._first_positive = world.first_positive

    def _in(self, a) -> np.ndarray:
        """An input array in the adapter's precision."""
        return np.asarray(a, dtype=self.dtype)

    def _call(self, f, *args):
        """``f(*args)`` under the precision's error state, results as float64."""
        with np.errstate(**({} if self.dtype == np.float64 else {"all": "ignore"})):
            out = f(*args)
        if isinstance(out, tuple):
            return tuple(_out(x) for x in out)
        return _out(out)

    def render(self, scene_path, width: int, height: int) -> np.ndarray:
        """Linear (H, W, 3) image of a scene file, rendered at the adapter's precision."""
        from reference_tracer import load_scene, render, with_overrides

        scene = with_overrides(load_scene(scene_path), width=width, height=height,
                               precision=self._precision)
        return render(scene)[0].astype(np.float64)

    def render_png(self, scene_path, width: int, height: int, path) -> None:
        """The tracer's own output file: ``reference-tracer render SCENE -o PATH`` (its
        16-bit linear PNG), at the adapter's precision."""
        self._cli(scene_path, width, height, ["-o", str(path)])

    def render_preview(self, scene_path, width: int, height: int, path) -> None:
        """The tracer's 8-bit sRGB preview: ``reference-tracer render … --preview PATH``
        (its 16-bit output goes to a temporary file)."""
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory(prefix="optics_checks_preview_") as tmp:
            self._cli(scene_path, width, height,
                      ["-o", str(Path(tmp) / "out.png"), "--preview", str(path)])

    def _cli(self, scene_path, width: int, height: int, outputs: list[str]) -> None:
        """Run the tracer's command line in this process (one worker, quiet).

        The scene is read by the tracer's loader first, so that a scene the format refuses
        raises its ``SceneError`` (a ``ValueError``, as the protocol asks), not the exit
        status 2 the command line answers it with."""
        from reference_tracer import load_scene
        from reference_tracer.cli import main

        load_scene(scene_path)
        status = main(["render", str(scene_path), "--width", str(width), "--height",
                       str(height), "--precision", self._precision, "--workers", "1", "-q",
                       *outputs])
        if status != 0:
            raise RuntimeError(f"reference-tracer render exited with status {status}")

    def reflect(self, d: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Mirror directions, shape (N, 3)."""
        return self._call(lambda: self._optics.reflect(self._in(d).T, self._in(n).T).T)

    def refract(self, d: np.ndarray, n: np.ndarray, eta: float | np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Transmitted directions (N, 3) and TIR mask (N,).

        The protocol allows a normal on either side; the tracer's ``refract`` takes the
        facing normal (its hits carry one), so the normal is face-forwarded here.
        """
        d, n = np.broadcast_arrays(self._in(d), self._in(n))
        n_rays, d, n = len(d), d.T, n.T
        n = np.where(self._vec.dot(d, n) > 0.0, -n, n)
        t, tir = self._call(self._optics.refract, d, n, self._in(eta))
        return t.T, np.broadcast_to(tir, (n_rays,))

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        """Unpolarised dielectric reflectance, shape (N,)."""
        return self._call(self._optics.fresnel, self._in(cos_i), self._in(eta))

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        """Area-uniform unit vectors (N, 3) from ``u`` (N, 2)."""
        return self._call(self._sampling.uniform_sphere, self._in(u)).T

    def sphere_light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        """A sphere light's sample directions (n, 3) (``reference_tracer.sampling.
        sphere_points``), seeded."""
        return self._call(self._sampling.sphere_points, int(n), strategy,
                          np.random.default_rng(seed)).T

    # Numerical-stability capabilities (optics_checks.stability)

    def _shape(self, spec: dict):
        """The shape of a catalogue spec, built as a scene would, in the adapter's dtype:
        a field the spec omits takes the scene format's default, read by the tracer's
        own scene reader (the plane's ``point``, a cylinder's ``capped``)."""
        from reference_tracer.fields import Table

        cls = self._shapes.SHAPES[spec["shape"]]
        table = Table(spec, "shape")
        given = {**spec, **{k: f(table, k) for k, f in cls.fields.items() if k not in spec}}
        return self._cast(self._shapes.build(given), self.dtype)

    def intersect(self, shape: dict, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Nearest ``t > 0`` (N,) of the rays with ``shape``, ``inf`` on a miss."""
        o, d = self._in(origins).T, self._in(directions).T
        shp = self._shape(shape)
        return self._call(lambda: self._first_positive(shp.roots(o, d)))

    def intersect_spawned(self, shapes: list[dict], surface: int, points: np.ndarray,
                          directions: np.ndarray) -> np.ndarray:
        """The tracer's own spawning: refine onto the surface, offset along the normal
        (``reference_tracer.rays.spawn`` with the shape's magnitude), then the nearest
        ``t > 0`` over ``shapes``."""
        built = [self._shape(s) for s in shapes]
        p0, d = self._in(points).T, self._in(directions).T

        def run():
            own = built[surface]
            p = own.refine(p0)
            o = self._rays.spawn(p, own.normal(p), d, own.magnitude())  # as the integrator
            t = np.full(p.shape[1], np.inf, dtype=self.dtype)
            for shp in built:
                t = np.minimum(t, self._first_positive(shp.roots(o, d)))
            # distance from the given point: the spawn offset's component along d
            return t + self._vec.dot(o - p0, d)
        return self._call(run)

    def occluded(self, shapes: list[dict], points: np.ndarray, ends: np.ndarray,
                 light: tuple) -> np.ndarray:
        """The tracer's own shadow query: a world of the opaque ``shapes``
        (``World``, linear scan), its per-point culling toward the light's ball
        (``World.occluder_masks``: bounding cones, ``Shape.may_shadow``) and its
        transmittance along each segment (``Shape.occludes``/``clears`` certificates,
        then roots); occluded where no light gets through."""
        from reference_tracer.scene import parse_scene
        from reference_tracer.world import World

        objects = [dict(s, material="opaque") for s in shapes]
        scene = parse_scene({
            "camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "up": [0, 1, 0]},
            "image": {"width": 1, "height": 1, "precision": self._precision},
            "materials": {"opaque": {"color": [1, 1, 1]}}, "objects": objects})
        world = World(scene)
        p, q = self._in(points).T, self._in(ends).T
        centre, radius = self._in(light[0]).reshape(3, 1), float(light[1])

        def run():
            v = q - p
            length = self._vec.norm(v)
            d = v / length
            n = p.shape[1]
            masks, crossed = (world.occluder_masks(p, centre, radius,
                                                   own=np.full(n, -1),
                                                   side=np.zeros(n, dtype=np.int8))
                              if world.shadow_culling else (None, None))
            return world.transmittance(p, d, length, scene.filter_mode, masks, crossed)[0]
        return self._call(run) == 0.0

    def light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        """A multi-point light's unit-square points (``reference_tracer.sampling.
        square_points``), seeded."""
        return self._call(self._sampling.square_points, int(n), strategy,
                          np.random.default_rng(seed))

    def solve_quadratic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 2) of ``a t² + b t + c`` (``reference_tracer.roots.quadratic``)."""
        c = self._in(coeffs)
        return self._call(self._roots.quadratic, c[:, 0], c[:, 1], c[:, 2]).T

    def solve_quartic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 4), ``inf`` padded (``reference_tracer.roots.quartic``)."""
        c = self._in(coeffs)
        return self._call(self._roots.quartic, tuple(c.T)).T

    def normalize(self, v: np.ndarray) -> np.ndarray:
        """Unit vectors (N, 3) (``reference_tracer.vec.normalize``)."""
        return self._call(self._vec.normalize, self._in(v).T).T


def _out(x):
    """A result as the protocol takes it: float arrays in float64, others unchanged."""
    a = np.asarray(x)
    return a.astype(np.float64) if a.dtype.kind == "f" else a
