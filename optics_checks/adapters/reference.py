"""Adapter for the project's reference tracer: the only module here importing ``reference_tracer``.

The tracer works on structure-of-arrays batches of shape ``(3, N)``; the protocol uses
``(N, 3)``, so every call transposes in and out. Its conventions otherwise match the
protocol (``d`` toward the surface, ``n`` on the incident side, ``eta = n_i/n_t``).
"""

from __future__ import annotations

import numpy as np


class ReferenceAdapter:
    """The reference tracer as an :class:`optics_checks.protocol.Implementation`.

    ``render`` is provided only when ``reference_tracer.render_file`` exists, so the
    render-level checks skip (rather than fail) while the tracer's renderer is missing.
    """

    name = "reference_tracer"
    dtype = np.float64
    #: ``refract`` face-forwards a normal on the transmitted side: opt in to those checks.
    robustness = True

    def __init__(self) -> None:
        from reference_tracer import optics, rays, roots, sampling, shapes, vec, world

        self._optics = optics
        self._sampling = sampling
        self._rays, self._roots, self._shapes, self._vec = rays, roots, shapes, vec
        self._first_positive = world.first_positive
        try:
            from reference_tracer import render_file
        except ImportError:
            return
        self.render = lambda scene_path, width, height: render_file(scene_path, width, height)

    def reflect(self, d: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Mirror directions, shape (N, 3)."""
        return self._optics.reflect(np.asarray(d).T, np.asarray(n).T).T

    def refract(self, d: np.ndarray, n: np.ndarray, eta: float | np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Transmitted directions (N, 3) and TIR mask (N,).

        The protocol allows a normal on either side; the tracer's ``refract`` takes the
        facing normal (its hits carry one), so the normal is face-forwarded here.
        """
        d, n = np.broadcast_arrays(np.asarray(d), np.asarray(n))
        n_rays, d, n = len(d), d.T, n.T
        n = np.where(self._vec.dot(d, n) > 0.0, -n, n)
        t, tir = self._optics.refract(d, n, eta)
        return t.T, np.broadcast_to(tir, (n_rays,))

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        """Unpolarised dielectric reflectance, shape (N,)."""
        return self._optics.fresnel(cos_i, eta)

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        """Area-uniform unit vectors (N, 3) from ``u`` (N, 2)."""
        return self._sampling.uniform_sphere(u).T

    # Numerical-stability capabilities (optics_checks.stability)

    def _shape(self, spec: dict):
        cls, params = self._shapes.SHAPES[spec["shape"]]
        return cls(**{k: spec[k] for k in params if k in spec})

    def intersect(self, shape: dict, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Nearest ``t > 0`` (N,) of the rays with ``shape``, ``inf`` on a miss."""
        o, d = np.asarray(origins, dtype=np.float64).T, np.asarray(directions, dtype=np.float64).T
        return self._first_positive(self._shape(shape).roots(o, d))

    def intersect_spawned(self, shapes: list[dict], surface: int, points: np.ndarray,
                          directions: np.ndarray) -> np.ndarray:
        """The tracer's own spawning: refine onto the surface, offset along the normal
        (``reference_tracer.rays.spawn`` with the shape's magnitude), then the nearest
        ``t > 0`` over ``shapes``."""
        built = [self._shape(s) for s in shapes]
        p = np.asarray(points, dtype=np.float64).T
        d = np.asarray(directions, dtype=np.float64).T
        own = built[surface]
        p = own.refine(p)
        o = self._rays.spawn(p, own.normal(p), d, own.magnitude())  # as the integrator
        t = np.full(p.shape[1], np.inf)
        for shp in built:
            t = np.minimum(t, self._first_positive(shp.roots(o, d)))
        # distance from the given point: the spawn offset's component along d
        return t + self._vec.dot(o - np.asarray(points, dtype=np.float64).T, d)

    def solve_quadratic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 2) of ``a t² + b t + c`` (``reference_tracer.roots.quadratic``)."""
        c = np.asarray(coeffs, dtype=np.float64)
        return self._roots.quadratic(c[:, 0], c[:, 1], c[:, 2]).T

    def solve_quartic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 4), ``inf`` padded (``reference_tracer.roots.quartic``)."""
        c = np.asarray(coeffs, dtype=np.float64)
        return self._roots.quartic(tuple(c.T)).T

    def normalize(self, v: np.ndarray) -> np.ndarray:
        """Unit vectors (N, 3) (``reference_tracer.vec.normalize``)."""
        return self._vec.normalize(np.asarray(v, dtype=np.float64).T).T
