"""Negative controls: small, deliberately wrong implementations the suite must reject.

They double as examples of writing an implementation or an adapter. Each wrong one
changes a single function of the reference adapter and lists, in ``caught_by``, the
checks meant to catch it; the project's tests require each to fail exactly those.
:class:`Float32Implementation` is a *positive* control: correct formulas evaluated in
float32, which must pass everything because bounds scale with the declared precision.

Use them from the command line, e.g.
``optics-checks run --impl optics_checks.controls:SchlickFresnel``.
"""

from __future__ import annotations

import numpy as np

from .adapters.reference import ReferenceAdapter


class EtaInverted(ReferenceAdapter):
    """Refracts with ``n_t/n_i`` where ``n_i/n_t`` is meant (pbrt's convention, unadapted)."""

    name = "control: eta inverted"
    caught_by = frozenset({"snell_law", "snell_oracle", "tir_condition", "tir_critical_angle"})

    def refract(self, d, n, eta):
        return super().refract(d, n, 1.0 / np.asarray(eta, dtype=np.float64))


class TirNeverReported(ReferenceAdapter):
    """Clamps ``1 − η² sin²θi`` at 0 and never reports total internal reflection."""

    name = "control: TIR never reported"
    caught_by = frozenset({"tir_condition", "tir_critical_angle"})

    def refract(self, d, n, eta):
        d, n = np.asarray(d), np.asarray(n)
        eta = np.asarray(eta, dtype=np.float64).reshape(-1, 1)
        cos_i = -np.sum(d * n, axis=1, keepdims=True)
        cos_t = np.sqrt(np.maximum(0.0, 1.0 - eta**2 * (1.0 - cos_i**2)))
        t = eta * d + (eta * cos_i - cos_t) * n
        return t / np.linalg.norm(t, axis=1, keepdims=True), np.zeros(len(d), dtype=bool)


class SchlickFresnel(ReferenceAdapter):
    """Schlick's approximation ``R0 + (1 − R0)(1 − cos θi)^5`` where exact Fresnel is claimed."""

    name = "control: Schlick for exact Fresnel"
    caught_by = frozenset({"fresnel_golden", "fresnel_energy", "fresnel_reciprocity"})

    def fresnel(self, cos_i, eta):
        cos_i = np.asarray(cos_i, dtype=np.float64)
        r0 = ((1.0 - np.asarray(eta)) / (1.0 + np.asarray(eta))) ** 2
        return r0 + (1.0 - r0) * (1.0 - cos_i) ** 5


class ThetaUniformSampler(ReferenceAdapter):
    """The chapter's sphere recipe: θ uniform in [0, π], φ uniform (bunches at the poles)."""

    name = "control: theta-uniform sphere sampler"
    caught_by = frozenset({"sampling_chi2", "sampling_z2_moment"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        theta, phi = np.pi * u[:, 0], 2.0 * np.pi * u[:, 1]
        s = np.sin(theta)
        return np.stack([s * np.cos(phi), s * np.sin(phi), np.cos(theta)], axis=1)


#: The wrong implementations, for parametrised tests.
NEGATIVE_CONTROLS = (EtaInverted, TirNeverReported, SchlickFresnel, ThetaUniformSampler)


class Float32Implementation:
    """Correct optics evaluated in float32, written directly against the (N, 3) protocol.

    A positive control for precision scaling: with ``dtype = float32`` it must pass every
    check; :class:`Float32ClaimingFloat64` (same code, no declaration) must not.
    """

    name = "control: float32 implementation"
    dtype = np.float32

    def reflect(self, d, n):
        d, n = np.asarray(d, np.float32), np.asarray(n, np.float32)
        return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n

    def refract(self, d, n, eta):
        d, n = np.asarray(d, np.float32), np.asarray(n, np.float32)
        eta = np.broadcast_to(np.asarray(eta, np.float32), (len(d),)).reshape(-1, 1)
        cos_i = -np.sum(d * n, axis=1, keepdims=True)
        k = 1 - eta * eta * ((1 - cos_i) * (1 + cos_i))
        tir = k[:, 0] < 0
        t = eta * d + (eta * cos_i - np.sqrt(np.maximum(k, 0))) * n
        return t, tir

    def fresnel(self, cos_i, eta):
        c = np.asarray(cos_i, np.float32)
        e = np.broadcast_to(np.asarray(eta, np.float32), c.shape)
        k = 1 - e * e * ((1 - c) * (1 + c))
        ct = np.sqrt(np.maximum(k, 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            rs = (e * c - ct) / (e * c + ct)
            rp = (c - e * ct) / (c + e * ct)
        r = np.where(k < 0, np.float32(1), (rs * rs + rp * rp) / 2)
        return np.where(e == 1, np.float32(0), r)

    def sample_sphere(self, u):
        u = np.asarray(u, np.float32)
        z = 1 - 2 * u[:, 0]
        r = np.sqrt(np.maximum(0, (1 - z) * (1 + z)))
        phi = np.float32(2 * np.pi) * u[:, 1]
        return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


class Float32ClaimingFloat64(Float32Implementation):
    """The float32 code above without its declaration: held to float64 accuracy, it fails."""

    name = "control: float32 code declared float64"
    dtype = np.float64
