"""Adapter exposing Mitsuba 3's own optics through the protocol (``--impl mitsuba``).

Install the optional extra: ``pip install -e '.[mitsuba]'`` (Mitsuba 3.9.x and Dr.Jit).
The adapter uses the ``scalar_rgb`` variant, which needs no LLVM and computes in float32,
so it declares ``dtype = numpy.float32``. It contains **no optics of its own**: every
reflectance, direction, TIR decision and sample a check sees is returned by one of
Mitsuba's functions,

* ``mi.reflect(wi)`` and ``mi.refract(wi, cos_theta_t, eta_ti)`` (local shading frame),
* ``mi.fresnel(cos_theta_i, eta)`` -> ``(F, cos_theta_t, eta_it, eta_ti)``,
* ``mi.warp.square_to_uniform_sphere(sample)``;

the adapter only converts conventions. Mitsuba's conventions and the conversions:

=========================  ====================================  ===========================
quantity                   Mitsuba 3                             protocol
=========================  ====================================  ===========================
frame                      local, normal = +z                    world, (N, 3) rows
incident direction         ``wi`` points *away* from the surface  ``d`` travels toward it
relative index             ``eta = n_t / n_i`` (seen from +z)     ``eta = n_i / n_t``
``cos θt``                 signed, opposite to ``cos θi``         (unsigned, in ``t``)
TIR                        ``cos_theta_t = 0`` (and ``F = 1``)    boolean mask
which medium is incident   the normal's side (``wi.z < 0``:       ``eta`` alone (``n`` is
                           inside, ``eta`` swapped)               face-forwarded for Mitsuba)
reflectance at η = 1       0, even at grazing incidence           (see ``conventions``)
=========================  ====================================  ===========================

Per row, an orthonormal frame ``(s, t, n)`` is built from the normal (Duff et al. 2017,
the construction Mitsuba's ``coordinate_system`` uses) in float64, ``wi = −d`` is
expressed in it (so ``wi.z = cos θi > 0``), rounded to float32 and handed to Mitsuba, and
Mitsuba's float32 result is rotated back. Rotating in float64 adds no error of its own, so
a check measures Mitsuba's arithmetic, not the adapter's; ``frame="mitsuba"`` uses
``mi.Frame3f`` (float32 ``to_local``/``to_world``) instead, i.e. the whole path a Mitsuba
BSDF evaluation takes.

The scalar variant handles one vector per call, so the adapter loops in Python (about
1 µs per call: the 3.3·10⁶ sphere samples of the sampling group take a few seconds).
``variant="llvm_ad_rgb"`` calls the same functions once on whole Dr.Jit arrays; it needs
libLLVM ≥ 19 (with older libLLVM, Dr.Jit *aborts the process* while compiling), so it is
never selected automatically.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ..protocol import SkipCheck

#: Variants the adapter knows how to call: one vector per call, or whole arrays.
VARIANTS = ("scalar_rgb", "llvm_ad_rgb")


def _import_mitsuba(variant: str) -> Any:
    """The variant module ``mitsuba.<variant>`` (no global ``mi.set_variant``)."""
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    with warnings.catch_warnings():
        # Import-time warnings of third-party compiled modules are not ours to fail on.
        warnings.simplefilter("ignore")
        try:
            import mitsuba
        except ImportError as exc:
            raise ImportError(f"the mitsuba adapter needs Mitsuba 3 ({exc}); install it with "
                              "pip install -e '.[mitsuba]'") from exc
        module = getattr(mitsuba, variant)
    return module


class UnsupportedShape(SkipCheck, NotImplementedError):
    """``intersect`` on a shape kind Mitsuba does not have (see :data:`MITSUBA_SHAPES`).

    A :class:`~optics_checks.protocol.SkipCheck`, so a check that meets one is reported as
    skipped with this reason, and a ``NotImplementedError`` for callers that skip per case.
    """


def orthonormal_frame(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tangents ``s, t`` (N, 3) completing unit normals ``n`` (N, 3) to right-handed frames.

    Duff et al., "Building an orthonormal basis, revisited" (JCGT 2017), branchless, in
    float64: convention plumbing, not optics.
    """
    n = np.asarray(n, dtype=np.float64)
    x, y, z = n[:, 0], n[:, 1], n[:, 2]
    sign = np.copysign(1.0, z)
    a = -1.0 / (sign + z)
    b = x * y * a
    s = np.stack([1.0 + sign * x * x * a, sign * b, -sign * x], axis=1)
    t = np.stack([b, sign + y * y * a, -y], axis=1)
    return s, t


