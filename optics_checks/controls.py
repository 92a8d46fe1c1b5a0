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

import contextlib
import inspect
import sys
import textwrap
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from .adapters.reference import ReferenceAdapter


@contextlib.contextmanager
def _shape_attribute(adapter: ReferenceAdapter, kind: str, name: str,
                     make: Callable[[Any], Any]) -> Iterator[None]:
    """Within the block, the adapter's tracer shape class ``kind`` has ``name`` set to
    ``make(original)``; the original (its own or inherited) is restored on exit."""
    cls = adapter._shapes.SHAPES[kind]
    own, original = name in vars(cls), getattr(cls, name)
    saved = vars(cls).get(name)
    setattr(cls, name, make(original))
    try:
        yield
    finally:
        if own:
            setattr(cls, name, saved)
        else:
            delattr(cls, name)


def _source_patched(f, old: str, new: str, tag: str):
    """The function ``f`` recompiled from its source with ``old`` replaced by ``new`` (in
    its module's namespace): one tracer line edited for a control."""
    src = textwrap.dedent(inspect.getsource(f))
    wrong = src.replace(old, new)
    assert wrong != src, f"{f.__qualname__} changed: update the control {tag}"
    space = dict(vars(sys.modules[f.__module__]))
    exec(compile(wrong, f"<{tag}>", "exec"), space)  # noqa: S102
    return space[f.__name__]


class EtaInverted(ReferenceAdapter):
    """Refracts with ``n_t/n_i`` where ``n_i/n_t`` is meant (pbrt's convention, unadapted)."""

    name = "control: eta inverted"
    caught_by = frozenset({"snell_law", "snell_oracle", "tir_condition", "tir_critical_angle",
                           "snell_near_special"})

    def refract(self, d, n, eta):
        return super().refract(d, n, 1.0 / np.asarray(eta, dtype=np.float64))


class TirNeverReported(ReferenceAdapter):
    """Clamps ``1 − η² sin²θi`` at 0 and never reports total internal reflection."""

    name = "control: TIR never reported"
    caught_by = frozenset({"tir_condition", "tir_critical_angle", "snell_near_special"})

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
    caught_by = frozenset({"fresnel_golden", "fresnel_energy", "fresnel_reciprocity",
                           "fresnel_near_special"})

    def fresnel(self, cos_i, eta):
        cos_i = np.asarray(cos_i, dtype=np.float64)
        r0 = ((1.0 - np.asarray(eta)) / (1.0 + np.asarray(eta))) ** 2
        return r0 + (1.0 - r0) * (1.0 - cos_i) ** 5


