"""The implementation protocol: the only door between the checks and the code under test.

An *implementation* is any Python object (a module, a class instance) that provides some
of the functions of :class:`Implementation`. :func:`capabilities` detects which ones it
has; checks whose requirements are missing are reported as skipped, not failed.
:class:`Subject` wraps an implementation for the checks: it rounds inputs to the
implementation's working precision, calls it, and validates the shapes it returns.

Bound policy
------------
Every error bound of the function-level checks follows one rule, and every bound a check
prints says which kind it is:

* **forward** — ``|x − x*| ≤ C·u·κ``: ``x*`` is the mpmath answer computed from the very
  inputs the implementation received (rounded to its ``dtype``), ``u`` the unit roundoff
  of that ``dtype``, ``κ`` the condition number of the case (1 where the function is well
  conditioned) and ``C`` a small per-function constant covering the roundings of a
  straightforward evaluation (the ``C_*`` constants of each check module).
* **backward** — where the function is ill-conditioned at a case (refraction near the
  critical angle, Fresnel at grazing incidence or η → 1, multiple roots), an answer is
  also accepted when it lies within the forward slack ``C·u`` of the exact answer for
  *some* input within ``K = optics_checks.oracle.K_ULPS`` units in the last place (of the
  declared ``dtype``) of each given input. The range of exact answers over that box is
  computed by the oracle (mpmath), never tuned per case. A TIR decision, a hit/miss or
  the number of real roots is free exactly when the box contains inputs giving either
  answer.

A point where correct renderers legitimately disagree (a 0/0 limit such as the Fresnel
reflectance at η = 1, cos θi = 0) is accepted either way by every check that touches it;
a declared convention only changes how the result is reported. Inputs outside the
protocol's domain (a normal on the transmitted side) are tested only by the opt-in
``robustness`` group, for implementations that declare ``robustness = True``.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

#: Capability names, one per protocol function.
CAPABILITIES = ("reflect", "refract", "fresnel", "sample_sphere", "render",
                "render_png", "render_preview", "intersect", "intersect_spawned",
                "solve_quadratic", "solve_quartic", "normalize", "occluded", "light_points",
                "sphere_light_points")
#: Capabilities an implementation *declares* (a true attribute) rather than provides as a
#: function: ``robustness`` = "test me outside the protocol's domain too" (opt-in group).
DECLARED_CAPABILITIES = ("robustness",)


@runtime_checkable
class Implementation(Protocol):
    """Everything optics_checks may ask of an implementation (every member is optional).

    Arrays are float64 numpy arrays and vectors have shape ``(N, 3)``. An implementation
    with other conventions is wrapped in an *adapter* that converts (see Notes).
    Every function answers each row as if it were alone: no scale, guard or branch is
    decided for a whole batch (the ``batch`` checks mix magnitudes 1e-300..1e300, sizes
    1, 7 and 65 537). Outputs are real floating-point arrays of the stated shapes (float32
    or float64; an integer, complex or object array is a protocol error, never
    converted), and the TIR mask is boolean.

    Attributes
    ----------
    dtype : numpy.float32 or numpy.float64, optional
        Working precision (default float64). Every error bound is a multiple of this
        precision's unit roundoff ``u = eps/2``, and inputs are rounded to it before the
        call, so the exact (high-precision) answer is computed from the very numbers the
        implementation received.
    conventions : dict, optional
        Declared choices at points where correct renderers legitimately disagree, read by
        the check concerned (default: the physical choice). Known names:
        ``fresnel_index_matched_grazing`` (``R`` at η = 1, cos θi = 0: ``0.0``, no
        interface, as Mitsuba; or ``1.0``, as pbrt), read by ``fresnel_golden``;
        ``shadow_filter`` (``"object"``, the default: a transparent object filters a
        shadow ray once, the chapter's product rule; or ``"surface"``: once per surface
        crossing, as POV-Ray), read by the render checks, which write their scenes'
        ``[shading] filter`` in the declared convention.
    robustness : bool, optional
        ``True`` declares that the implementation handles inputs outside the protocol's
        domain (e.g. a normal on the transmitted side, which it face-forwards); the
        opt-in ``robustness`` group (``--only robustness``) then tests that claim.
        Without the declaration those checks are skipped, never failed.
    render_quantum : float, optional
        Step of the values ``render`` returns (default 0: unrounded floats; 1/65535 for an
        image read from a 16-bit PNG). Render-level tolerances add half a step per value.

    Notes
    -----
    Writing an adapter for a library with other conventions:

    * local shading frames (normal = +z): build an orthonormal frame per row from ``n``,
      express ``d`` in it, call the library, and rotate the result back;
    * ``eta`` inverted (pbrt's ``eta = n_t/n_i``): pass ``1/eta``;
    * normal on the other side (``d·n > 0`` expected): pass ``-n``;
    * ``wi`` pointing away from the surface: pass ``-d`` and negate returned directions;
    * TIR reported as NaN, zero vectors or ``False``: convert it to the boolean mask;
    * ``(3, N)`` structure-of-arrays: transpose on the way in and out.
    """

    def reflect(self, d: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Mirror direction of ``d`` (N, 3) travelling toward the surface, unit normal ``n``
        (N, 3) on the incident side (``d·n <= 0``)."""
        ...

    def refract(self, d: np.ndarray, n: np.ndarray, eta: float | np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Transmitted unit directions ``t`` (N, 3) and the TIR mask ``tir`` (N,) bool.

        ``eta = n_incident / n_transmitted``, a float or shape (N,); ``t`` may hold any
        value where ``tir``.
        """
        ...

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        """Unpolarised dielectric reflectance for ``cos_i`` (N,) in [0, 1]."""
        ...

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        """Area-uniform unit vectors (N, 3) from ``u`` (N, 2) uniform in [0, 1).

        The map ``u → v`` is a *one-to-one* warp (a bijection of [0, 1)² onto the sphere
        up to a set of measure zero, such as a seam or a pole): its area element
        ``|∂v/∂u₁ × ∂v/∂u₂|`` is 4π, not ``k·4π``. Renderers feed samplers stratified and
        low-discrepancy point sets, whose evenness survives only a one-to-one warp; a
        ``k``-to-1 warp (an azimuth ``φ = 4πu₂``) is uniform in law yet folds every
        stratum onto ``k`` others. ``sampling_jacobian`` asserts it (and names a ``k``-to-1
        warp). Each row depends on its own ``u`` alone, whatever the batch.
        """
        ...

    def sphere_light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        """The ``n`` unit vectors (n, 3) from a sphere light's centre to where it places
        its samples (docs/chapter-formulas.md §10, §10.1), drawn with ``seed``:

        * ``"random"``, ``"stratified"``, ``"fibonacci"``: area-uniform (the point set of
          :meth:`light_points` under an area-preserving warp): ``z`` uniform in
          [−1, 1] and the azimuth φ uniform in [0, 2π);
        * ``"seed-naive"``, the chapter's θ-uniform recipe: polar angle θ (from +z) and φ
          *independent and uniform* in [0, π] and [0, 2π) — not area-uniform (its
          density per unit area is ``1/(2π² sin θ)``); ``θ = πu₁, φ = 2πu₂`` is one such.

        Checked by ``light_points_sphere`` (Kolmogorov–Smirnov on each law's two
        coordinates, Pearson r between them, unit length).
        """
        ...

    def render(self, scene_path: str, width: int, height: int) -> np.ndarray:
        """Linear float image (H, W, 3) of a scene file in this project's TOML format.

        A scene the format refuses (docs/scene-format.md: a value outside its documented
        range, e.g. an attenuation coefficient neither 0 nor in [1e-12, 1e12], a torus
        whose ``minor_radius`` is not below its ``major_radius``, a rectangle's edges or a
        window light's axes parallel within the format's 1e-12 relative threshold) raises
        ``ValueError``, not an image: the format gives such a scene no meaning, so an image
        of it is something nobody specified, and users validating their own readers against
        an implementation need it to say no where the format does. Judged at each rule's
        boundary, with its nearest legal neighbour, by ``render_refuses_forbidden_scenes``.
        ``render_png`` and ``render_preview`` read the same scenes, and refuse the same
        ones with ``ValueError``.
        """
        ...

    def render_png(self, scene_path: str, width: int, height: int, path: str) -> None:
        """Write the implementation's own output file of a scene to ``path``: the image a
        user gets, encoded as the docs state it (docs/povray-semantics.md §2, README): a
        16-bit RGB PNG tagged gAMA 1.0 holding ``floor(clip(x, 0, 1)·65535 + ½)`` of each
        linear channel ``x``, clipped on its own, rows from the top. Judged by
        ``render_png_encoding`` (the ``render`` capability hands back linear floats, which
        never pass through the encoder)."""
        ...

    def render_preview(self, scene_path: str, width: int, height: int, path: str) -> None:
        """Write the implementation's 8-bit display image of a scene to ``path``: an 8-bit
        RGB PNG holding ``floor(sRGB(clip(x, 0, 1))·255 + ½)``, sRGB the IEC 61966-2-1
        transfer curve. Judged by ``render_preview_encoding``."""
        ...

    # Optional numerical-stability capabilities (the ``stability`` catalogue).

    def intersect(self, shape: dict, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Nearest ``t > 0`` (N,) of rays ``o + t d`` with one shape, ``inf`` on a miss.

        ``shape`` is a plain dict in this project's scene format, e.g.
        ``{"shape": "sphere", "center": [0, 0, 0], "radius": 0.1}`` (kinds and parameter
        names as declared in :data:`optics_checks.shapes.ORACLES`: sphere, plane,
        rectangle, box, disk, cylinder, cone, torus, half_cylinder; docs/scene-format.md).
        ``origins`` and ``directions`` are
        (N, 3); directions have unit length up to rounding. Capped cylinders and cones
        are closed solids (``capped`` defaults to true). Surfaces are closed sets: a ray
        that meets one in a single point (tangent to a wall, through an edge or a cone's
        apex) or lies in a face's plane over the face hits it there. A shape the scene
        format refuses raises ``ValueError``: a cylinder or cone whose ``top`` or ``apex``
        equals its ``base`` (zero height), a half-cylinder whose ``flat_normal`` is zero or
        off perpendicular to its axis by more than ``|cos| = 1e-9``.
        """
        ...

    def intersect_spawned(self, shapes: list[dict], surface: int, points: np.ndarray,
                          directions: np.ndarray) -> np.ndarray:
        """Nearest ``t > 0`` (N,) over ``shapes`` of rays *leaving the surface* of one shape.

        ``points`` (N, 3) are hit points on ``shapes[surface]``: the nearest representable
        points to exact surface points. The implementation treats them as its own hit
        points (its refinement, normal offset, primitive-ID exclusion or epsilon logic
        applies) and returns the distance along ``directions`` from ``points`` to the
        next surface crossed, over all ``shapes`` (``shapes[surface]`` included), ``inf``
        if none. The correct answer is that of the exact surface point: a ray leaving a
        convex surface outward never meets it again, and a neighbour surface farther than
        ``2048·u·P`` along the normal is hit (``u`` the unit roundoff of ``dtype``, ``P``
        the larger of the point's largest coordinate and the shape's largest parameter:
        4.5e-13·P in float64, 1.2e-4·P in float32); ``stability_self_intersection`` tests
        shells down to twice that.
        """
        ...

    def occluded(self, shapes: list[dict], points: np.ndarray, ends: np.ndarray,
                 light: tuple) -> np.ndarray:
        """Whether the open segment from each of ``points`` (N, 3) to its end in ``ends``
        (N, 3) crosses the surface of any of ``shapes`` (all opaque): a shadow ray's
        question, bool (N,).

        Every end lies in the ball ``light = (centre (3,), radius)`` of a spherical light
        toward which the segments go; an implementation may use it to cull (as renderers
        test bounds or half-spaces before roots), and any such shortcut must give the
        answer of the exact segment. The points lie on no surface, and
        ``shadow_segments`` judges only segments whose exact crossings are farther than
        ``4096·u·P`` from both ends and from each other (``P`` the scene's largest
        coordinate or parameter): elsewhere the answer is free.
        """
        ...

    def light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        """The ``n`` points (n, 2) in ``[0, 1)²`` where a multi-point light of the chapter
        places its samples (docs/chapter-formulas.md §10), drawn with ``seed``:

        * ``"fibonacci"``: the Fibonacci lattice ``((i + ½)/n, frac(i/φ))``, φ the golden
          ratio, under one random toroidal (Cranley–Patterson) shift, any order;
        * ``"stratified"``: one point per cell of the ``a × b`` grid, ``a`` the largest
          divisor of ``n`` not above √n, ``b = n/a``, at independent uniform offsets in
          each axis;
        * ``"random"``: ``n`` independent uniform points.

        Checked by ``light_points_fibonacci``, ``light_points_stratified`` and
        ``light_points_random``.
        """
        ...

    def solve_quadratic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 2) of ``a t² + b t + c`` for ``coeffs`` (N, 3) = ``(a, b, c)``,
        ``a ≠ 0``; sorted ascending (asserted by ``stability_quadratic``, never sorted by
        a check), ``nan`` or ``inf`` where a root is not real."""
        ...

    def solve_quartic(self, coeffs: np.ndarray) -> np.ndarray:
        """Real roots (N, 4) of ``a4 t⁴ + … + a0`` for ``coeffs`` (N, 5), highest degree
        first, ``a4 ≠ 0``; any order, ``nan`` or ``inf`` padded (a multiple root may be
        reported once per multiplicity or fewer times)."""
        ...

    def normalize(self, v: np.ndarray) -> np.ndarray:
        """Unit vectors (N, 3) along the non-zero rows of ``v`` (N, 3), of any magnitude
        the working precision represents (subnormal to the largest finite)."""
        ...


class ImplementationError(Exception):
    """An ``--impl`` specification that cannot be loaded; the message says why."""


class ProtocolError(Exception):
    """An implementation returned something the protocol does not allow (shape, type)."""


class SkipCheck(Exception):
    """Raised by a check, or by an implementation, when a check cannot run on it.

    The message is the reason; the check is reported *skipped*, not failed (for example
    a scene outside POV-Ray's exact subset, or a shape Mitsuba lacks).
    """


def capabilities(impl: object) -> frozenset[str]:
    """Protocol functions ``impl`` provides (callable attributes) and capabilities it
    declares (true attributes of :data:`DECLARED_CAPABILITIES`)."""
    provided = {c for c in CAPABILITIES if callable(getattr(impl, c, None))}
    declared = {c for c in DECLARED_CAPABILITIES if getattr(impl, c, False) is True}
    return frozenset(provided | declared)


def precision(impl: object) -> np.dtype:
    """Declared working precision of ``impl`` (``dtype`` attribute, default float64)."""
    dt = np.dtype(getattr(impl, "dtype", np.float64))
    if dt not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ImplementationError(f"dtype must be float32 or float64, got {dt}")
    return dt


def unit_roundoff(dtype: np.dtype) -> float:
    """``u = eps/2`` of ``dtype``: 2**-24 for float32, 2**-53 for float64."""
    return float(np.finfo(dtype).eps) / 2.0


def round_to(dtype: np.dtype | type, a: Any) -> np.ndarray:
    """``a`` rounded to ``dtype`` and returned as float64: the exact numbers an
    implementation of that precision receives (the one rounding helper of the package)."""
    return np.asarray(np.asarray(a, dtype=np.float64).astype(dtype), dtype=np.float64)


def _import_hint(module_name: str, short_names) -> str:
    """Why a module was not found: a close short name, or a file of that name in the
    current directory, which is not on the import path."""
    import os
    import sys

    from .messages import did_you_mean

    hint = did_you_mean(module_name, sorted(short_names))
    if hint:
        return hint
    local = os.path.join(*module_name.split(".")) + ".py"
    if os.path.isfile(local) and "" not in sys.path and os.getcwd() not in sys.path:
        return (f"; {local} is in the current directory, which is not on the import path: "
                "run from the command line (optics-checks puts it there), with python -m, "
                "or with PYTHONPATH=.")
    return ""


def load_implementation(spec: str) -> object:
    """Resolve ``"package.module:object"`` (or a built-in short name) to an implementation.

    Parameters
    ----------
    spec : str
        ``module:attribute`` (the attribute may be dotted), a bare module name (the
        module itself is the implementation), or a short name from
        :data:`optics_checks.adapters.SHORT_NAMES`. A class is instantiated without
        arguments.

    Raises
    ------
    ImplementationError
        With a one-line message when the module or attribute cannot be found or imported.
    """
    from .adapters import SHORT_NAMES

    spec = spec.strip()
    if not spec:
        raise ImplementationError("--impl is empty; expected package.module:object")
    spec = SHORT_NAMES.get(spec, spec)
    module_name, _, attr = spec.partition(":")
    try:
        obj: Any = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise ImplementationError(f"cannot import module {module_name!r} ({exc})"
                                  + _import_hint(module_name, SHORT_NAMES)) from None
    except Exception as exc:  # any import-time failure of user code
        raise ImplementationError(
            f"importing {module_name!r} raised {type(exc).__name__}: {exc}") from None
    for part in filter(None, attr.split(".")):
        if not hasattr(obj, part):
            from .messages import did_you_mean

            raise ImplementationError(f"module {module_name!r} has no attribute {attr!r}"
                                      + did_you_mean(part, [n for n in dir(obj)
                                                            if not n.startswith("_")]))
        obj = getattr(obj, part)
    if isinstance(obj, type):
        try:
            obj = obj()
        except Exception as exc:
            raise ImplementationError(
                f"instantiating {spec!r} raised {type(exc).__name__}: {exc}") from None
    if not capabilities(obj):
        raise ImplementationError(
            f"{spec!r} provides none of {', '.join(CAPABILITIES)}")
    return obj


def _floats(a: Any, what: str) -> np.ndarray:
    """``a`` as float64 when it is a real floating array (the protocol's promise), else a
    :class:`ProtocolError`: a check never converts complex, integer or object answers."""
    arr = np.asarray(a)
    if arr.dtype.kind != "f":
        raise ProtocolError(f"{what}: expected a real floating-point array, got {arr.dtype}")
    return arr.astype(np.float64, copy=False)


def _vectors(a: Any, n: int, what: str) -> np.ndarray:
    out = _floats(a, what)
    if out.shape != (n, 3):
        raise ProtocolError(f"{what}: expected shape ({n}, 3), got {out.shape}")
    return out


class Subject:
    """An implementation under test, as the checks see it.

    Parameters
    ----------
    impl : object
        The implementation (see :class:`Implementation`).
    name : str, optional
        Name shown in reports; default the object's ``name`` attribute or its type.
    """

    def __init__(self, impl: object, name: str | None = None):
        self.impl = impl
        self.name = name or getattr(impl, "name", None) or _describe(impl)
        self.capabilities = capabilities(impl)
        self.dtype = precision(impl)
        self.u = unit_roundoff(self.dtype)

    def exact(self, a: Any) -> np.ndarray:
        """``a`` rounded to the working precision, returned as float64 (exact inputs)."""
        return round_to(self.dtype, a)

    def reflect(self, d: np.ndarray, n: np.ndarray) -> np.ndarray:
        return _vectors(self.impl.reflect(d, n), len(d), "reflect")

    def refract(self, d: np.ndarray, n: np.ndarray, eta: float | np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        out = self.impl.refract(d, n, eta)
        if not (isinstance(out, tuple | list) and len(out) == 2):
            raise ProtocolError("refract: expected a pair (t, tir)")
        t = _vectors(out[0], len(d), "refract t")
        tir = np.asarray(out[1])
        if tir.shape != (len(d),) or tir.dtype != np.bool_:
            raise ProtocolError(f"refract tir: expected bool of shape ({len(d)},), "
                                f"got {tir.dtype} {tir.shape}")
        return t, tir

    def fresnel(self, cos_i: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
        r = _floats(self.impl.fresnel(cos_i, eta), "fresnel")
        if r.shape != np.shape(cos_i):
            raise ProtocolError(f"fresnel: expected shape {np.shape(cos_i)}, got {r.shape}")
        return r

    def sample_sphere(self, u: np.ndarray) -> np.ndarray:
        return _vectors(self.impl.sample_sphere(u), len(u), "sample_sphere")

    def sphere_light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        return _vectors(self.impl.sphere_light_points(n, strategy, seed), n,
                        "sphere_light_points")

    def render(self, scene_path: str | Path, width: int, height: int) -> np.ndarray:
        img = _floats(self.impl.render(str(scene_path), width, height), "render")
        if img.shape != (height, width, 3):
            raise ProtocolError(f"render: expected shape ({height}, {width}, 3), got {img.shape}")
        return img

    def render_png(self, scene_path: str | Path, width: int, height: int, path: str | Path
                   ) -> Path:
        return _written(self.impl.render_png(str(scene_path), width, height, str(path)), path,
                        "render_png")

    def render_preview(self, scene_path: str | Path, width: int, height: int,
                       path: str | Path) -> Path:
        return _written(self.impl.render_preview(str(scene_path), width, height, str(path)),
                        path, "render_preview")

    def intersect(self, shape: dict, origins: np.ndarray, directions: np.ndarray
                  ) -> np.ndarray:
        return _scalars(self.impl.intersect(shape, origins, directions), len(origins),
                        "intersect")

    def intersect_spawned(self, shapes: list[dict], surface: int, points: np.ndarray,
                          directions: np.ndarray) -> np.ndarray:
        return _scalars(self.impl.intersect_spawned(shapes, surface, points, directions),
                        len(points), "intersect_spawned")

    def occluded(self, shapes: list[dict], points: np.ndarray, ends: np.ndarray,
                 light: tuple) -> np.ndarray:
        out = np.asarray(self.impl.occluded(shapes, points, ends, light))
        if out.shape != (len(points),) or out.dtype != np.bool_:
            raise ProtocolError(f"occluded: expected bool of shape ({len(points)},), got "
                                f"{out.dtype} {out.shape}")
        return out

    def light_points(self, n: int, strategy: str, seed: int) -> np.ndarray:
        out = _floats(self.impl.light_points(n, strategy, seed), "light_points")
        if out.shape != (n, 2):
            raise ProtocolError(f"light_points: expected shape ({n}, 2), got {out.shape}")
        return out

    def solve_quadratic(self, coeffs: np.ndarray) -> np.ndarray:
        return _roots(self.impl.solve_quadratic(coeffs), len(coeffs), 2, "solve_quadratic")

    def solve_quartic(self, coeffs: np.ndarray) -> np.ndarray:
        return _roots(self.impl.solve_quartic(coeffs), len(coeffs), 4, "solve_quartic")

    def normalize(self, v: np.ndarray) -> np.ndarray:
        return _vectors(self.impl.normalize(v), len(v), "normalize")


def _written(returned: Any, path: str | Path, what: str) -> Path:
    """The file an image-writing capability was asked for: it returns None and the file
    exists as a regular file."""
    if returned is not None:
        raise ProtocolError(f"{what}: expected None (the image goes to the file), got "
                            f"{type(returned).__name__}")
    p = Path(path)
    if not p.is_file():
        raise ProtocolError(f"{what}: wrote no file at {p.name}")
    return p


def _scalars(a: Any, n: int, what: str) -> np.ndarray:
    out = _floats(a, what)
    if out.shape != (n,):
        raise ProtocolError(f"{what}: expected shape ({n},), got {out.shape}")
    return out


def _roots(a: Any, n: int, k: int, what: str) -> np.ndarray:
    out = _floats(a, what)
    if out.shape != (n, k):
        raise ProtocolError(f"{what}: expected shape ({n}, {k}), got {out.shape}")
    return out


def _describe(impl: object) -> str:
    if hasattr(impl, "__name__"):
        return str(impl.__name__)
    cls = type(impl)
    return f"{cls.__module__}.{cls.__qualname__}"
