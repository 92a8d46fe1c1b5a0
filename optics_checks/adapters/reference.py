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

    def __init__(self) -> None:
        from reference_tracer import optics, sampling

        self._optics = optics
        self._sampling = sampling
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
        """Transmitted directions (N, 3) and TIR mask (N,)."""
        t, tir = self._optics.refract(np.asarray(d).T, np.asarray(n).T, eta)
        return t.T, np.broadcast_to(tir, (len(d),))

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        """Unpolarised dielectric reflectance, shape (N,)."""
        return self._optics.fresnel(cos_i, eta)

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        """Area-uniform unit vectors (N, 3) from ``u`` (N, 2)."""
        return self._sampling.uniform_sphere(u).T