class ThetaUniformSampler(ReferenceAdapter):
    """The chapter's sphere recipe: θ uniform in [0, π], φ uniform (bunches at the poles)."""

    name = "control: theta-uniform sphere sampler"
    caught_by = frozenset({"sampling_chi2", "sampling_moments", "sampling_jacobian"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        theta, phi = np.pi * u[:, 0], 2.0 * np.pi * u[:, 1]
        s = np.sin(theta)
        return np.stack([s * np.cos(phi), s * np.sin(phi), np.cos(theta)], axis=1)


class RetroReflector(ReferenceAdapter):
    """``reflect`` returns ``−d``: equal angles, coplanar, unit and an involution, yet wrong."""

    name = "control: retro-reflector"
    caught_by = frozenset({"reflection_oracle"})

    def reflect(self, d, n):
        return -np.asarray(d, dtype=np.float64)


class _GrazingDefect(ReferenceAdapter):
    """Right except where ``|d·n| <`` :attr:`threshold` (below every ordinary case)."""

    threshold = 5e-10

    def wrong(self, d, n):  # pragma: no cover - overridden
        raise NotImplementedError

    def reflect(self, d, n):
        d, n = np.asarray(d, dtype=np.float64), np.asarray(n, dtype=np.float64)
        r = super().reflect(d, n)
        graze = np.abs(np.sum(d * n, axis=1)) < self.threshold
        return np.where(graze[:, None], self.wrong(d, n), r)


class GrazingRetro(_GrazingDefect):
    """``−d`` near grazing incidence only: every reflection law still holds."""

    name = "control: retro-reflects below |d·n| 5e-10"
    caught_by = frozenset({"reflection_oracle"})

    def wrong(self, d, n):
        return -d


class GrazingPassThrough(_GrazingDefect):
    """``d`` (no reflection) near grazing incidence: the angle law breaks by ``2|d·n|``."""

    name = "control: passes through below |d·n| 5e-10"
    caught_by = frozenset({"reflection_oracle", "reflection_angle"})

    def wrong(self, d, n):
        return d


class GrazingNaN(_GrazingDefect):
    """NaN near grazing incidence (a 0/0 in a normalisation): every reflection check fails."""

    name = "control: NaN below |d·n| 5e-10"
    # batch_reflect: its mixed batch has grazing rows, and reflect promises finite values
    caught_by = frozenset({"reflection_oracle", "reflection_angle", "reflection_coplanar",
                           "reflection_unit", "reflection_involution", "batch_reflect"})

    def wrong(self, d, n):
        return np.full_like(d, np.nan)


class StrictDiscriminant(ReferenceAdapter):
    """A quadratic solver that needs ``Δ > 0`` strictly: a double root (tangent ray) is lost."""

    name = "control: strict discriminant (double root dropped)"
    caught_by = frozenset({"stability_quadratic"})

    def solve_quadratic(self, coeffs):
        c = np.asarray(coeffs, dtype=np.float64)
        roots = super().solve_quadratic(c)
        disc = c[:, 1] ** 2 - 4 * c[:, 0] * c[:, 2]
        return np.where((disc > 0)[:, None], roots, np.nan)


class QuarticDropsMultipleRoot(ReferenceAdapter):
    """A quartic solver that discards roots agreeing to 1e-6 (it "deduplicates" tangencies)."""

    name = "control: quartic drops multiple roots"
    caught_by = frozenset({"stability_quartic", "roots_quartic_corpus"})

    def solve_quartic(self, coeffs):
        r = np.array(super().solve_quartic(coeffs), dtype=np.float64)
        for row in r:
            for i in range(4):
                for j in range(4):
                    if i != j and np.isfinite(row[i]) and np.isfinite(row[j]) and \
                            abs(row[i] - row[j]) <= 1e-6 * abs(row[i]):
                        row[i] = row[j] = np.inf
        return r


class FactorErrorSignedScale(ReferenceAdapter):
    """A quartic solver whose factorisation backward error scales the ``β`` residual by
    ``(1 − weight)(|β1| + |β2|) + weight·(β1 + β2)`` (signed β for weight 1, the
    default): where a β is negative the error shrinks or goes negative, and the wrong one
    of the two candidate factorisations is kept. The tracer's own solver with only that
    measure replaced (its module global, restored after the call). Aimed at the ninth
    stop's live ``_factor_error`` mutants (docs/function-checks.md §4)."""

    name = "control: factorisation error with signed β in its scale"
    caught_by = frozenset({"roots_quartic_corpus"})
    weight = 1.0

    def solve_quartic(self, coeffs):
        roots, w = self._roots, self.weight
        right = roots._factor_error

        def signed(a, b, c, d, al1, be1, al2, be2):
            tiny = np.finfo(np.asarray(a).dtype).tiny
            e = np.abs(al1 + al2 - a) / (np.abs(al1) + np.abs(al2) + np.abs(a) + tiny)
            t = al1 * al2
            scale = (1.0 - w) * (np.abs(be1) + np.abs(be2)) + w * (be1 + be2)
            e += np.abs(be1 + be2 + t - b) / (scale + np.abs(t) + np.abs(b) + tiny)
            u, v = al1 * be2, al2 * be1
            e += np.abs(u + v - c) / (np.abs(u) + np.abs(v) + np.abs(c) + tiny)
            q = be1 * be2
            return e + np.abs(q - d) / (np.abs(q) + np.abs(d) + tiny)

        roots._factor_error = signed
        try:
            return super().solve_quartic(coeffs)
        finally:
            roots._factor_error = right


def _sphere(z: np.ndarray, phi: np.ndarray) -> np.ndarray:
    r = np.sqrt(np.maximum(0.0, (1.0 - z) * (1.0 + z)))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def _newton(cdf, pdf, target: np.ndarray, x0: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Invert a smooth monotone CDF by Newton's method from ``x0`` (an O(ε) guess: five
    quadratically convergent steps reach rounding level for |ε| ≤ 0.1)."""
    x = x0
    for _ in range(5):
        x = np.clip(x - (cdf(x) - target) / pdf(x), lo, hi)
    return x


class IgnoresU(ReferenceAdapter):
    """Draws its own random numbers: uniform in law, but not a function of ``u``."""

    name = "control: sphere sampler ignoring u"
    caught_by = frozenset({"sampling_deterministic", "batch_sample_sphere"})

    def __init__(self) -> None:
        super().__init__()
        self._rng = np.random.default_rng()

    def sample_sphere(self, u):
        return super().sample_sphere(self._rng.random((len(u), 2)))


class FibonacciSpiral(ReferenceAdapter):
    """A fixed Fibonacci spiral of ``len(u)`` points: too uniform, and blind to ``u``."""

    name = "control: Fibonacci spiral of len(u) points"
    # Its Jacobian is reported "not a smooth warp" (the offsets sit in a batch of another
    # size, so the spiral is another one); the two-sided tests see it is too uniform.
    caught_by = frozenset({"sampling_deterministic", "sampling_sensitive", "sampling_chi2",
                           "sampling_azimuth", "sampling_independence", "batch_sample_sphere"})

    def sample_sphere(self, u):
        n = len(u)
        i = np.arange(n)
        z = 1.0 - (2.0 * i + 1.0) / n
        return _sphere(z, 2.0 * np.pi * np.mod(i * (np.sqrt(5.0) - 1.0) / 2.0, 1.0))


class P2Tilt(ReferenceAdapter):
    """Density ∝ 1 + ε·P₂(z) on the sphere (ε = 1 %): a smooth warp, subtly biased.

    ``z = F⁻¹(u₁)`` with ``F(z) = (z + 1)/2 + ε(z³ − z)/4``, ``φ = 2πu₂``.
    """

    name = "control: 1 % P2(z) tilt"
    eps = 0.01
    caught_by = frozenset({"sampling_jacobian", "sampling_moments"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        e = self.eps
        z = _newton(lambda z: (z + 1) / 2 + e * (z**3 - z) / 4,
                    lambda z: 0.5 + e * (3 * z * z - 1) / 4, u[:, 0], 2 * u[:, 0] - 1, -1.0, 1.0)
        return _sphere(z, 2.0 * np.pi * u[:, 1])


class ThetaMixture(ReferenceAdapter):
    """A 1 % mixture with the θ-uniform recipe: ``u₁ < ε`` picks it (``u₁/ε`` reused)."""

    name = "control: 1 % theta-uniform mixture"
    eps = 0.01
    caught_by = frozenset({"sampling_jacobian", "sampling_moments"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        e = self.eps
        mix = u[:, 0] < e
        z = np.where(mix, np.cos(np.pi * u[:, 0] / e), 1.0 - 2.0 * (u[:, 0] - e) / (1 - e))
        return _sphere(z, 2.0 * np.pi * u[:, 1])


class AzimuthTilt(ReferenceAdapter):
    """Azimuth density ∝ 1 + ε cos φ (ε = 1 %): ``φ = G⁻¹(u₂)``, ``G = (φ + ε sin φ)/2π``."""

    name = "control: 1 % azimuth tilt"
    eps = 0.01
    caught_by = frozenset({"sampling_jacobian", "sampling_azimuth"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        e = self.eps
        phi = _newton(lambda p: (p + e * np.sin(p)) / (2 * np.pi),
                      lambda p: (1 + e * np.cos(p)) / (2 * np.pi), u[:, 1], 2 * np.pi * u[:, 1],
                      0.0, 2 * np.pi)
        return _sphere(1.0 - 2.0 * u[:, 0], phi)


#: Families of biased samplers, ``family(eps)`` -> implementation (``benchmarks/power.py``).
BIAS_FAMILIES = {"P2 tilt": P2Tilt, "theta-uniform mixture": ThetaMixture,
                 "azimuth tilt": AzimuthTilt}


def biased(family: str, eps: float) -> ReferenceAdapter:
    """A sampler of a :data:`BIAS_FAMILIES` family with bias ``eps`` (0: the reference)."""
    impl = BIAS_FAMILIES[family]()
    impl.eps = eps
    return impl


class HashedRejectionSampler(ReferenceAdapter):
    """A *correct* sampler that is no smooth warp: a rejection sampler seeded by ``u``.

    Each row hashes the bits of its ``u`` (splitmix64) into a stream of uniforms and keeps
    the first point of the cube inside the unit ball, normalised. Deterministic and
    uniform, but discontinuous everywhere in ``u``: ``sampling_jacobian`` reports "not a
    smooth warp" (skipped) and every other check passes.
    """

    name = "positive control: u-seeded rejection sampler"

    @staticmethod
    def _mix(x: np.ndarray) -> np.ndarray:
        x = (x + np.uint64(0x9E3779B97F4A7C15))
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return x ^ (x >> np.uint64(31))

    def sample_sphere(self, u):
        u = np.ascontiguousarray(u, dtype=np.float64)
        bits = u.view(np.uint64)
        with np.errstate(over="ignore"):
            key = self._mix(bits[:, 0] ^ self._mix(bits[:, 1]))
            out = np.zeros((len(u), 3))
            todo = np.arange(len(u))
            counter = np.uint64(0)
            while todo.size:
                draws = []
                for _ in range(3):
                    counter += np.uint64(1)
                    h = self._mix(key[todo] + counter * np.uint64(0xD1B54A32D192ED03))
                    draws.append((h >> np.uint64(11)).astype(np.float64) * 2.0**-53 * 2 - 1)
                p = np.stack(draws, axis=1)
                r2 = np.sum(p * p, axis=1)
                ok = (r2 <= 1.0) & (r2 > 1e-6)
                out[todo[ok]] = p[ok] / np.sqrt(r2[ok])[:, None]
                todo = todo[~ok]
        return out


#: The wrong implementations, for parametrised tests.
NEGATIVE_CONTROLS = (EtaInverted, TirNeverReported, SchlickFresnel, ThetaUniformSampler,
                     RetroReflector, GrazingRetro, GrazingPassThrough, GrazingNaN,
                     StrictDiscriminant, QuarticDropsMultipleRoot, IgnoresU, FibonacciSpiral,
                     P2Tilt, ThetaMixture, AzimuthTilt, FactorErrorSignedScale)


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


# Controls of the ranges and promises the function checks probe (issue 24): a special
# point approached but not reached, a fixed epsilon, a batch-wide decision, a repaired
# promise, a k-to-1 warp. Each fails exactly the checks written for its class.

class EtaNearOneMatched(ReferenceAdapter):
    """Treats ``|η − 1| < 1e-7`` as an index-matched interface: ``t = d``, no TIR, ``R = 0``
    (at η = 1 + 5e-8 and 89.99° it misses total internal reflection)."""

    name = "control: |eta - 1| < 1e-7 treated as index-matched"
    tolerance = 1e-7
    caught_by = frozenset({"snell_near_special", "fresnel_near_special"})

    def _matched(self, eta, count: int) -> np.ndarray:
        e = np.broadcast_to(np.asarray(eta, dtype=np.float64), (count,))
        return np.abs(e - 1.0) < self.tolerance

    def refract(self, d, n, eta):
        t, tir = super().refract(d, n, eta)
        m = self._matched(eta, len(t))
        return np.where(m[:, None], np.asarray(d, dtype=np.float64), t), np.where(m, False, tir)

    def fresnel(self, cos_i, eta):
        r = super().fresnel(cos_i, eta)
        return np.where(self._matched(eta, len(r)), 0.0, r)


class PoleSnapSampler(ReferenceAdapter):
    """Snaps samples with ``sin θ < 1e-2`` to the exact pole: a point mass (and a hole
    around it) of 5e-5 of the samples, inside the polar cells of every statistical test."""

    name = "control: sampler snapping sin θ < 1e-2 to the pole"
    caught_by = frozenset({"sampling_jacobian"})

    def sample_sphere(self, u):
        v = super().sample_sphere(u)
        snap = np.hypot(v[:, 0], v[:, 1]) < 1e-2
        pole = np.stack([np.zeros(len(v)), np.zeros(len(v)), np.sign(v[:, 2])], axis=1)
        return np.where(snap[:, None], pole, v)


class DoubleAzimuth(ReferenceAdapter):
    """``φ = 4πu₂``: area-uniform in law, but a 2-to-1 warp (|J| = 2·4π)."""

    name = "control: 2-to-1 azimuth (phi = 4 pi u2)"
    caught_by = frozenset({"sampling_jacobian"})

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        return _sphere(1.0 - 2.0 * u[:, 0], 4.0 * np.pi * u[:, 1])


class FixedEpsilon(ReferenceAdapter):
    """Accepts hits only for ``t >`` :attr:`epsilon` (a world-space epsilon, 1e-4)."""

    name = "control: hits only for t > 1e-4"
    epsilon = 1e-4
    caught_by = frozenset({"intersect_scale"})

    def intersect(self, shape, origins, directions):
        o, d = self._in(origins).T, self._in(directions).T
        r = self._shape(shape).roots(o, d)
        eps = self.epsilon
        return self._call(lambda: self._first_positive(np.where(r > eps, r, -np.inf)))


class FixedEpsilonNano(FixedEpsilon):
    """The same with ``t > 1e-9``: no less wrong, only at smaller scales."""

    name = "control: hits only for t > 1e-9"
    epsilon = 1e-9


class BatchScaledNormalize(ReferenceAdapter):
    """Divides by the *batch's* largest component before normalising: right on every
    uniform batch, but rows 1e200 times smaller than the largest underflow to 0/0."""

    name = "control: normalize scaled by the batch maximum"
    caught_by = frozenset({"batch_normalize"})

    def normalize(self, v):
        v = np.asarray(v, dtype=np.float64)
        w = v / np.max(np.abs(v))
        return w / np.linalg.norm(w, axis=1, keepdims=True)


class SignedMaxNormalize(ReferenceAdapter):
    """Rescales a row whose length overflows by its largest *signed* component instead of
    its largest magnitude: right for every row with a positive component, reversed for an
    all-negative row near the largest finite float."""

    name = "control: overflowing rows rescaled by the largest signed component"
    caught_by = frozenset({"stability_vectors"})

    def normalize(self, v):
        v = np.asarray(v, dtype=np.float64)
        with np.errstate(over="ignore", invalid="ignore"):
            out = np.asarray(super().normalize(v), dtype=np.float64)
            over = ~np.isfinite(np.linalg.norm(v, axis=1))
            w = v[over] / np.max(v[over], axis=1, keepdims=True)
            out[over] = w / np.linalg.norm(w, axis=1, keepdims=True)
        return out


class SignedMaxTinyNormalize(ReferenceAdapter):
    """Rescales a row whose squared length underflows by its largest *signed* component
    (no rescale where that is not positive): right for every row with a positive
    component, an all-negative tiny row comes back unnormalised."""

    name = "control: underflowing rows rescaled by the largest signed component"
    caught_by = frozenset({"stability_vectors"})

    def normalize(self, v):
        v = np.asarray(v, dtype=np.float64)
        out = np.asarray(super().normalize(v), dtype=np.float64)
        with np.errstate(under="ignore"):
            tiny = np.sum(v * v, axis=1) < np.finfo(np.float64).tiny
        top = np.max(v, axis=1, keepdims=True)
        w = v / np.where(top > 0, top, 1.0)
        with np.errstate(under="ignore", invalid="ignore", divide="ignore"):
            n = np.sqrt(np.sum(w * w, axis=1, keepdims=True))
            fixed = np.where(n > 0, w / np.where(n > 0, n, 1.0), w)
        return np.where(tiny[:, None] & np.any(v != 0, axis=1, keepdims=True), fixed, out)



class SubnormalLengthNormalize(ReferenceAdapter):
    """Divides every row by its length as computed, rescaled only where the length
    overflows (the reference before the twelfth stop): right wherever that length is
    normal, but a row (1, 1, 1)·5e-324, 1e-323 long as rounded, comes back (0.5, 0.5,
    0.5), and (1, −1, 0)·5e-324 comes back (1, −1, 0)."""

    name = "control: subnormal rows divided by their rounded length"
    caught_by = frozenset({"stability_vectors"})

    def normalize(self, v):
        v = np.asarray(v, dtype=np.float64)
        out = np.asarray(super().normalize(v), dtype=np.float64)
        scale = np.max(np.abs(v), axis=1, keepdims=True)
        with np.errstate(under="ignore", invalid="ignore", divide="ignore"):
            w = v / np.where(scale > 0, scale, 1.0)
            length = scale * np.sqrt(np.sum(w * w, axis=1, keepdims=True))
            small = (length > 0) & (length < np.finfo(np.float64).smallest_normal)
            return np.where(small, v / np.where(small, length, 1.0), out)

class UnsortedQuadratic(ReferenceAdapter):
    """Right roots, returned descending where the protocol promises ascending."""

    name = "control: quadratic roots descending"
    caught_by = frozenset({"stability_quadratic"})

    def solve_quadratic(self, coeffs):
        return np.asarray(super().solve_quadratic(coeffs))[:, ::-1]


class MiscompensatedDiscriminant(ReferenceAdapter):
    """Kahan's compensated discriminant ``(b/2)² − c`` with the error terms of the two
    Dekker products subtracted where they are added, ``(p₁ − p₂) − (e₁ − e₂)``: near a
    double root the wrong correction moves both roots outside the backward bound (a
    plain uncompensated ``(b/2)² − c`` stays inside it on these cases)."""

    name = "control: discriminant compensation with the wrong sign"
    caught_by = frozenset({"stability_quadratic"})

    def solve_quadratic(self, coeffs):
        c = np.asarray(coeffs, dtype=np.float64)
        bh, cn = 0.5 * c[:, 1] / c[:, 0], c[:, 2] / c[:, 0]
        p1, e1 = self._roots._two_product(bh, bh)
        p2, e2 = self._roots._two_product(cn, np.ones_like(cn))
        return self._roots.quadratic_half_b(bh, cn, (p1 - p2) - (e1 - e2)).T


#: The controls of this section, for parametrised tests (with :data:`NEGATIVE_CONTROLS`).
class PlaneDefaultOnNormal(ReferenceAdapter):
    """Reads a plane given without ``point`` as ``n̂·p = 1`` (POV-Ray's ``plane { n, d }``
    with d taken as 1) instead of through the origin, the format's default."""

    name = "control: an omitted plane point read as offset 1"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        if shape["shape"] == "plane" and "point" not in shape:
            n = np.asarray(shape["normal"], dtype=np.float64)
            shape = {**shape, "point": (n / np.linalg.norm(n)).tolist()}
        return super().intersect(shape, origins, directions)


class FlatMissesAlongNormal(ReferenceAdapter):
    """A flat shape (plane, disc, rectangle) whose parallel-ray guard also drops rays
    exactly along ±n (``|d·n| != 1`` tested where ``d·n != 0`` is meant)."""

    name = "control: flat shapes miss rays along their normal"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] not in ("plane", "disk", "rectangle"):
            return t
        n = self._shape(shape).n.astype(np.float64)[:, 0]
        along = np.abs(self._in(directions).astype(np.float64) @ n) == 1.0
        return np.where(along, np.inf, t)


def _as_other_where_zero(impl: ReferenceAdapter, t, v, other: dict, origins, directions):
    """``t``, with the rays whose direction has ``d·v = 0`` exactly given the reference's
    answer for the shape ``other`` instead (the two exact-zero controls below)."""
    zero = impl._in(directions).astype(np.float64) @ v == 0.0
    if not zero.any():
        return t
    return np.where(zero, ReferenceAdapter.intersect(impl, other, origins, directions), t)


class CylinderPerpendicularInSlab(ReferenceAdapter):
    """A capped cylinder's slab test joined by ``or`` (``z ≥ lo or z ≤ hi``), true for any
    height: a ray exactly perpendicular to the axis (``d·â = 0``) passing above a cap hits
    the wall's extension (mutant 1218 of the census)."""

    name = "control: axis-perpendicular rays inside every cylinder's slab"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] != "cylinder" or not shape.get("capped", True):
            return t
        b, e = (np.asarray(shape[k], dtype=np.float64) for k in ("base", "top"))
        tall = {**shape, "base": (b - 1e3 * (e - b)).tolist(), "top": (e + 1e3 * (e - b)).tolist()}
        return _as_other_where_zero(self, t, e - b, tall, origins, directions)