def _placed(mi: Any, kind: str, origin: Any, x: Any, y: Any, z: Any) -> dict:
    """A Mitsuba shape of ``kind`` whose local frame is (x, y, z) at ``origin``."""
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, origin
    return {"type": kind, "to_world": mi.ScalarTransform4f(m.tolist())}


def _disk(mi: Any, center: Any, normal: Any, radius: float) -> dict:
    """Mitsuba's unit disk (local z normal) scaled to ``radius`` at ``center``."""
    nz = np.asarray(normal, np.float64)
    nz = nz / np.linalg.norm(nz)
    s, t = orthonormal_frame(nz[None])
    return _placed(mi, "disk", center, radius * s[0], radius * t[0], nz)


def _mi_sphere(mi: Any, spec: dict) -> dict:
    return {"s": {"type": "sphere", "center": list(map(float, spec["center"])),
                  "radius": float(spec["radius"])}}


def _mi_disk(mi: Any, spec: dict) -> dict:
    return {"s": _disk(mi, spec["center"], spec["normal"], float(spec["radius"]))}


def _mi_rectangle(mi: Any, spec: dict) -> dict:
    # Mitsuba's rectangle is [-1, 1]² in the local xy plane
    c, e1, e2 = (np.asarray(spec[k], np.float64) for k in ("corner", "edge1", "edge2"))
    nz = np.cross(e1, e2)
    return {"s": _placed(mi, "rectangle", c + (e1 + e2) / 2, e1 / 2, e2 / 2,
                         nz / np.linalg.norm(nz))}


def _mi_cylinder(mi: Any, spec: dict) -> dict:
    # Mitsuba's cylinder is open; the protocol's is capped unless told otherwise
    base, top = (np.asarray(spec[k], np.float64) for k in ("base", "top"))
    if not np.linalg.norm(top - base) > 0.0:  # the scene format refuses it (POV-Ray too)
        raise ValueError("cylinder: top must differ from base")
    r = float(spec["radius"])
    shapes = {"s": {"type": "cylinder", "p0": base.tolist(), "p1": top.tolist(), "radius": r}}
    if spec.get("capped", True):
        shapes["cap0"] = _disk(mi, base, base - top, r)
        shapes["cap1"] = _disk(mi, top, top - base, r)
    return shapes


#: Shape kinds of this project's scene format that Mitsuba has, each mapped to the
#: Mitsuba shape dicts of a one-shape scene (plane, box, cone, torus and half-cylinder
#: are not Mitsuba shapes; ``intersect`` raises :class:`UnsupportedShape` for them).
MITSUBA_SHAPES: dict[str, Callable[[Any, dict], dict]] = {
    "sphere": _mi_sphere, "disk": _mi_disk, "rectangle": _mi_rectangle,
    "cylinder": _mi_cylinder}