class HalfCylinderCutIgnoredWhenParallel(ReferenceAdapter):
    """A half-cylinder whose half-space test is skipped for a ray exactly parallel to the
    flat face (``d·f̂ = 0``, read as "inside for every t"): such a ray in the removed half
    hits the whole capped cylinder (mutants 1392, 1398 of the census)."""

    name = "control: half-cylinder cut ignored for rays parallel to it"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] != "half_cylinder":
            return t
        whole = {"shape": "cylinder", "base": shape["base"], "top": shape["top"],
                 "radius": shape["radius"]}
        return _as_other_where_zero(self, t, np.asarray(shape["flat_normal"], dtype=np.float64),
                                    whole, origins, directions)


class ConeGeneratorRaysMissed(ReferenceAdapter):
    """A capped cone without its one-root branch: a ray exactly parallel to a generator
    (``A = |d⊥|² − k²(d·û)² = 0``) is reported a miss (mutant 1121 of the census misses
    the rays of this branch that leave the nappe)."""

    name = "control: cone misses rays parallel to a generator"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] != "cone" or not shape.get("capped", True):
            return t
        cone = self._shape(shape)
        d = self._in(directions).astype(np.float64)
        u, k = cone.u.astype(np.float64)[:, 0], float(cone.k)
        dz = np.abs(d @ u)
        s_d = np.linalg.norm(np.cross(d, u), axis=1)
        return np.where((s_d - k * dz) * (s_d + k * dz) == 0.0, np.inf, t)


class OpenTubeAxialRoot(ReferenceAdapter):
    """An open cylinder that, for a ray exactly parallel to its axis (``|d × â| = 0``),
    reports a wall root at the point of the line nearest its midpoint (the quadratic's
    placeholder root 0 taken where ``A = 0``: mutant 128 of the census): a hit at
    ``t = (m − o)·d`` when that is positive, inside the tube or outside it."""

    name = "control: open tube hit by rays along its axis"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] != "cylinder" or shape.get("capped", True):
            return t
        b, e = (np.asarray(shape[k], dtype=np.float64) for k in ("base", "top"))
        a = (e - b) / np.linalg.norm(e - b)
        d = self._in(directions).astype(np.float64)
        o = self._in(origins).astype(np.float64)
        t_c = ((0.5 * (b + e) - o) * d).sum(axis=1)
        axial = np.all(np.cross(d, a) == 0.0, axis=1) & (t_c > 0.0)
        return np.where(axial, np.minimum(t, t_c).astype(t.dtype), t)


class NanSpreadingQuadratic(ReferenceAdapter):
    """pbrt-v4's quadratic (``q = −(b + sign(b)√Δ)/2``, ``t0 = q/a``, ``t1 = c/q``) ordered
    with ``np.minimum``/``np.maximum`` instead of pbrt's ``if (t0 > t1) swap``: at
    ``b = c = 0`` (the double root 0) ``t1 = 0/0`` is NaN and both slots become NaN, a
    real root dropped (the correct pbrt-style peer once did this)."""

    name = "control: quadratic NaN spread by min/max at the double root 0"
    caught_by = frozenset({"stability_quadratic"})

    def solve_quadratic(self, coeffs):
        a, b, c = np.asarray(coeffs, dtype=np.float64).T
        bh, cn = 0.5 * b / a, c / a
        p1, e1 = self._roots._two_product(bh, bh)
        p2, e2 = self._roots._two_product(cn, np.ones_like(cn))
        disc = (p1 - p2) + (e1 - e2)
        ok = disc >= 0
        q = -(bh + np.copysign(np.sqrt(np.where(ok, disc, 0.0)), bh))
        with np.errstate(divide="ignore", invalid="ignore"):
            t0, t1 = q, cn / q
        out = np.stack([np.minimum(t0, t1), np.maximum(t0, t1)], axis=1)
        return np.where(ok[:, None], out, np.nan)

RANGE_NEGATIVE_CONTROLS = (EtaNearOneMatched, PoleSnapSampler, DoubleAzimuth, FixedEpsilon,
                           FixedEpsilonNano, BatchScaledNormalize, UnsortedQuadratic,
                           PlaneDefaultOnNormal, FlatMissesAlongNormal,
                           MiscompensatedDiscriminant, CylinderPerpendicularInSlab,
                           HalfCylinderCutIgnoredWhenParallel, ConeGeneratorRaysMissed,
                           NanSpreadingQuadratic, OpenTubeAxialRoot)
#: The normalize-overflow control (the ``stability_vectors`` case it fails).
VECTOR_NEGATIVE_CONTROLS = (SignedMaxNormalize, SignedMaxTinyNormalize,
                            SubnormalLengthNormalize)


# Shadow-query controls (``occluded``, the ``shadow_segments`` check): the reference's own
# query with one wrong shortcut layered on top.


class PlaneCullAbsolute(ReferenceAdapter):
    """A plane's half-space cull that counts every point within ``threshold`` scene units
    of the plane as on the light's side (a fixed distance where the sign is meant): the
    segments from just behind the plane to a light in front of it come out clear."""

    name = "control: plane cull within a fixed distance"
    caught_by = frozenset({"shadow_segments"})
    threshold = 1.0

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        centre, radius = np.asarray(light[0], dtype=np.float64), float(light[1])
        for shape in shapes:
            if shape["shape"] != "plane":
                continue
            n = np.asarray(shape["normal"], dtype=np.float64)
            n = n / np.linalg.norm(n)
            off = float(n @ np.asarray(shape["point"], dtype=np.float64))
            s_l, s_p = float(n @ centre) - off, np.asarray(points) @ n - off
            near = np.abs(s_p) <= self.threshold
            out = out & ~(near & (((s_l > radius) & (s_p < 0)) | ((s_l < -radius) & (s_p > 0))))
        return out


class TorusEndsOutsideClear(ReferenceAdapter):
    """A torus certificate "both ends outside the tube, so the segment misses it" (true
    of a convex solid, false of a torus): segments through the tube come out clear."""

    name = "control: torus clear when both ends are outside"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        for shape in shapes:
            if shape["shape"] != "torus":
                continue
            c = np.asarray(shape["center"], dtype=np.float64)
            a = np.asarray(shape["axis"], dtype=np.float64)
            a = a / np.linalg.norm(a)

            def core(x, c=c, a=a, shape=shape):
                q = np.asarray(x) - c
                z = q @ a
                rho = np.linalg.norm(q - z[:, None] * a, axis=1)
                return np.hypot(rho - shape["major_radius"], z)

            r = shape["minor_radius"]
            out = out & ~((core(points) > r) & (core(ends) > r))
        return out


def _torus_local(shape: dict, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ρ, z) of points ``x`` (N, 3) about a torus dict's centre and unit axis."""
    a = np.asarray(shape["axis"], dtype=np.float64)
    a = a / np.linalg.norm(a)
    q = np.asarray(x, dtype=np.float64) - np.asarray(shape["center"], dtype=np.float64)
    z = q @ a
    return np.linalg.norm(q - z[:, None] * a, axis=1), z


def _tori(shapes: list[dict], points, ends):
    """Each torus among ``shapes`` with the segments' ends as float64 arrays and the ends'
    heights ``z0``, ``z1`` above its mid-plane: the shared opening of the torus controls."""
    p, e = np.asarray(points, np.float64), np.asarray(ends, np.float64)
    for shape in shapes:
        if shape["shape"] == "torus":
            yield shape, p, e, _torus_local(shape, p)[1], _torus_local(shape, e)[1]


def _torus_pieces(shape: dict, p: np.ndarray, e: np.ndarray, z0, z1):
    """The stretch ``[lo, hi]`` (in units of the segment) of segments ``p → e`` in the
    slab ``|z| ≤ r`` of a torus, and (ρ, z) at 65 points of each of its four pieces."""
    r = shape["minor_radius"]
    with np.errstate(divide="ignore", invalid="ignore"):
        ta, tb = (-r - z0) / (z1 - z0), (r - z0) / (z1 - z0)
    flat = z1 == z0
    lo = np.where(flat, 0.0, np.clip(np.minimum(ta, tb), 0.0, 1.0))
    hi = np.where(flat, np.where(np.abs(z0) < r, 1.0, 0.0),
                  np.clip(np.maximum(ta, tb), 0.0, 1.0))
    pieces = []
    for k in range(4):
        ts = lo + (hi - lo) * np.linspace(k / 4, (k + 1) / 4, 65)[:, None]
        rho, z = _torus_local(shape, (p + ts[..., None] * (e - p)).reshape(-1, 3))
        pieces.append((rho.reshape(ts.shape), z.reshape(ts.shape)))
    return lo, hi, pieces


class _TorusPiecesControl(ReferenceAdapter):
    """A pieces certificate (four equal parts of the segment's stretch in the slab
    ``|z| ≤ r``, each clear when its (ρ, z) box is farther than r from the core point)
    with one defect in how a piece's box is offset (:meth:`offsets`); a segment every
    piece of which is clear, where :meth:`applies`, is answered clear."""

    def offsets(self, big: float, rho: np.ndarray, z: np.ndarray):
        """(ρ offset, z offset) of each piece's box from the core circle: the defect."""
        raise NotImplementedError

    def applies(self, z0: np.ndarray, z1: np.ndarray) -> np.ndarray:
        """Segments the defective certificate is used for (all by default)."""
        return np.ones(np.shape(z0), dtype=bool)

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        for shape, p, e, z0, z1 in _tori(shapes, points, ends):
            big, r = shape["major_radius"], shape["minor_radius"]
            lo, hi, pieces = _torus_pieces(shape, p, e, z0, z1)
            clear = np.ones(len(p), dtype=bool)
            for rho, z in pieces:
                clear &= np.hypot(*self.offsets(big, rho, z)) > r
            out = out & ~(clear & (hi > lo) & self.applies(z0, z1))
        return out


def _rho_offset(big: float, rho: np.ndarray) -> np.ndarray:
    """How far the ρ range of ``rho`` (per column) lies from the core radius ``big``."""
    return np.maximum(0.0, np.maximum(big - rho.max(axis=0), rho.min(axis=0) - big))


class TorusPiecesHighest(_TorusPiecesControl):
    """A pieces certificate that takes a piece's height offset at its *highest* point
    instead of its lowest: steep segments ending just inside the tube's top come out
    clear (used where both ends are above the mid-plane)."""

    name = "control: torus pieces offset at the piece's highest point"
    caught_by = frozenset({"shadow_segments"})

    def offsets(self, big, rho, z):
        return _rho_offset(big, rho), np.maximum(0.0, z.max(axis=0))  # the defect

    def applies(self, z0, z1):
        return (z0 > 0) & (z1 > 0)


class TorusPiecesNearEndHeight(ReferenceAdapter):
    """The reference's torus with one defect in its pieces certificate: a piece's
    near-end height taken as ``z0 + a/dz`` instead of ``z0 + a·dz`` (the tracer's own
    ``Torus._pieces_clear``, that one product made a quotient): some long chords that
    cross the tube come out clear, a light leak."""

    name = "control: torus pieces near-end height z0 + a/dz"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        # the adapter's tracer torus (the query's tori use it), z0 + a·dz written z0 + a/dz
        with _shape_attribute(self, "torus", "_pieces_clear", lambda f: _source_patched(
                f, "za, zb = z0 + a * dz,", "za, zb = z0 + a / dz,",
                "TorusPiecesNearEndHeight")):
            return super().occluded(shapes, points, ends, light)


class ConeBoundTooLow(ReferenceAdapter):
    """A capped cone's bounding sphere centred (h² − r²)/(3h) above the base instead of
    (h² − r²)/(2h), radius √(c² + r²): it holds the base circle but not the apex, so the
    shadow query's cull drops segments from points near the tip."""

    name = "control: cone bounding sphere that misses the apex"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        def make(right):  # right: the adapter's tracer cone's bounding_sphere
            def low(shape):
                h, r = shape.height, shape.radius
                c = (h * h - r * r) / (3.0 * h)  # the defect: 3h for 2h
                sphere = right(shape)
                return type(sphere)(shape.base + (c / h) * (shape.apex - shape.base),
                                    float(np.hypot(c, r)))
            return low

        with _shape_attribute(self, "cone", "bounding_sphere", make):
            return super().occluded(shapes, points, ends, light)


class HalfCylinderCapsBeyond(ReferenceAdapter):
    """A half-cylinder whose inside test takes the half-height as ``(1 + stretch)·H/2``
    (1 % too long by default): points just beyond a cap count as inside, so the shadow
    query marks their segments as crossing the solid once (blocked) without the roots.
    Aimed at the ninth stop's live ``contains`` mutants (docs/function-checks.md §4)."""

    name = "control: half-cylinder inside test past its caps"
    caught_by = frozenset({"shadow_segments"})
    stretch = 1e-2

    def occluded(self, shapes, points, ends, light):
        k = 1.0 + self.stretch

        def long(shape, p):
            z, x, y = shape._coords(p)
            return ((np.hypot(x, y) < shape.radius) & (np.abs(z) < 0.5 * k * shape.height)
                    & (y < 0.0))

        with _shape_attribute(self, "half_cylinder", "contains", lambda _: long):
            return super().occluded(shapes, points, ends, light)


class TorusFrameSignFromY(ReferenceAdapter):
    """A torus whose in-plane frame (Duff et al.'s branchless basis) takes its sign from
    the axis's y instead of its z: right for every axis but where 1 + sign·n_z = 0,
    e.g. exactly −z, where the frame is 0/0 and every segment the roots decide (all but
    those crossing the mid-plane inside the tube) comes out clear."""

    name = "control: torus frame sign from the axis's y"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        for shape, _, _, z0, z1 in _tori(shapes, points, ends):
            a = np.asarray(shape.get("axis", [0.0, 0.0, 1.0]), dtype=np.float64)
            a = a / np.linalg.norm(a)
            if np.copysign(1.0, a[1]) + a[2] != 0.0:
                continue
            out = out & (np.sign(z0) != np.sign(z1))
        return out


class TorusMidPlaneBlocks(ReferenceAdapter):
    """A torus certificate "crosses the mid-plane inside the tube, so blocked" that forgets
    to ask whether the segment's end is outside the tube: a segment wholly inside the
    solid (no crossing) comes out blocked."""

    name = "control: torus blocked by a mid-plane crossing inside the tube"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        for shape, p, e, z0, z1 in _tori(shapes, points, ends):
            with np.errstate(divide="ignore", invalid="ignore"):
                t = z0 / (z0 - z1)
            x = p + np.where((t > 0) & (t < 1), t, 0.0)[:, None] * (e - p)
            rho, z = _torus_local(shape, x)
            inside = (t > 0) & (t < 1) & (np.hypot(rho - shape["major_radius"], z)
                                          < shape["minor_radius"])
            out = out | inside
        return out


class RectangleBoundFromOneDiagonal(ReferenceAdapter):
    """A rectangle's bounding sphere of radius ½|e1 − e2| (one diagonal, right for a true
    rectangle and an obtuse parallelogram): segments by an acute parallelogram's far
    corners miss the sphere and come out clear."""

    name = "control: rectangle bound from one diagonal"
    caught_by = frozenset({"shadow_segments"})

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        p, e = np.asarray(points, dtype=np.float64), np.asarray(ends, dtype=np.float64)
        for shape in shapes:
            if shape["shape"] != "rectangle":
                continue
            c0, e1, e2 = (np.asarray(shape[k], dtype=np.float64)
                          for k in ("corner", "edge1", "edge2"))
            c, r = c0 + 0.5 * (e1 + e2), 0.5 * np.linalg.norm(e1 - e2)
            d = e - p
            t = np.clip(np.sum((c - p) * d, axis=1) / np.sum(d * d, axis=1), 0.0, 1.0)
            miss = np.linalg.norm(p + t[:, None] * d - c, axis=1) > r
            out = out & ~miss
        return out


class TorusSlabBelowTheTop(ReferenceAdapter):
    """The torus's "never enters the slab" certificate with the slab ``|z| ≤ r(1 − δ)``,
    narrower than the tube (``r − margin`` for ``r + margin``; the census's mutant 1769):
    a segment wholly beyond that height on one side comes out clear, though it may clip
    the tube's top."""

    name = "control: torus slab certificate narrower than the tube"
    caught_by = frozenset({"shadow_segments"})
    delta = 1e-6

    def occluded(self, shapes, points, ends, light):
        out = super().occluded(shapes, points, ends, light)
        for shape in shapes:
            if shape["shape"] != "torus":
                continue
            h = shape["minor_radius"] * (1.0 - self.delta)
            (_, zp), (_, zq) = _torus_local(shape, points), _torus_local(shape, ends)
            out = out & ~(((zp > h) & (zq > h)) | ((zp < -h) & (zq < -h)))
        return out


#: The shadow-query controls, for parametrised tests.
SHADOW_NEGATIVE_CONTROLS = (PlaneCullAbsolute, TorusEndsOutsideClear, TorusPiecesHighest,
                            TorusFrameSignFromY, TorusMidPlaneBlocks,
                            RectangleBoundFromOneDiagonal, TorusPiecesNearEndHeight,
                            ConeBoundTooLow, HalfCylinderCapsBeyond, TorusSlabBelowTheTop)


class FibonacciWrongRatio(ReferenceAdapter):
    """A "Fibonacci" light lattice stepping y by ``frac(1/ratio)`` with ratio (2 + √5)/2
    instead of the golden ratio (1 + √5)/2: still a well-spread lattice."""

    name = "control: Fibonacci lattice with the wrong ratio"
    caught_by = frozenset({"light_points_fibonacci"})
    ratio = (2.0 + 5.0 ** 0.5) / 2.0

    def light_points(self, n, strategy, seed):
        if strategy != "fibonacci":
            return super().light_points(n, strategy, seed)
        i = np.arange(n)
        pts = np.stack(((i + 0.5) / n, np.mod(i / self.ratio, 1.0)), axis=1)
        return np.mod(pts + np.random.default_rng(seed).random(2), 1.0)