class MitsubaAdapter:
    """Mitsuba 3 as an :class:`optics_checks.protocol.Implementation`.

    Parameters
    ----------
    variant : {"scalar_rgb", "llvm_ad_rgb"}, optional
        Mitsuba variant. ``scalar_rgb`` (default) needs no LLVM and is called once per
        row; ``llvm_ad_rgb`` is called once per batch and needs libLLVM >= 19.
    frame : {"numpy", "mitsuba"}, optional
        Who rotates between world and local frames: a float64 orthonormal basis
        (default; exact up to the final rounding to float32) or Mitsuba's float32
        ``Frame3f``.

    Attributes
    ----------
    dtype : numpy.float32
        Mitsuba's ``*_rgb`` variants compute in single precision.
    conventions : dict
        Declared convention choices where renderers legitimately differ. Mitsuba returns
        ``F = 0`` for an index-matched interface (η = 1) even at grazing incidence
        (``cos θi = 0``), where pbrt returns 1 (docs/verification-methods.md §0);
        ``fresnel_index_matched_grazing = 0.0`` says so.
    """

    dtype = np.float32
    conventions = {"fresnel_index_matched_grazing": 0.0}

    def __init__(self, variant: str = "scalar_rgb", frame: str = "numpy") -> None:
        if frame not in ("numpy", "mitsuba"):
            raise ValueError(f"frame must be 'numpy' or 'mitsuba', got {frame!r}")
        self.mi = _import_mitsuba(variant)
        self.variant = variant
        self.frame = frame
        self._vectorised = not variant.startswith("scalar")
        version = getattr(sys.modules["mitsuba"], "MI_VERSION", "3")
        self.name = f"mitsuba {version} ({variant}, frame={frame})"

    # -- frames: world (N, 3) <-> Mitsuba local (N, 3) ------------------------------------
    def _to_local(self, v: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Rows of ``v`` in the local frame of ``n`` (float32 values, held as float64)."""
        v, n = np.asarray(v, np.float64), np.asarray(n, np.float64)
        if self.frame == "numpy":
            s, t = orthonormal_frame(n)
            local = np.stack([np.sum(v * s, 1), np.sum(v * t, 1), np.sum(v * n, 1)], axis=1)
            return local.astype(np.float32).astype(np.float64)
        mi = self.mi
        if self._vectorised:
            f = mi.Frame3f(mi.Vector3f(*n.T.astype(np.float32)))
            return np.array(f.to_local(mi.Vector3f(*v.T.astype(np.float32))),
                            dtype=np.float64).T
        return np.array([tuple(mi.Frame3f(mi.Vector3f(*nn)).to_local(mi.Vector3f(*vv)))
                         for vv, nn in zip(v.tolist(), n.tolist(), strict=True)])

    def _to_world(self, w: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Local rows ``w`` of the frame of ``n`` back in world coordinates."""
        w, n = np.asarray(w, np.float64), np.asarray(n, np.float64)
        if self.frame == "numpy":
            s, t = orthonormal_frame(n)
            return w[:, :1] * s + w[:, 1:2] * t + w[:, 2:] * n
        mi = self.mi
        if self._vectorised:
            f = mi.Frame3f(mi.Vector3f(*n.T.astype(np.float32)))
            return np.array(f.to_world(mi.Vector3f(*w.T.astype(np.float32))),
                            dtype=np.float64).T
        return np.array([tuple(mi.Frame3f(mi.Vector3f(*nn)).to_world(mi.Vector3f(*ww)))
                         for ww, nn in zip(w.tolist(), n.tolist(), strict=True)])

    # -- Mitsuba calls ---------------------------------------------------------------------
    def _fresnel(self, cos_theta_i: np.ndarray, eta_mitsuba: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``mi.fresnel`` on each row: ``F``, ``cos_theta_t`` (signed), ``eta_ti``."""
        mi = self.mi
        if self._vectorised:
            F, ct, _, eti = mi.fresnel(mi.Float(cos_theta_i.astype(np.float32)),
                                       mi.Float(eta_mitsuba.astype(np.float32)))
            return (np.array(F, np.float64), np.array(ct, np.float64),
                    np.array(eti, np.float64))
        out = np.array([mi.fresnel(c, e) for c, e in
                        zip(cos_theta_i.tolist(), eta_mitsuba.tolist(), strict=True)],
                       dtype=np.float64).reshape(-1, 4)
        return out[:, 0], out[:, 1], out[:, 3]

    def _eta_rows(self, eta: float | np.ndarray, count: int) -> np.ndarray:
        """Mitsuba's ``eta = n_t/n_i``: the reciprocal of the protocol's, one per row."""
        eta = np.broadcast_to(np.asarray(eta, dtype=np.float64), (count,))
        return 1.0 / eta

    # -- the protocol ----------------------------------------------------------------------
    def reflect(self, d: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Mirror directions (N, 3) from ``mi.reflect`` in the local frame of ``n``."""
        mi = self.mi
        wi = self._to_local(-np.asarray(d, np.float64), n)
        if self._vectorised:
            wo = np.array(mi.reflect(mi.Vector3f(*wi.T.astype(np.float32))), np.float64).T
        else:
            reflect, vec = mi.reflect, mi.Vector3f
            wo = np.array([tuple(reflect(vec(*w))) for w in wi.tolist()],
                          dtype=np.float64).reshape(-1, 3)
        return self._to_world(wo, n)

    def refract(self, d: np.ndarray, n: np.ndarray, eta: float | np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Transmitted directions (N, 3) and TIR mask (N,), as Mitsuba's dielectric does.

        ``(F, cos_theta_t, eta_it, eta_ti) = mi.fresnel(wi.z, 1/eta)``, then
        ``wo = mi.refract(wi, cos_theta_t, eta_ti)``; Mitsuba signals TIR with
        ``cos_theta_t = 0`` (``safe_sqrt`` of a negative ``cos²θt``).
        """
        mi = self.mi
        d = np.asarray(d, np.float64)
        n = np.asarray(n, np.float64)
        # Face-forward: the protocol's eta alone says which medium the ray is in, Mitsuba's
        # normal orientation does (wi.z < 0 means "inside" and swaps eta). A sign choice.
        n = np.where(np.sum(d * n, axis=1, keepdims=True) > 0, -n, n)
        wi = self._to_local(-d, n)
        _, cos_t, eta_ti = self._fresnel(wi[:, 2], self._eta_rows(eta, len(wi)))
        if self._vectorised:
            wo = np.array(mi.refract(mi.Vector3f(*wi.T.astype(np.float32)),
                                     mi.Float(cos_t.astype(np.float32)),
                                     mi.Float(eta_ti.astype(np.float32))), np.float64).T
        else:
            refract, vec = mi.refract, mi.Vector3f
            wo = np.array([tuple(refract(vec(*w), c, e)) for w, c, e in
                           zip(wi.tolist(), cos_t.tolist(), eta_ti.tolist(), strict=True)],
                          dtype=np.float64).reshape(-1, 3)
        return self._to_world(wo, n), cos_t == 0.0

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        """Unpolarised reflectance ``F`` of ``mi.fresnel(cos_i, 1/eta)``, shape of ``cos_i``."""
        c = np.asarray(cos_i, dtype=np.float64)
        F, _, _ = self._fresnel(c.reshape(-1), self._eta_rows(eta, c.size))
        return F.reshape(c.shape)

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        """``mi.warp.square_to_uniform_sphere`` of each row of ``u`` (N, 2)."""
        mi = self.mi
        u = np.asarray(u, dtype=np.float64)
        warp = mi.warp.square_to_uniform_sphere
        if self._vectorised:
            p = mi.Point2f(*u.T.astype(np.float32))
            return np.array(warp(p), np.float64).T
        point = mi.Point2f
        return np.array([tuple(warp(point(a, b))) for a, b in u.tolist()],
                        dtype=np.float64).reshape(-1, 3)


    # -- intersect: Mitsuba's own shapes through a one-shape scene ----------------------
    #: Shape kinds ``intersect`` accepts.
    intersect_shapes = frozenset(MITSUBA_SHAPES)

    def _scene(self, spec: dict) -> Any:
        """A Mitsuba scene holding the shape ``spec`` (see :data:`MITSUBA_SHAPES`)."""
        build = MITSUBA_SHAPES.get(spec["shape"])
        if build is None:
            raise UnsupportedShape(f"Mitsuba has no {spec['shape']!r} shape (it has "
                                   f"{', '.join(sorted(MITSUBA_SHAPES))})")
        shapes = build(self.mi, spec)
        import mitsuba

        if mitsuba.variant() is None:  # scoped_set_variant cannot restore "no variant"
            mitsuba.set_variant(self.variant)
        with mitsuba.scoped_set_variant(self.variant):
            return mitsuba.load_dict({"type": "scene", **shapes})

    def intersect(self, shape: dict, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """``si.t`` of ``scene.ray_intersect(mi.Ray3f(o, d))`` (N,), ``inf`` on a miss.

        Mitsuba's own float32 rays and shapes (sphere, disk, rectangle, cylinder; a capped
        cylinder is Mitsuba's open cylinder plus two disks).
        """
        mi = self.mi
        scene = self._scene(shape)
        o = np.asarray(origins, np.float64)
        d = np.asarray(directions, np.float64)
        if self._vectorised:
            si = scene.ray_intersect(mi.Ray3f(mi.Point3f(*o.T.astype(np.float32)),
                                              mi.Vector3f(*d.T.astype(np.float32))))
            t = np.array(si.t, np.float64)
        else:
            ray, point, vec = mi.Ray3f, mi.Point3f, mi.Vector3f
            t = np.array([scene.ray_intersect(ray(point(*oo), vec(*dd))).t
                          for oo, dd in zip(o.tolist(), d.tolist(), strict=True)],
                         dtype=np.float64)
        return np.where(np.isfinite(t), t, np.inf)


    # -- render: the project's TOML scenes translated to Mitsuba scenes ------------------
    #: What the translated scenes cannot reproduce (read by the render checks, which skip
    #: with the reason); see :mod:`.mitsuba_scene`.
    from .mitsuba_scene import RENDER_LIMITS as render_limits
    from .mitsuba_scene import SEED as render_seed
    from .mitsuba_scene import SPP as render_spp

    def render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        """Linear (H, W, 3) image of a scene file rendered by Mitsuba's ``path`` integrator.

        The scene is translated by :func:`.mitsuba_scene.scene_dict` (box-filtered pixels,
        ``render_spp`` samples per pixel and sampler seed ``render_seed``, by default
        :data:`.mitsuba_scene.SPP` and :data:`.mitsuba_scene.SEED`); a feature outside its
        subset raises :class:`.mitsuba_scene.Inexpressible` (a skip, with the reason).
        """
        import mitsuba

        from ..scenes import read_scene
        from .mitsuba_scene import scene_dict

        if mitsuba.variant() is None:
            mitsuba.set_variant(self.variant)
        parsed = read_scene(scene_path)
        with mitsuba.scoped_set_variant(self.variant):
            if "photons" in parsed:  # a caustic scene: the particle tracer (docs/caustics.md §12)
                from .mitsuba_caustics import caustic_scene_dict

                d = caustic_scene_dict(parsed, width, height, seed=self.render_seed)
            else:
                d = scene_dict(parsed, width, height, self.render_spp, self.render_seed)
            sc = mitsuba.load_dict(d)
            img = mitsuba.render(sc)
        return np.array(img, dtype=np.float64)[..., :3]


class MitsubaFrameAdapter(MitsubaAdapter):
    """:class:`MitsubaAdapter` rotating with Mitsuba's float32 ``Frame3f`` (whole BSDF path)."""

    def __init__(self) -> None:
        super().__init__(frame="mitsuba")


class MitsubaLLVMAdapter(MitsubaAdapter):
    """:class:`MitsubaAdapter` on the vectorised ``llvm_ad_rgb`` variant (needs libLLVM 19)."""

    def __init__(self) -> None:
        super().__init__(variant="llvm_ad_rgb")