class FibonacciDiagonalShift(ReferenceAdapter):
    """A Fibonacci lattice shifted by (c, c + w·u) (mod 1) for uniform c, u: ``w = 0`` is
    one draw for both axes (mutant 737: ``rng.random(1)``), a shift along the diagonal;
    every seed's set is still the lattice under a toroidal shift, but the shift is not
    uniform on the square."""

    name = "control: Fibonacci lattice shifted along the diagonal"
    caught_by = frozenset({"light_points_fibonacci"})
    w = 0.0

    def light_points(self, n, strategy, seed):
        if strategy != "fibonacci":
            return super().light_points(n, strategy, seed)
        i = np.arange(n)
        pts = np.stack(((i + 0.5) / n, np.mod(i / ((1.0 + 5.0 ** 0.5) / 2.0), 1.0)), axis=1)
        c, u = np.random.default_rng(seed).random(2)
        return np.mod(pts + np.array([c, c + self.w * u]), 1.0)


class StratifiedSharedJitter(ReferenceAdapter):
    """Stratified light points with one jitter for both axes of a cell (x and y offsets
    equal): one point per cell still, but the points of each cell lie on its diagonal."""

    name = "control: stratified light points with a shared jitter"
    caught_by = frozenset({"light_points_stratified"})

    def light_points(self, n, strategy, seed):
        if strategy != "stratified":
            return super().light_points(n, strategy, seed)
        a = int(np.floor(np.sqrt(n)))
        while n % a:
            a -= 1
        b = n // a
        i, j = np.divmod(np.arange(n), b)
        jitter = np.random.default_rng(seed).random(n)
        return np.stack(((i + jitter) / a, (j + jitter) / b), axis=1)


#: The light-point controls, for parametrised tests.
LIGHT_POINT_NEGATIVE_CONTROLS = (FibonacciWrongRatio, StratifiedSharedJitter,
                                 FibonacciDiagonalShift)


# Render-level negative controls: the reference renderer, wrapped so that one piece of
# physics is wrong. Each edits the scene file it receives into a temporary file (or the
# image it returns) and lists in ``caught_by`` the render checks that must fail.

class _WrappedRender(ReferenceAdapter):
    """The reference adapter whose ``render`` goes through :meth:`wrap`."""

    def __init__(self) -> None:
        super().__init__()
        inner = getattr(self, "render", None)  # set by ReferenceAdapter when available
        if inner is not None:
            self.render = lambda scene_path, width, height: self.wrap(
                inner, scene_path, width, height)

    @staticmethod
    def edited(inner, scene_path, width, height, edit):
        """Render ``edit(scene dict)`` written to a temporary file."""
        import tempfile
        from pathlib import Path

        from . import scenes

        with tempfile.TemporaryDirectory(prefix="optics_checks_control_") as tmp:
            path = scenes.write_scene(Path(tmp) / Path(scene_path).name,
                                      edit(scenes.read_scene(scene_path)))
            return inner(str(path), width, height)

    def wrap(self, inner, scene_path, width, height):  # pragma: no cover - overridden
        return inner(scene_path, width, height)


class OneBounceTooFew(_WrappedRender):
    """Renders with ``max_depth`` one less than the scene asks for."""

    name = "control: one bounce too few"
    caught_by = frozenset({"render_tir_prism", "mirrors_image_count", "render_recursion_depth",
                           "render_reflection_direction",
                           # shading checks (docs/render-checks.md): one level is all they use
                           "render_mirror_weight", "render_transmission_filter",
                           # the eye in water: three refractions are all it has
                           "render_camera_in_glass",
                           # the overlapping slabs: four refractions are all it has
                           "render_media_overlap",
                           # the one-pixel mirror and the glass half: one level short
                           "render_generations",
                           # the eye in a plane's half-space: three refractions, as in glass
                           "render_plane_medium",
                           # the branching tree: its level 15 lost
                           "render_branching_tree",
                           # the eye in a block: total reflection and two refractions
                           "render_tir_medium",
                           # nine nested slabs: 18 refractions are all it has
                           "render_nested_nine",
                           # one pixel's tree: its level 15 lost
                           "render_pixel_tree", "render_oracle",
                           # the eye in water through a torus's or a cylinder's glass
                           "render_torus_inside", "render_parallel_faces"})

    def wrap(self, inner, scene_path, width, height):
        from .scenes import with_max_depth_change

        return self.edited(inner, scene_path, width, height,
                           lambda sc: with_max_depth_change(sc, -1))


class MirroredCamera(_WrappedRender):
    """Returns the image flipped left-right (a camera with the wrong handedness)."""

    name = "control: mirrored camera"
    caught_by = frozenset({"render_shadow_filter_product", "render_spot_cone",
                           "render_spot_chapter_profile", "render_penumbra", "render_tir_prism",
                           "render_pixel_sampling", "render_refraction_index",
                           "render_reflection_direction", "render_recursion_depth",
                           "render_highlight_position", "render_tir_edge",
                           # shading checks with an off-centre prediction
                           "render_highlight_lobe", "render_area_light",
                           "render_grid_light",  # its filter covers x > 0.6 only
                           "render_grid_tangent",  # its lights sit at x = 3 and x = −2
                           "render_light_defaults",  # its shadow lines are off-centre
                           "render_grid_remainder",  # its filter covers x > 1.14 only
                           "render_background_row", "render_oracle"})  # its floor edge is x = 0.3

    def wrap(self, inner, scene_path, width, height):
        return np.asarray(inner(scene_path, width, height))[:, ::-1]


class InverseLinearFalloff(_WrappedRender):
    """Replaces quadratic attenuation by linear attenuation equal at the look-at distance."""

    name = "control: inverse-linear falloff"
    caught_by = frozenset({"render_inverse_square_cosine", "render_attenuation_fit",
                           "render_area_light",  # its sphere light is attenuated [0.5, 0, 0.5]
                           "render_attenuation_mixed",
                           "render_cylinder_caps",  # the falloff floor made of caps
                           # its edit makes the forbidden quadratic 1e12·(1 + 2⁻⁵²) linear
                           # and capped at 1e12: the forbidden scene rendered
                           "render_refuses_forbidden_scenes",
                           "render_oracle"})

    def wrap(self, inner, scene_path, width, height):
        from .scenes import with_inverse_linear

        return self.edited(inner, scene_path, width, height, with_inverse_linear)


class LinearDroppedWithQuadratic(_WrappedRender):
    """Drops the linear attenuation constant of a light that also has a quadratic one
    (each term alone is right: only their sum is wrong)."""

    name = "control: linear attenuation dropped beside quadratic"
    caught_by = frozenset({"render_attenuation_mixed", "render_oracle"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            for light in sc.get("lights", []):
                att = light.get("attenuation")
                if att and att[1] and att[2]:
                    light["attenuation"] = [att[0], 0.0, att[2]]
            return sc

        return self.edited(inner, scene_path, width, height, edit)


def _tori_of(sc: dict) -> list[dict]:
    """The scene's torus objects."""
    return [o for o in sc.get("objects", []) if o.get("shape") == "torus"]


class TorusOpenSurface(_WrappedRender):
    """Renders every torus as a surface that is no medium: its material's index set to 1
    (as a renderer that takes a torus for an open shape, which bends no ray and holds
    nothing)."""

    name = "control: torus an open surface"
    caught_by = frozenset({"render_torus_inside"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            for obj in _tori_of(sc):
                mat = f"{obj['material']}__open"
                sc["materials"][mat] = {**sc["materials"][obj["material"]], "ior": 1.0}
                obj["material"] = mat
            return sc

        return self.edited(inner, scene_path, width, height, edit)


class TorusHoleHoldsEye(_WrappedRender):
    """An eye on a torus's axis taken as inside its glass: a clear ball of the torus's
    material, radius (R − r)/2, put round such an eye (as a renderer whose torus contains
    the points of its axis). Only a transparent torus (``kt > 0``) gets the ball: the
    eye's medium matters only there, and a ball of an opaque torus's material would hide
    the whole scene instead (``render_torus_outline``'s emitter seen from its axis)."""

    name = "control: torus hole holds the eye"
    caught_by = frozenset({"render_torus_inside"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            eye = np.asarray(sc["camera"]["position"], dtype=np.float64)
            for obj in _tori_of(sc):
                if not sc.get("materials", {}).get(obj["material"], {}).get("kt", 0.0) > 0:
                    continue  # opaque: no medium for the eye to be in
                a = np.asarray(obj.get("axis", [0.0, 0.0, 1.0]), dtype=np.float64)
                q = eye - np.asarray(obj["center"], dtype=np.float64)
                off = q - (q @ a) / (a @ a) * a
                if np.linalg.norm(off) <= 1e-9 * obj["major_radius"]:
                    sc["objects"].append({"shape": "sphere", "center": eye.tolist(),
                                          "radius": (obj["major_radius"]
                                                     - obj["minor_radius"]) / 2,
                                          "material": obj["material"]})
            return sc

        return self.edited(inner, scene_path, width, height, edit)


class CapsFacingIn(ReferenceAdapter):
    """Renders with the cap normals of cylinders and half-cylinders pointing into the
    solid (the shapes' ``normal`` patched for the call): a ray entering through a cap is
    taken as leaving it."""

    name = "control: cylinder caps facing in"
    # render_plane_medium since the sixteenth stop: its cylinder water is left through the
    # top cap, which the control takes for an entry
    caught_by = frozenset({"render_parallel_faces", "render_plane_medium"})

    def render(self, scene_path, width, height):
        classes = [self._shapes.SHAPES[k] for k in ("cylinder", "half_cylinder")]
        saved = [c.__dict__["normal"] for c in classes]

        def inward(real):
            def normal(shape, p):
                n = real(shape, p)
                cap = np.abs(np.sum(n * shape.axis, axis=0)) == 1.0  # ±axis: a cap
                return np.where(cap, -n, n)
            return normal

        try:
            for c, real in zip(classes, saved, strict=True):
                c.normal = inward(real)
            return super().render(scene_path, width, height)
        finally:
            for c, real in zip(classes, saved, strict=True):
                c.normal = real


class FlatFaceShadedAsWall(ReferenceAdapter):
    """Renders with a half-cylinder's flat face shaded with the curved wall's normal at its
    rim, ``ê`` (in the face's plane; the shape's ``normal`` patched for the call): mutant
    1455's class, the flat face's normal taken from the wall's formula."""

    name = "control: half-cylinder flat face shaded as the wall"
    # the eye in a half-cylinder of water: the flat face it leaves through refracts with ê
    caught_by = frozenset({"render_cylinder_caps", "render_plane_medium"})

    def render(self, scene_path, width, height):
        cls = self._shapes.SHAPES["half_cylinder"]
        real = cls.__dict__["normal"]

        def normal(shape, p):
            n = real(shape, p)
            flat = np.all(n == shape.flat_normal, axis=0)
            return np.where(flat, shape.e, n)

        try:
            cls.normal = normal
            return super().render(scene_path, width, height)
        finally:
            cls.normal = real


class FlatCulledAcrossItsPlane(ReferenceAdapter):
    """Renders with the flat shapes' certificate (``Shape.separated`` of discs and
    rectangles, patched for the call) also culling every hit whose light sphere lies
    across the plane through it (``plane_side`` 0): the class of function-level mutants
    1991, 1996, 1997, 2003, 2008 and 2009, which take an undecided side for a decided one,
    so a flat between the hit and part of the light casts no shadow."""

    name = "control: flat shapes culled when the light lies across their plane"
    caught_by = frozenset({"render_area_light"})

    def render(self, scene_path, width, height):
        plane_side = self._shapes.base.plane_side

        def across(real):
            def separated(shape, o, p, centre, radius):
                return real(shape, o, p, centre, radius) | (
                    plane_side(shape.n, p, centre, radius) == 0)
            return separated

        with _shape_attribute(self, "disk", "separated", across), \
                _shape_attribute(self, "rectangle", "separated", across):
            return super().render(scene_path, width, height)


class GridTwoPointAxisFirstOnly(ReferenceAdapter):
    """Renders with POV-Ray's grid weights of a two-point axis (1, 0) instead of (½, ½)
    (``povray_grid_weights`` patched in the area lights' module for the call): function-
    level mutant 761, whose one-point shortcut is taken at n = 2; a 2-point grid tube then
    shades as its start alone."""

    name = "control: a two-point grid axis weighted by its first point only"
    caught_by = frozenset({"render_area_light"})

    def render(self, scene_path, width, height):
        import importlib

        area = importlib.import_module(self._sampling.__name__.rsplit(".", 1)[0]
                                       + ".lights.area")
        real = area.povray_grid_weights
        try:
            area.povray_grid_weights = lambda n: (np.array([1.0, 0.0]) if n == 2
                                                  else real(n))
            return super().render(scene_path, width, height)
        finally:
            area.povray_grid_weights = real


class TorusSupportedEverywhere(ReferenceAdapter):
    """Renders with the torus's tangent-plane shortcut (``supports``: a shadow ray leaving
    outward never meets the shape again) claimed on the whole tube, the inner half
    included (patched for the call): the hole's wall sees lights through the tube."""

    name = "control: torus supported everywhere"
    caught_by = frozenset({"render_torus_shadow"})

    def render(self, scene_path, width, height):
        cls = self._shapes.SHAPES["torus"]
        saved = cls.__dict__["supports"]
        try:
            cls.supports = lambda shape, p: np.ones(p.shape[1], dtype=bool)
            return super().render(scene_path, width, height)
        finally:
            cls.supports = saved


class SphereInsideMirrored(ReferenceAdapter):
    """Renders with the sphere's inside test centred at ``(1 − k)·c`` instead of ``c``
    (``contains`` patched for the call); ``k = 2`` is function-level mutant 1632,
    ``|p + c| < r``: an eye at the mirror image of a ball's centre starts in its glass."""

    name = "control: sphere inside test about −c"
    caught_by = frozenset({"render_camera_in_glass"})
    k = 2.0

    def render(self, scene_path, width, height):
        k = self.k

        def contains(shape, p):
            return np.sqrt(np.sum((p - (1.0 - k) * shape.centre) ** 2, axis=0)) < shape.radius

        with _shape_attribute(self, "sphere", "contains", lambda _: contains):
            return super().render(scene_path, width, height)


class DiskTakenForASolid(ReferenceAdapter):
    """Renders with the disc flagged a closed solid (``Disk.closed`` True, patched for the
    call: function-level mutant 1355). The media rules then ask a clear disc whether it
    holds the eye, and a disc has no inside test: the render fails by an error."""

    name = "control: a disc taken for a closed solid"
    caught_by = frozenset({"render_camera_in_glass"})

    def render(self, scene_path, width, height):
        with _shape_attribute(self, "disk", "closed", lambda _: True):
            return super().render(scene_path, width, height)


#: The torus-medium controls (``render_torus_inside``), tested in their own module.
TORUS_INSIDE_NEGATIVE_CONTROLS = (TorusOpenSurface, TorusHoleHoldsEye)
#: The torus self-shadow control (``render_torus_shadow``).
TORUS_SHADOW_NEGATIVE_CONTROLS = (TorusSupportedEverywhere,)
#: The flat-face orientation control (``render_parallel_faces``).
FACE_NEGATIVE_CONTROLS = (CapsFacingIn,)
#: A half-cylinder's flat face with the wall's normal (render_cylinder_caps' third floor).
FLAT_FACE_NEGATIVE_CONTROLS = (FlatFaceShadedAsWall,)
#: The flat certificate culling across its plane (render_area_light's flat occluders).
FLAT_SEPARATION_NEGATIVE_CONTROLS = (FlatCulledAcrossItsPlane,)
#: A two-point grid axis weighted (1, 0) (render_area_light's 2-point grid tube).
GRID_TWO_NEGATIVE_CONTROLS = (GridTwoPointAxisFirstOnly,)
#: The sphere's inside test about −c (render_camera_in_glass's offset eye).
SPHERE_INSIDE_NEGATIVE_CONTROLS = (SphereInsideMirrored,)
#: A disc taken for a closed solid (render_camera_in_glass's clear disc).
DISK_SOLID_NEGATIVE_CONTROLS = (DiskTakenForASolid,)


#: The wrong renderers, for parametrised tests of the ``render`` group.
RENDER_NEGATIVE_CONTROLS = (OneBounceTooFew, MirroredCamera, InverseLinearFalloff)
#: Render controls of the function-level issue's checks (tested in their own module).
ATTENUATION_NEGATIVE_CONTROLS = (LinearDroppedWithQuadratic,)


# --- Caustic negative controls (docs/caustics.md §8) ------------------------------------------
# Each edits the caustic scenes it is given (or, for the gather area, replaces the tracer's
# estimate in optics_checks.adapters.reference_perturbed) and must fail exactly the
# caustic checks in ``caught_by``.

class CausticWrongIor(_WrappedRender):
    """Refracts with n = 1.45 where the scene says 1.5 (the index of every refracting
    material of a scene with a ``photons`` table × 1.45/1.5): the focus moves to 1.611.

    Only the caustic is edited: a scene without photons (the media, prism and oracle
    scenes of the ``render`` group) renders as written, and so does an index-matched
    (n = 1) clear material, which refracts nothing and so has no index to get wrong
    (render_mirror_weight's photon ball, whose straight-through caustic is its point).
    """

    name = "control: wrong ior in the caustic"
    caught_by = frozenset({"render_caustic_ball_focus", "render_caustic_encircled_flux"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            if "photons" not in sc:
                return sc
            mats = {k: ({**m, "ior": m["ior"] * 1.45 / 1.5}
                        if m.get("kt", 0) and m.get("ior", 1.0) != 1.0 else m)
                    for k, m in sc.get("materials", {}).items()}
            return {**sc, "materials": mats}

        return self.edited(inner, scene_path, width, height, edit)


class CausticMissingFresnel(_WrappedRender):
    """Transmits photons without the Fresnel factor: glass passes kt·color and reflects
    nothing (the scene's ``fresnel`` off and the glass's kr set to 0)."""

    name = "control: Fresnel factor missing in the caustic"
    caught_by = frozenset({"render_caustic_encircled_flux"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            if "photons" not in sc:
                return sc
            mats = {k: ({**m, "kr": 0.0} if m.get("kt", 0) else m)
                    for k, m in sc.get("materials", {}).items()}
            return {**sc, "materials": mats, "photons": {**sc["photons"], "fresnel": False}}

        return self.edited(inner, scene_path, width, height, edit)


class CausticCupWider(_WrappedRender):
    """Renders every cylinder 5 % wider than the scene says: the cup's cusp moves out by
    0.025 R, 1.4 px of the nephroid view."""

    name = "control: cylinder radius 5 % off"
    caught_by = frozenset({"render_caustic_nephroid"})

    def wrap(self, inner, scene_path, width, height):
        def edit(sc):
            objs = [({**o, "radius": o["radius"] * 1.05} if o.get("shape") == "cylinder" else o)
                    for o in sc.get("objects", [])]
            return {**sc, "objects": objs}

        return self.edited(inner, scene_path, width, height, edit)


#: The wrong caustic renderers; one more, photons not divided by the gather area, patches
#: the tracer and so lives in ``adapters.reference_perturbed.GatherAreaNotDivided``.
CAUSTIC_NEGATIVE_CONTROLS = (CausticWrongIor, CausticMissingFresnel, CausticCupWider)


# --- Image-output negative controls (docs/render-checks.md, "Image output") -----------------
# Each writes the reference's linear render itself, with one rule of the documented encoding
# broken (docs/povray-semantics.md §2), and must fail exactly the check in ``caught_by``:
# only ``render_png`` or ``render_preview`` differs, which no other check calls.

class WrongEncoding(ReferenceAdapter):
    """The reference render written by a configurable encoder (the correct one by default).

    Parameters: ``curve`` (linear values → encoded, default the identity for the 16-bit
    file and sRGB for the preview), ``offset`` (added before the floor, default ½),
    ``scale`` (multiplies the top code), ``clip`` (``"channel"``, ``"hue"``: an over-range
    colour divided by its largest channel, ``"none"``: wrapped modulo the code range),
    ``order`` (channel order), ``flip_rows``, ``bits`` and ``gamma`` (the gAMA tag; None
    writes none). Which output it writes wrong is ``output`` (``"png"`` or ``"preview"``).
    """

    output = "png"
    curve = None
    offset, scale, clip, order, flip_rows, bits, gamma = 0.5, 1.0, "channel", (0, 1, 2), \
        False, None, "default"
    caught_by: frozenset[str] = frozenset()

    def _encode(self, scene_path, width, height, path, preview: bool) -> None:
        import png

        from .files import atomic_write, srgb

        img = np.asarray(self.render(scene_path, width, height), dtype=np.float64)
        wrong = (self.output == "preview") == preview
        bits = (self.bits or (8 if preview else 16)) if wrong else (8 if preview else 16)
        curve = (self.curve if wrong and self.curve is not None else
                 (srgb if preview else (lambda v: v)))
        if wrong and self.clip == "hue":
            top = np.max(img, axis=2, keepdims=True)
            img = np.where(top > 1.0, img / np.maximum(top, 1e-300), img)
        top_code = (1 << bits) - 1
        enc = curve(np.clip(img, 0.0, None if wrong and self.clip == "none" else 1.0))
        q = np.floor(enc * top_code * (self.scale if wrong else 1.0)
                     + (self.offset if wrong else 0.5))
        q = np.mod(q, top_code + 1) if wrong and self.clip == "none" else \
            np.clip(q, 0, top_code)
        if wrong:
            q = q[:, :, list(self.order)]
            q = q[::-1] if self.flip_rows else q
        gamma = (None if preview else 1.0) if not wrong or self.gamma == "default" \
            else self.gamma
        writer = png.Writer(width, height, bitdepth=bits, greyscale=False, gamma=gamma)
        data = q.astype(np.uint16 if bits > 8 else np.uint8).reshape(height, -1)
        atomic_write(path, lambda f: writer.write(f, data))

    def render_png(self, scene_path, width, height, path):
        self._encode(scene_path, width, height, path, preview=False)

    def render_preview(self, scene_path, width, height, path):
        self._encode(scene_path, width, height, path, preview=True)


def _encoding_control(name: str, doc: str, output: str = "png", **rule) -> type:
    check = "render_png_encoding" if output == "png" else "render_preview_encoding"
    return type(name, (WrongEncoding,), {"__doc__": doc, "name": f"control: {doc[:-1]}",
                                         "output": output, "caught_by": frozenset({check}),
                                         "__module__": __name__, **rule})


PngSrgbCurve = _encoding_control(
    "PngSrgbCurve", "The 16-bit file holds sRGB-encoded values, not linear ones.",
    curve=staticmethod(lambda v: np.where(v <= 0.0031308, 12.92 * v,
                                          1.055 * np.power(np.maximum(v, 0), 1 / 2.4) - 0.055)))
PngTruncated = _encoding_control(
    "PngTruncated", "The 16-bit file truncates, floor(x·65535), instead of rounding.",
    offset=0.0)
PngHueClip = _encoding_control(
    "PngHueClip", "An over-range colour is divided by its largest channel (hue kept) "
    "instead of clipped per channel.", clip="hue")
PngWrapped = _encoding_control(
    "PngWrapped", "Values above 1 are not clipped: their codes wrap modulo 65536.",
    clip="none")
PngBgr = _encoding_control(
    "PngBgr", "The 16-bit file stores the channels as BGR.", order=(2, 1, 0))
PngRowsFlipped = _encoding_control(
    "PngRowsFlipped", "The 16-bit file stores the rows bottom first.", flip_rows=True)
Png8Bit = _encoding_control(
    "Png8Bit", "The linear file is written with 8 bits per channel.", bits=8)
PngUntagged = _encoding_control(
    "PngUntagged", "The linear file carries no gAMA chunk (a viewer takes it as sRGB).",
    gamma=None)
PreviewLinear = _encoding_control(
    "PreviewLinear", "The preview holds linear values (no sRGB curve).", output="preview",
    curve=staticmethod(lambda v: v))
PreviewGamma22 = _encoding_control(
    "PreviewGamma22", "The preview uses the pure power x^(1/2.2) for the sRGB curve.",
    output="preview", curve=staticmethod(lambda v: np.power(np.maximum(v, 0), 1 / 2.2)))

#: One wrong encoder per failure class of the image-output checks.
ENCODING_NEGATIVE_CONTROLS = (PngSrgbCurve, PngTruncated, PngHueClip, PngWrapped, PngBgr,
                              PngRowsFlipped, Png8Bit, PngUntagged, PreviewLinear,
                              PreviewGamma22)


# Quartic controls: the reference's solver with one of the tolerances it had before
# 2026-12-24, the two defects the clustered rows of ``roots_quartic_corpus`` were added for.

class _QuarticTolerance(ReferenceAdapter):
    """The reference quartic with module tolerances replaced for the call (``patch``)."""

    patch: dict[str, float] = {}

    def solve_quartic(self, coeffs):
        roots = self._roots
        saved = {k: getattr(roots, k) for k in self.patch}
        try:
            for k, v in self.patch.items():
                setattr(roots, k, v)
            return super().solve_quartic(coeffs)
        finally:
            for k, v in saved.items():
                setattr(roots, k, v)


class QuarticTrustsLooseFactors(_QuarticTolerance):
    """Keeps a Ferrari factorisation up to a backward error of 1e-12 (≈ 4500u, the earlier
    tolerance) before it tries other pairings or the companion eigenvalues: at a
    near-triple cluster, or a small double root beside roots 10³–10⁵ times larger, a root
    comes back outside the cluster's 32u backward radius (spurious)."""

    name = "control: quartic trusts factorisations to 1e-12"
    caught_by = frozenset({"roots_quartic_corpus"})
    patch = {"_FACTOR_ULPS": 1e-12 / float(np.finfo(np.float64).eps)}


class QuarticDropsNearRealPairs(_QuarticTolerance):
    """Reports a quadratic factor (or eigenvalue pair) with a negative discriminant beyond
    the tangent band as complex, however small the backward error of its real part: a
    double root beside a simple one 10⁻⁸..10⁻² away is dropped."""

    name = "control: quartic drops near-real pairs"
    caught_by = frozenset({"roots_quartic_corpus"})
    patch = {"_ROOT_ULPS": 0.0}


class QuarticOneRealResolvent(_QuarticTolerance):
    """Tries no other pairing where the resolvent cubic's discriminant rounds to "one real
    root" (the reference before the eighth stop of 2026-12-24): when the largest resolvent
    root is one of a near-double pair, the pairing splits a near-double root of the
    quartic between the factors and the companion fallback moves it out of its radius."""

    name = "control: quartic tries no pairing beside a one-real-root resolvent"
    caught_by = frozenset({"roots_quartic_corpus"})

    def solve_quartic(self, coeffs):
        other = self._roots._other_resolvent_roots
        # the defect: no deflated candidates (NaN), Viète's where it applies
        self.patch = {"_other_resolvent_roots":
                      lambda r2, r1, r0, phi: other(r2, r1, r0, np.full_like(phi, np.nan))}
        return super().solve_quartic(coeffs)


class QuarticPairOverAnyRoot(_QuarticTolerance):
    """Takes a complex pair as the double real root at its real part wherever that real
    part is a root within the backward error (the reference before the eleventh stop of
    2026-12-24): a pair far off the axis over a root of the other factor is invented,
    ``t(t+1)(t²+1)`` gives (−1, 0, 0, 0)."""

    name = "control: quartic takes a pair over any root as a double root"
    caught_by = frozenset({"roots_quartic_corpus", "stability_quartic"})

    def solve_quartic(self, coeffs):
        near = self._roots._near_root
        # the defect: the real part being a root is enough (the j = 0 test alone)
        self.patch = {"_pairs_as_double": lambda x_pair, y, a, b, c, d: near(x_pair, a, b, c, d)}
        return super().solve_quartic(coeffs)


#: The quartic-tolerance controls, for parametrised tests.
QUARTIC_NEGATIVE_CONTROLS = (QuarticTrustsLooseFactors, QuarticDropsNearRealPairs)
#: The pairing control (one failing row; tests/reference_tracer/test_roots_far_split.py).
PAIRING_NEGATIVE_CONTROLS = (QuarticOneRealResolvent,)
#: The pair-over-root control (tests/optics_checks/checks/test_quartic_pair_over_root.py).
PAIR_OVER_ROOT_NEGATIVE_CONTROLS = (QuarticPairOverAnyRoot,)


class TorusPiecesRhoAtEnds(_TorusPiecesControl):
    """A pieces certificate that takes a piece's ρ range from its two ends only, missing
    the nearest approach to the axis inside it: a long chord through the hole whose
    middle piece spans the torus comes out clear."""

    name = "control: torus pieces' ρ range from their ends"
    caught_by = frozenset({"shadow_segments"})

    def offsets(self, big, rho, z):
        # the defect: the ends' ρ only
        return _rho_offset(big, rho[[0, -1]]), np.maximum(0.0, np.abs(z).min(axis=0))


class RandomLightPointsSquared(ReferenceAdapter):
    """Random light points with x = u² (a warp of one axis): still in [0, 1)², not
    uniform."""

    name = "control: random light points with x squared"
    caught_by = frozenset({"light_points_random"})

    def light_points(self, n, strategy, seed):
        pts = np.array(super().light_points(n, strategy, seed), dtype=np.float64)
        if strategy == "random":
            pts[:, 0] = pts[:, 0] ** 2
        return pts


class _SphereLightControl(ReferenceAdapter):
    """Sphere-light directions of the reference, one strategy's answered by :meth:`wrong`."""

    strategy = "seed-naive"

    def sphere_light_points(self, n, strategy, seed):
        if strategy != self.strategy:
            return super().sphere_light_points(n, strategy, seed)
        return self.wrong(n, seed)

    def wrong(self, n, seed):  # pragma: no cover - overridden
        raise NotImplementedError


class SeedNaiveAzimuthSquared(_SphereLightControl):
    """Seed-naive directions with φ = 2πu₂² (a warped azimuth): still unit vectors with
    θ = πu₁, but φ bunched toward 0."""

    name = "control: seed-naive azimuth squared"
    caught_by = frozenset({"light_points_sphere"})

    def wrong(self, n, seed):
        u = np.random.default_rng(seed).random((n, 2))
        u[:, 1] = u[:, 1] ** 2
        return self._sampling.seed_naive_sphere(u).T


class SeedNaiveAreaUniform(_SphereLightControl):
    """A seed-naive light drawn area-uniform (the correct sampler in place of the
    chapter's recipe): θ is not uniform in [0, π]."""

    name = "control: seed-naive drawn area-uniform"
    caught_by = frozenset({"light_points_sphere"})

    def wrong(self, n, seed):
        return super().sphere_light_points(n, "random", seed)


class RandomSphereLightSeedNaive(_SphereLightControl):
    """A ``random`` sphere light drawn with the chapter's θ-uniform recipe (the bias
    the seed-naive strategy keeps to show): points bunch at the poles."""

    name = "control: random sphere light drawn seed-naive"
    caught_by = frozenset({"light_points_sphere"})
    strategy = "random"

    def wrong(self, n, seed):
        return super().sphere_light_points(n, "seed-naive", seed)


#: The sphere-light controls, for parametrised tests.
SPHERE_LIGHT_NEGATIVE_CONTROLS = (SeedNaiveAzimuthSquared, SeedNaiveAreaUniform,
                                  RandomSphereLightSeedNaive)


# torus24 (twelfth stop): the torus certificates' margins, one edit of the tracer's own
# method each (the source of the adapter's tracer torus, edited and compiled for the call)

class _TorusCertificateEdit(ReferenceAdapter):
    """The reference with one edit in a torus certificate method: ``old`` → ``new`` in
    the source of ``Torus.<method>`` (``{k}`` in ``new`` is the control's size ``k``)."""

    caught_by = frozenset({"shadow_segments"})
    method = ""
    old = new = ""
    k = 1.0

    def occluded(self, shapes, points, ends, light):
        new = self.new.format(k=repr(float(self.k)))
        with _shape_attribute(self, "torus", self.method, lambda f: _source_patched(
                f, self.old, new, type(self).__name__)):
            return super().occluded(shapes, points, ends, light)


class TorusEndOutsideBelowTheSurface(_TorusCertificateEdit):
    """The mid-plane certificate takes a segment's end for outside the tube beyond
    ``r − k·margin`` from the core instead of ``r + margin`` (k = 1: the function-level
    mutant 1751): segments wholly inside the tube that cross the mid-plane and end just
    under the surface come out blocked."""

    name = "control: torus end outside below the tube's surface"
    method = "occludes"
    old = "self.minor + margin)"
    new = "self.minor - {k} * margin)"


class TorusWallMarginAdded(_TorusCertificateEdit):
    """The hole's-side tangent test lets a segment end ``k·sure`` beyond the tangent line
    instead of ``sure`` before it (the margin's sign; k = 1 is near mutants 1816, 1819):
    segments leaving the hole that end just inside the inner wall come out clear."""

    name = "control: torus hole's-side test past the inner wall"
    method = "clears"
    old = "h0 + rise - (m0 + sure +"
    new = "h0 + rise + {k} * sure - (m0 +"


class TorusHoleRiseScaled(_TorusCertificateEdit):
    """The hole's-side tangent line rises ``(1 + k)`` times its rise over the stretch
    (the function-level mutants 1805, 1807 get it wrong by a factor): segments from the
    hole into the tube come out clear."""

    name = "control: torus hole's-side tangent rising too fast"
    method = "clears"
    old = "rise = (z0 / w0) * dz * hi"
    new = "rise = (1.0 + {k}) * (z0 / w0) * dz * hi"
    k = 2.0


class TorusSlabWithoutRounding(_TorusCertificateEdit):
    """The slab certificate's half-height ``r + sure + (1 − 2k)·fuzz``: its rounding
    allowance 64ε(|o| + R + r) taken off instead of added (k = 1: the function-level
    mutant 1768). From 1e9R away that allowance is 14 times the certainty margin, and
    chords crossing just under the tube's top come out clear."""

    name = "control: torus slab without its rounding allowance"
    method = "clears"
    old = "rz = r + sure + fuzz"
    new = "rz = r + sure + (1.0 - 2.0 * {k}) * fuzz"


#: The torus margin controls (shadow_segments' aimed margin cases).
TORUS_MARGIN_NEGATIVE_CONTROLS = (TorusEndOutsideBelowTheSurface, TorusWallMarginAdded,
                                  TorusHoleRiseScaled, TorusSlabWithoutRounding)


# vecs24 (twelfth stop): normalize's zero rows beside overflowing ones
class ZeroRowNaNBesideOverflow(ReferenceAdapter):
    """The reference's normalize, but in a batch holding a row whose length overflows,
    every zero row answered ``value`` (NaN: the overflow rescale ``v / max|v|`` applied to
    every row, 0/0 for a zero row; mutant 875, ``huge = inf | finite``): alone, or in a
    batch without an overflowing row, a zero row stays zero."""

    name = "control: zero rows NaN beside an overflowing row"
    caught_by = frozenset({"batch_normalize"})
    value = np.nan

    def normalize(self, v):
        out = np.array(super().normalize(v), dtype=np.float64)
        w = np.asarray(v, dtype=np.float64)
        with np.errstate(over="ignore"):
            over = ~np.isfinite(np.linalg.norm(w, axis=1))
        if np.any(over & np.all(np.isfinite(w), axis=1)):
            out[np.all(w == 0.0, axis=1)] = self.value
        return out.astype(self.dtype)


class ZeroRowSubnormalBesideOverflow(ZeroRowNaNBesideOverflow):
    """The same with the zero rows answered three quanta of the subnormals (1.5e-323): the
    smallest finite answer caught, as a zero row's difference is taken relative to the
    smallest normal (1e-323 = 4u of it is not)."""

    name = "control: zero rows 1.5e-323 beside an overflowing row"
    value = 1.5e-323


#: The controls of this section, for parametrised tests.
ZERO_ROW_NEGATIVE_CONTROLS = (ZeroRowNaNBesideOverflow, ZeroRowSubnormalBesideOverflow)


# vecs24 (twelfth stop): a rectangle with open edges
class RectangleOpenEdges(ReferenceAdapter):
    """The reference's intersect, but a rectangle is the open parallelogram u, v ∈ (0, 1):
    a hit whose in-plane coordinate is exactly 0 or 1 (an edge or a corner) is a miss
    (the census's mutants 1577, 1579, 1583: ``u > 0``, ``u < 1``, ``v < 1``)."""

    name = "control: rectangle edges open"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = np.array(super().intersect(shape, origins, directions))
        if shape["shape"] != "rectangle":
            return t
        r = self._shape(shape)
        o, d = self._in(origins).T, self._in(directions).T
        fin = np.isfinite(t)
        rel = o + np.where(fin, t, 0.0).astype(o.dtype) * d - r.corner
        u, v = self._vec.dot(rel, r.g1), self._vec.dot(rel, r.g2)
        edge = (u == 0.0) | (u == 1.0) | (v == 0.0) | (v == 1.0)
        return np.where(fin & edge, np.inf, t).astype(t.dtype)


# roots24 (twelfth stop): the found rows of ``roots_quartic_corpus`` (kind ``found-…``).

class QuarticLooseRootTest(_QuarticTolerance):
    """Takes a complex pair ``x ± iy`` as the double real root ``x`` up to a componentwise
    backward error of ``ulps·eps`` (9 for the reference's 8, the mutation point 451): a
    pair 10⁻⁸..10⁻⁴ of its real part off the axis, beyond its backward radius, comes back
    as a double root beside two simple ones (the found rows ``pair-near-axis-b``, ``-i``,
    ``-j`` and ``pair-over-root-4``). Smallest detected: 8.116 (one row); 8.108 passes."""

    name = "control: quartic root test 9 eps"
    caught_by = frozenset({"roots_quartic_corpus"})
    ulps = 9.0

    def solve_quartic(self, coeffs):
        self.patch = {"_ROOT_ULPS": self.ulps}
        return super().solve_quartic(coeffs)


#: The found-row control (tests/optics_checks/checks/test_quartic_found.py).
FOUND_NEGATIVE_CONTROLS = (QuarticLooseRootTest,)


class QuarticUnguardedQuotients(ReferenceAdapter):
    """Divides by the leading coefficient and solves the monic quartic without asking
    whether the quotients are finite (the tracer's four-coefficient form, which trusts
    them): on ``quartic-quotient-overflow`` (a2/a4 = 2e308) the factorisation is NaN and
    the companion eigensolver is handed an infinite matrix, which numpy refuses
    (``LinAlgError``): the check errors. A yes/no defect (any infinite quotient); the
    validity-mask mutants 560–562 of ``quartic`` behave so."""

    name = "control: quartic solves overflowing monic quotients"
    caught_by = frozenset({"stability_quartic"})

    def solve_quartic(self, coeffs):
        c = np.asarray(coeffs, dtype=self.dtype)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            monic = c[:, 1:] / c[:, :1]
        return self._call(self._roots.quartic, tuple(monic.T)).T


#: The quotient-overflow control (tests/optics_checks/checks/test_quartic_found.py).
OVERFLOW_NEGATIVE_CONTROLS = (QuarticUnguardedQuotients,)


# shapes24 (twelfth stop): controls of intersect_random_rays's exact-boundary rays
# (checks/intersections.py _edges and _over_apex).


class BoxFacePlaneOutside(ReferenceAdapter):
    """A box whose slab test for a ray parallel to a face counts the face's own plane as
    outside (``lo < o < hi``): a ray lying in a face's plane, over the face or along an
    edge, misses the closed box (mutants 988/989 of the census)."""

    name = "control: box face planes open for parallel rays"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] != "box":
            return t
        box = self._shape(shape)
        o, d = self._in(origins), self._in(directions)
        lo, hi = box.lo[:, 0], box.hi[:, 0]
        on_face = (d == 0.0) & ((o == lo) | (o == hi))
        return np.where(on_face.any(axis=1), np.inf, t)


class SolidTouchMissed(ReferenceAdapter):
    """Closed solids (box, cylinder, cone, half-cylinder) whose interval test is strict
    (``t0 < t1``): a ray meeting the solid in one point only (tangent to a wall, through
    a cone's apex) misses (mutants 1283, 1138 and 1418 of the census)."""

    name = "control: closed solids miss their one-point touches"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        t = super().intersect(shape, origins, directions)
        if shape["shape"] not in ("box", "cylinder", "cone", "half_cylinder") or \
                not shape.get("capped", True):
            return t
        o, d = self._in(origins).T, self._in(directions).T
        r = self._shape(shape).roots(o, d)
        return np.where(np.isfinite(r[0]) & (r[0] == r[1]), np.inf, t)


class ConeMirrorChordHit(ReferenceAdapter):
    """A capped cone whose one-root branch going up (``lin_hi``) is taken by any row going
    up with ``B > 0`` (``one | ~down`` for ``one & ~down``): a ray perpendicular to the axis
    up to rounding that crosses the mirror nappe beyond the apex reports that chord (mutant
    1118 of the census)."""

    name = "control: cone's mirror-nappe chord taken as a hit"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        with _shape_attribute(self, "cone", "roots", lambda f: _source_patched(
                f, "lin_hi = one & ~down &", "lin_hi = (one | ~down) &", "ConeMirrorChordHit")):
            return super().intersect(shape, origins, directions)


class ZeroHeightAnswered(ReferenceAdapter):
    """A cylinder or cone of zero height (``top`` or ``apex`` equal to ``base``) taken as an
    empty solid, every ray a miss, where the scene format refuses it (``ValueError``)."""

    name = "control: zero-height cylinders and cones answered, not refused"
    caught_by = frozenset({"intersect_random_rays"})

    def intersect(self, shape, origins, directions):
        tip = shape.get("top", shape.get("apex"))
        if shape["shape"] in ("cylinder", "cone") and list(tip) == list(shape["base"]):
            return np.full(len(origins), np.inf)
        return super().intersect(shape, origins, directions)


#: The shapes24 controls join the range controls (the same parametrised test).
SHAPES24_NEGATIVE_CONTROLS = (BoxFacePlaneOutside, SolidTouchMissed, ConeMirrorChordHit,
                              ZeroHeightAnswered)
RANGE_NEGATIVE_CONTROLS = RANGE_NEGATIVE_CONTROLS + SHAPES24_NEGATIVE_CONTROLS


# apex24 (twelfth stop: the cone's apex)

class ConeApexRefineNaN(ReferenceAdapter):
    """A cone whose refinement divides by ``ρ`` where ``ρ = 0`` (``rho >= 0.0`` for
    ``rho > 0.0`` in the guard, mutant 1170 of the census): a point exactly at the apex
    refines to ``0/0``, NaN, and every ray spawned from it answers NaN."""

    name = "control: cone refinement NaN at the apex"
    caught_by = frozenset({"stability_self_intersection"})

    def intersect_spawned(self, shapes, surface, points, directions):
        with _shape_attribute(self, "cone", "refine", lambda f: _source_patched(
                f, "np.where(rho > 0.0, rho, 1.0)", "np.where(rho >= 0.0, rho, 1.0)",
                "ConeApexRefineNaN")):
            return super().intersect_spawned(shapes, surface, points, directions)


APEX_NEGATIVE_CONTROLS = (ConeApexRefineNaN,)
