"""Golden images: POV-Ray renders of the golden scenes, regenerated and checked.

The folder ``golden/`` holds, per case, the scene (``scenes/NAME.toml``), the SDL
the exporter wrote for it (``pov/NAME.pov``) and POV-Ray's 16-bit linear PNG
(``povray/NAME.png``), and an entry in ``manifest.toml``: what the case exercises, the
tolerance class, image size, POV-Ray version, command line and the image's sha256.

* :func:`regenerate` re-exports and re-renders every case with POV-Ray and rewrites
  the generated files and the manifest's generated fields.
* :func:`check` changes nothing: it checks that the exporter still writes the stored
  SDL, re-renders the stored SDL with POV-Ray and requires the stored image back
  (bit-identical, or within 1 LSB16), then renders the scene with the tracer and
  compares with the stored image within the case's tolerance class.

Tolerance classes (:mod:`reference_tracer.compare`):

``exact``
    the scene is in the exact subset (docs/povray-semantics.md §8): ``|Δ| ≤ 2/65535`` on
    ≥ 99.9 % of the pixels and ``≤ 1e-3`` on all, and every pixel beyond 2/65535 must
    have a ray within one of POV-Ray's distance tolerances (below; §10.1: the
    shadow-cache pixels are such pixels), so no pixel may differ without a reason.
``exact-contact``
    exact, except for the pixels where POV-Ray's distance tolerances may change the
    answer (§5, §10.2: shadow blockers and filters within 1e-3 of the shading point, of
    the previous crossing, or of the light are ignored; §7: hits closer than 1e-4 are
    ignored on every ray) — e.g. where shadow rays graze the intersection curve of two
    overlapping transparent spheres, or rays bounce into the hinge of two mirrors. A
    pixel is excluded only if it differs from POV-Ray by more than 2/65535 **and** one
    of its rays comes that close to a surface (:func:`.tolerances.contact_pixels`,
    from the rays' roots alone); the manifest records how many (``excluded``) and why
    (``excluded_why``, which must name each contact kind that excludes a pixel), and the
    check fails when the count moves by more than :data:`EXCLUDED_SLACK` pixels. A
    render with the tolerances emulated (:class:`.tolerances.PovrayToleranceWorld`) must
    also match POV-Ray on every pixel.
``masked``
    the scene uses the chapter's own model, exported with ``--approximate``; the
    exact criterion applies against POV-Ray on the pixels of a geometric mask where the
    two models agree (:func:`agreement_mask`), and against a closed-form per-pixel
    oracle (:mod:`.golden_oracle`) on every pixel the oracle models, which includes the
    pixels where the feature is at work. Each comparison must hold at least
    :data:`MIN_COMPARED_FRACTION` of the image: an empty or near-empty mask fails.

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import hashlib
import math
import os
import time
from dataclasses import MISSING, dataclass, field
from pathlib import Path

import numpy as np
import tomli_w

import safe_io

from ..compare import LSB2, Comparison, compare, pixel_error
from ..image import atomic_write, quantize, read_png
from ..render import render, with_overrides
from ..scene import Scene, load_scene
from ..world import World
from .export import export_scene
from .golden_oracle import OracleError, oracle_image
from .run import povray_command, povray_version, render_sdl
from .tolerances import CONTACT_KINDS as CONTACT_KINDS  # re-exported: the golden vocabulary
from .tolerances import POV_MIN_ISECT_DEPTH as POV_MIN_ISECT_DEPTH
from .tolerances import POV_SHADOW_TOLERANCE as POV_SHADOW_TOLERANCE
from .tolerances import PovrayToleranceWorld, contact_pixels, shadow_rays

#: The golden folder of a source checkout: <repo>/golden.
DEFAULT_ROOT = Path(__file__).resolve().parents[2] / "golden"

TOLERANCE_CLASSES = ("exact", "exact-contact", "masked")

#: An ``exact-contact`` case fails when its excluded-pixel count moves by more than this
#: from the manifest's ``excluded`` (the pixels it hides cannot grow unnoticed).
EXCLUDED_SLACK = 3
#: Every comparison of a case (POV-Ray on its mask, the oracle on its pixels) must hold
#: at least this fraction of the image: fewer pixels would let any bug pass.
MIN_COMPARED_FRACTION = 0.01

#: Masks for the ``masked`` class (see :func:`agreement_mask`).
MASKS = ("outside-spot-cones", "unlit", "no-transparent-crossing")

#: Stored POV-Ray images must come back within this many 16-bit steps on re-render.
POVRAY_REPRO_LSB = 1


@dataclass
class Case:
    """One golden case as the manifest describes it."""

    name: str
    scene: str
    exercises: str
    tolerance: str = "exact"
    width: int = 160
    height: int = 120
    mask: str = ""
    approximate: bool = False
    pov: str = ""
    image: str = ""
    sha256: str = ""
    command: str = ""
    povray_rays: int = 0
    povray_tir_rays: int = 0
    excluded: int = -1  # exact-contact: pixels excluded, as measured (-1: not recorded)
    excluded_why: str = ""
    notes: list[str] = field(default_factory=list)

    def paths(self, root: Path) -> tuple[Path, Path]:
        return root / (self.pov or f"pov/{self.name}.pov"), \
            root / (self.image or f"povray/{self.name}.png")

    def load(self, root: Path) -> Scene:
        spec = self.scene
        if spec.startswith("builtin:"):
            scene = load_scene(spec[len("builtin:"):])
        else:
            scene = load_scene(root / spec)
        return with_overrides(scene, self.width, self.height)


@dataclass
class Manifest:
    povray_version: str
    cases: list[Case]


def read_manifest(root: Path = DEFAULT_ROOT) -> Manifest:
    """Parse ``root/manifest.toml`` (read under the standard of :mod:`safe_io`; every field
    type-checked, one-line :class:`ValueError` naming it)."""
    import safe_io

    data = safe_io.read_toml(root / "manifest.toml", str(root / "manifest.toml"),
                             error=safe_io.ReadError)
    cases = []
    known = set(Case.__dataclass_fields__)
    raw_cases = data.get("case", [])
    version = data.get("povray_version", "")
    if not isinstance(raw_cases, list) or not isinstance(version, str):
        raise ValueError("manifest: expected povray_version = \"…\" and [[case]] tables")
    for i, raw in enumerate(raw_cases):
        if not isinstance(raw, dict):
            raise ValueError(f"manifest case[{i}]: expected a table")
        extra = set(raw) - known
        if extra:
            raise ValueError(safe_io.one_line(
                f"manifest case[{i}]: unknown key(s) {', '.join(sorted(extra))}"))
        _check_types(raw, i)
        c = Case(**raw)
        if c.tolerance not in TOLERANCE_CLASSES:
            raise ValueError(f"manifest case {c.name!r}: tolerance must be one of "
                             f"{', '.join(TOLERANCE_CLASSES)}")
        if c.tolerance == "masked" and c.mask not in MASKS:
            raise ValueError(f"manifest case {c.name!r}: mask must be one of {', '.join(MASKS)}")
        contact = c.tolerance == "exact-contact"
        if contact != (c.excluded >= 0) or contact != bool(c.excluded_why):
            raise ValueError(f"manifest case {c.name!r}: excluded (>= 0) and excluded_why are "
                             f"required for exact-contact cases, and only for them")
        cases.append(c)
    return Manifest(version, cases)


def _check_types(raw: dict, i: int) -> None:
    """Each field of a manifest case has the type of its default (a list of strings for
    ``notes``); ``name`` and ``scene`` are required."""
    import safe_io

    for key in ("name", "scene", "exercises"):
        if key not in raw:
            raise ValueError(f"manifest case[{i}].{key} is required")
    for key, value in raw.items():
        f = Case.__dataclass_fields__[key]
        want = list if key == "notes" else (str if f.default is MISSING else type(f.default))
        ok = isinstance(value, want) and not (want is int and isinstance(value, bool))
        if key == "notes":
            ok = ok and all(isinstance(n, str) for n in value)
        if ok and want is int and key in ("width", "height"):
            ok = 1 <= value <= 16384
        if not ok:
            raise ValueError(safe_io.one_line(
                f"manifest case[{i}].{key} must be {want.__name__} (got {safe_io.show(value)})"))


def write_manifest(m: Manifest, root: Path = DEFAULT_ROOT) -> None:
    """Write ``root/manifest.toml`` (keys in a fixed order; empty optional keys left out)."""
    cases = []
    for c in m.cases:
        row = {}
        for key in Case.__dataclass_fields__:
            v = getattr(c, key)
            unset = v < 0 if key == "excluded" else not v
            if not (key in ("mask", "notes", "excluded", "excluded_why") and unset):
                row[key] = v
        cases.append(row)
    header = (
        "# Golden images: POV-Ray 3.7 renders of golden/scenes/*.toml (issue #5).\n"
        "# Generated fields (pov, image, sha256, command, povray_*, notes) are rewritten by\n"
        "# `reference-tracer golden regenerate`; the others describe the case.\n\n")
    body = tomli_w.dumps({"povray_version": m.povray_version, "case": cases})
    atomic_write(root / "manifest.toml", lambda f: f.write(header + body), mode="w")


def sha256(path: Path) -> str:
    """SHA-256 of an image's pixels: its 16-bit samples, big-endian, row-major, with its shape.

    POV-Ray writes the render date into each PNG (tIME and tEXt chunks), so the file
    bytes change at every render while the pixels do not; the hash is of the pixels.
    """
    q = np.round(read_png(path) * 65535.0).astype(">u2")
    h = hashlib.sha256(f"{q.shape[0]}x{q.shape[1]}x{q.shape[2]}:".encode())
    h.update(q.tobytes())
    return h.hexdigest()


def regenerate(root: Path = DEFAULT_ROOT, names: list[str] | None = None, log=print) -> Manifest:
    """Re-export and re-render the cases (all, or ``names``) with POV-Ray; rewrite the manifest."""
    m = read_manifest(root)
    m.povray_version = povray_version()
    for c in m.cases:
        if names and c.name not in names:
            continue
        scene = c.load(root)
        exp = export_scene(scene, approximate=c.approximate)
        c.pov, c.image = f"pov/{c.name}.pov", f"povray/{c.name}.png"
        pov, png = c.paths(root)
        pov.parent.mkdir(parents=True, exist_ok=True)
        png.parent.mkdir(parents=True, exist_ok=True)
        pov.write_text(exp.sdl, encoding="utf-8")
        fresh = png.with_name(f".{png.name}.new")
        try:
            res = render_sdl(exp.sdl, fresh, c.width, c.height)
            # Keep the stored file when the pixels are the same (only POV-Ray's
            # render-date chunks would differ): regeneration changes nothing then.
            if png.exists() and sha256(png) == sha256(fresh):
                fresh.unlink()
            else:
                os.replace(fresh, png)
        finally:
            if fresh.exists():
                fresh.unlink()
        c.sha256 = sha256(png)
        c.command = " ".join(povray_command(c.pov, c.image, c.width, c.height))
        c.povray_rays = res.rays or 0
        c.povray_tir_rays = res.tir_rays or 0
        c.notes = exp.notes
        log(f"regenerated {c.name}: {c.width}x{c.height}, {res.rays} rays, "
            f"{res.trace_seconds}s trace")
    write_manifest(m, root)
    return m


# Masks --------------------------------------------------------------------------------
def _primary_hits(scene: Scene):
    """The world and the hit record of every pixel's camera ray (``hits.ray`` = pixel)."""
    from ..camera import primary_rays

    im = scene.image
    o, d = primary_rays(scene.camera, im.width, im.height, np.arange(im.width * im.height))
    world = World(scene)
    return world, world.intersect(np.ascontiguousarray(o), d)


def agreement_mask(scene: Scene, kind: str, margin_deg: float = 0.25) -> np.ndarray:
    """Pixels (H, W) where the chapter's model and POV-Ray's closest scene agree.

    Computed from the geometry of the camera rays' first hits and of their shadow
    rays (roots only: no shading code is involved); every mask requires a scene
    without reflection or transmission rays reaching the compared pixels (the primary
    hit must be opaque with ``kr = 0``).

    ``outside-spot-cones``
        the first hit lies outside every chapter-profile spotlight's cone by more than
        ``margin_deg`` (there both profiles are 0; inside, linear ≠ smoothstep).
    ``unlit``
        no light reaches the first hit: every shadow ray from it toward a light it
        faces meets an opaque object (transparent ones count as letting light
        through), and no shadowless light faces it. Only the ambient term remains,
        where attenuation models cannot differ.
    ``no-transparent-crossing``
        no shadow ray from the first hit crosses a closed transparent object (once per
        object, S, and once per surface, S², then agree).
    """
    from ..integrator import MIN_COS_LIGHT
    from ..lights import SpotLight

    im = scene.image
    world, hits = _primary_hits(scene)
    tab = world.table
    ok = np.ones(im.width * im.height, dtype=bool)  # a miss sees the background only
    ok[hits.ray] = (hits.kr == 0) & (hits.kt == 0)
    if kind == "outside-spot-cones":
        for light in scene.lights:
            if isinstance(light, SpotLight) and light.profile == "chapter":
                v = hits.point - light.position
                cos_a = np.sum(v * light.axis, axis=0) / np.linalg.norm(v, axis=0)
                limit = math.cos(math.radians(light.angle / 2.0 + margin_deg))
                ok[hits.ray[cos_a >= limit]] = False
    elif kind in ("unlit", "no-transparent-crossing"):
        lit = np.zeros(hits.size, dtype=bool)
        crossing = np.zeros(hits.size, dtype=bool)
        for light in scene.lights:
            if not light.casts_shadows:
                for ill in light.illuminate(hits.point):
                    facing = np.sum(ill.wi * hits.facing[:, None, :], axis=0) > MIN_COS_LIGHT
                    lit |= facing.any(axis=0)
        for pt, so, wi, t_max in shadow_rays(scene, hits):
            blocked = np.zeros(pt.size, dtype=bool)
            for i, shape in enumerate(world.shapes):
                r = shape.roots(so, wi)
                through = ((r > 0) & (r < t_max)).any(axis=0)
                if tab.kt[i] == 0:
                    blocked |= through
                elif tab.closed[i]:
                    crossing[pt[through]] = True
            lit[pt[~blocked]] = True
        ok[hits.ray[lit if kind == "unlit" else crossing]] = False
    else:
        raise ValueError(f"unknown mask {kind!r}")
    return ok.reshape(im.height, im.width)


# Check --------------------------------------------------------------------------------
@dataclass
class CaseResult:
    """What :func:`check_case` found for one case.

    ``comparison`` is the tracer against POV-Ray on the pixels the class compares.
    ``exact-contact``: ``excluded`` pixels differ by more than 2/65535 and are justified
    by a tolerance contact (``excluded_by``: per contact kind, a pixel may count under
    several), ``unjustified`` differ without one (they stay compared), ``contact`` is
    every pixel with a contact; ``emulated`` is the tolerance-emulating render against
    POV-Ray on every pixel and ``raw`` the tracer on every pixel. ``masked``: ``oracle``
    is the tracer against the closed-form oracle on the pixels it covers, of which
    ``oracle_only`` are outside the POV-Ray mask; ``uncompared`` pixels are in neither.
    """

    name: str
    pixels: int = 0
    comparison: Comparison | None = None
    emulated: Comparison | None = None
    excluded: int = 0
    excluded_by: dict[str, int] = field(default_factory=dict)
    unjustified: int = 0
    contact: int = 0
    raw: Comparison | None = None
    oracle: Comparison | None = None
    oracle_only: int = 0
    uncompared: int = 0
    povray_lsb: int | None = None  # worst |stored − re-rendered| in 16-bit steps
    problems: list[str] = field(default_factory=list)
    tracer_seconds: float = 0.0
    povray_seconds: float = 0.0

    @property
    def passed(self) -> bool:
        ok = not self.problems and self.comparison is not None and self.comparison.passed
        return (ok and (self.emulated is None or self.emulated.passed)
                and (self.oracle is None or self.oracle.passed))


def _read16(path: Path) -> np.ndarray:
    return np.rint(read_png(path) * 65535.0).astype(np.int64)


def _check_contacts(c: Case, res: CaseResult, scene: Scene, ours: np.ndarray,
                    pov: np.ndarray) -> np.ndarray | None:
    """exact and exact-contact: differing pixels need a contact; the pixels to compare.

    Every pixel beyond 2/65535 must have a ray within one of POV-Ray's tolerances
    (:func:`.tolerances.contact_pixels`; the shadow-cache pixels of §10.1 are such
    contacts too), or the case fails. ``exact`` compares every pixel; ``exact-contact``
    leaves out the differing pixels with a contact and records how many in ``res``.
    """
    differs = pixel_error(ours, pov) > LSB2 + 1e-12
    if c.tolerance == "exact" and not differs.any():
        return None
    contacts = contact_pixels(scene)
    justified = differs & contacts.any
    res.unjustified = int(np.count_nonzero(differs & ~contacts.any))
    res.contact = int(np.count_nonzero(contacts.any))
    if res.unjustified:
        res.problems.append(f"{res.unjustified} px differ from POV-Ray by more than 2/65535 "
                            f"with no ray within POV-Ray's 1e-4/1e-3 tolerances")
    if c.tolerance == "exact":
        return None
    res.excluded = int(np.count_nonzero(justified))
    res.excluded_by = contacts.counts(justified)
    if abs(res.excluded - c.excluded) > EXCLUDED_SLACK:
        res.problems.append(f"{res.excluded} px excluded (justified by POV-Ray's tolerances), "
                            f"the manifest records {c.excluded} ± {EXCLUDED_SLACK}")
    unnamed = [k for k, n in res.excluded_by.items() if n and k not in c.excluded_why]
    if unnamed:
        res.problems.append(f"pixels excluded for {', '.join(unnamed)}, which excluded_why "
                            f"does not name")
    return ~justified


def _check_masked(c: Case, res: CaseResult, root: Path, scene: Scene,
                  ours: np.ndarray) -> np.ndarray:
    """masked: the POV-Ray mask, and the oracle comparison in ``res``."""
    mask = agreement_mask(scene, c.mask)
    floor = MIN_COMPARED_FRACTION * res.pixels
    if np.count_nonzero(mask) < floor:
        res.problems.append(f"mask {c.mask!r} holds {np.count_nonzero(mask)} px, fewer than "
                            f"{MIN_COMPARED_FRACTION:.0%} of the image: nothing is checked")
    if c.scene.startswith("builtin:"):
        res.problems.append("masked cases need a scene file for the oracle")
        return mask
    try:
        orc = oracle_image(root / c.scene, c.width, c.height)
    except OracleError as e:
        res.problems.append(f"the closed-form oracle cannot model this scene: {e}")
        return mask
    res.oracle = compare(ours, orc.image, orc.covered)
    res.oracle_only = int(np.count_nonzero(orc.covered & ~mask))
    res.uncompared = int(np.count_nonzero(~orc.covered & ~mask))
    if res.oracle_only < floor:
        res.problems.append(f"the oracle covers {res.oracle_only} px outside the mask, fewer "
                            f"than {MIN_COMPARED_FRACTION:.0%} of the image")
    return mask


def check_case(c: Case, root: Path = DEFAULT_ROOT, *, povray: bool = True,
               workers: int | None = 1) -> CaseResult:
    """Check one case; nothing on disk changes (POV-Ray renders to a temporary file)."""
    import tempfile

    res = CaseResult(c.name, c.width * c.height)
    pov, png = c.paths(root)
    if not png.exists() or not pov.exists():
        res.problems.append("missing generated files: run `reference-tracer golden regenerate`")
        return res
    if c.sha256 and sha256(png) != c.sha256:
        res.problems.append("stored POV-Ray image does not match its manifest sha256")
    scene = c.load(root)
    exp = export_scene(scene, approximate=c.approximate)
    if exp.sdl != safe_io.read_text(pov):
        res.problems.append("exporter output differs from the stored .pov (stale golden)")
    stored = _read16(png)
    if povray:
        with tempfile.TemporaryDirectory(prefix="golden-") as tmp:
            out = Path(tmp) / "again.png"
            t0 = time.perf_counter()
            render_sdl(safe_io.read_text(pov), out, c.width, c.height)
            res.povray_seconds = time.perf_counter() - t0
            again = _read16(out)
        if again.shape != stored.shape:
            res.problems.append("POV-Ray re-render has a different size")
        else:
            res.povray_lsb = int(np.abs(again - stored).max())
            if res.povray_lsb > POVRAY_REPRO_LSB:
                res.problems.append(f"POV-Ray re-render differs from the stored image by "
                                    f"{res.povray_lsb} LSB16")
    t0 = time.perf_counter()
    img, _ = render(scene, workers=workers)
    res.tracer_seconds = time.perf_counter() - t0
    ours = quantize(img) / 65535.0
    theirs = stored / 65535.0
    if c.tolerance == "masked":
        mask = _check_masked(c, res, root, scene, ours)
    else:
        mask = _check_contacts(c, res, scene, ours, theirs)
    if c.tolerance == "exact-contact":
        emu = quantize(render(scene, workers=1, world=PovrayToleranceWorld)[0]) / 65535.0
        res.emulated = compare(emu, theirs)
        res.raw = compare(ours, theirs)
    res.comparison = compare(ours, theirs, mask)
    return res


def check(root: Path = DEFAULT_ROOT, names: list[str] | None = None, *, povray: bool = True,
          log=print) -> list[CaseResult]:
    """Check every case (or ``names``) and print a table; see :func:`check_case`."""
    m = read_manifest(root)
    results = []
    log(format_header())
    for c in m.cases:
        if names and c.name not in names:
            continue
        r = check_case(c, root, povray=povray)
        results.append(r)
        log(format_row(c, r))
        for p in r.problems:
            log(f"    {c.name}: {p}")
    n_fail = sum(not r.passed for r in results)
    log(f"{len(results) - n_fail} of {len(results)} golden cases pass")
    return results


def format_header() -> str:
    return (f"{'case':<26} {'class':<13} {'pixels':>7} {'compared':>8} {'worst |d|':>10} "
            f"{'LSB16':>7} {'% <=2LSB':>9} {'POV re':>6}  status")


def _extra(r: CaseResult) -> str:
    if r.oracle is not None:
        return (f"  (oracle: {r.oracle.compared} px, {r.oracle_only} outside the mask, worst "
                f"{r.oracle.max * 65535:.1f} LSB; {r.uncompared} px in neither)")
    if r.emulated is None:
        return ""
    return (f"  ({r.excluded} px excluded, each within a POV-Ray tolerance; "
            f"{r.contact} px have a contact; emulated: worst {r.emulated.max:.2e})")


def format_row(c: Case, r: CaseResult) -> str:
    cmp = r.comparison
    if cmp is None:
        return f"{c.name:<26} {c.tolerance:<13} {r.pixels:>7} {'-':>8} {'-':>10} {'-':>7} " \
               f"{'-':>9} {'-':>6}  FAIL"
    pov = "-" if r.povray_lsb is None else f"{r.povray_lsb}"
    return (f"{c.name:<26} {c.tolerance:<13} {r.pixels:>7} {cmp.compared:>8} {cmp.max:>10.2e} "
            f"{cmp.max * 65535:>7.2f} {100 * cmp.fraction_within:>9.3f} {pov:>6}  "
            f"{'pass' if r.passed else 'FAIL'}{_extra(r)}")


# Report -------------------------------------------------------------------------------
#: Cases shown as thumbnails (tracer | POV-Ray | difference) in docs/golden.md.
THUMB_CASES = ("reference", "area_grid_10", "shadow_two", "mirrors_45", "prism_depth10",
               "torus_tangent")


def write_thumbnail(path: Path, ours: np.ndarray, pov: np.ndarray) -> None:
    """An 8-bit strip: tracer | POV-Ray (sRGB-encoded for display) | heat map of |Δ|."""
    from ..compare import heatmap
    from ..image import srgb_encode, write_png8

    write_png8(path, np.concatenate([srgb_encode(ours), srgb_encode(pov), heatmap(ours, pov)],
                                    axis=1))


def _md_table(header: list[str], rows: list[list]) -> str:
    """A Markdown table (cells are written with ``str``)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(str(x) for x in row) + " |" for row in rows])


def _results_table(results: list[CaseResult], m: dict[str, Case]) -> str:
    rows = []
    for r in results:
        c, cmp = m[r.name], r.comparison
        if cmp is None:
            continue
        note = ""
        if r.oracle is not None:
            note = (f"mask `{c.mask}`: {cmp.compared} px vs POV-Ray; oracle: {r.oracle.compared} "
                    f"px, worst {r.oracle.max * 65535:.1f} LSB")
        elif r.emulated is not None:
            note = (f"{r.excluded} px excluded (see below); without excluding them: worst "
                    f"{r.raw.max:.2e}, {100 * r.raw.fraction_within:.3f} % within")
        rows.append([f"`{c.name}`", c.exercises, c.tolerance, f"{c.width}x{c.height}",
                     f"{cmp.max:.2e} ({cmp.max * 65535:.1f} LSB)",
                     f"{100 * cmp.fraction_within:.3f}",
                     "-" if r.povray_lsb is None else r.povray_lsb,
                     "pass" if r.passed else "FAIL", note])
    return _md_table(["case", "exercises", "class", "size",
                      "worst \\|Δ\\| (tracer vs POV-Ray)", "% px within 2/65535",
                      "POV-Ray re-render (LSB)", "status", "notes"], rows)


def _exclusions_table(results: list[CaseResult], m: dict[str, Case]) -> str:
    rows = [[f"`{r.name}`", m[r.name].excluded, r.excluded,
             ", ".join(f"{k}: {v}" for k, v in r.excluded_by.items() if v) or "-",
             r.contact, r.unjustified, f"{r.emulated.max * 65535:.1f}", m[r.name].excluded_why]
            for r in results if r.emulated is not None]
    return _md_table(["case", "excluded (manifest)", "excluded (measured)", "by contact kind",
                      "px with a contact", "differing px without one",
                      "emulated render: worst LSB", "why"], rows)


def _masked_table(results: list[CaseResult], m: dict[str, Case]) -> str:
    rows = [[f"`{r.name}`", f"`{m[r.name].mask}`", r.comparison.compared, r.oracle.compared,
             r.oracle_only, r.uncompared, f"{r.oracle.max * 65535:.1f}"]
            for r in results if r.oracle is not None]
    return _md_table(["case", "POV-Ray mask", "px vs POV-Ray", "px vs oracle",
                      "of which outside the mask", "px in neither", "worst vs oracle (LSB)"],
                     rows)


def write_report(results: list[CaseResult], root: Path = DEFAULT_ROOT,
                 seconds: float | None = None, out: Path | None = None) -> Path:
    """Write the golden documentation and ``root/thumbs/*.png``.

    The text is ``root/report.template.md`` with its tables filled from ``results``;
    it goes to ``out`` (default ``docs/golden.md`` next to ``root``).
    """
    m = {c.name: c for c in read_manifest(root).cases}
    out = out or root.parent / "docs" / "golden.md"
    thumbs = root / "thumbs"
    thumbs.mkdir(exist_ok=True)
    for name in THUMB_CASES:
        if name in m:
            c = m[name]
            ours = quantize(render(c.load(root), workers=1)[0]) / 65535.0
            write_thumbnail(thumbs / f"{name}.png", ours, read_png(c.paths(root)[1]))
    thumb_dir = os.path.relpath(thumbs, out.parent)
    text = safe_io.read_text(root / "report.template.md")
    for key, value in {
        "{{TABLE}}": _results_table(results, m),
        "{{EXCLUSIONS}}": _exclusions_table(results, m),
        "{{MASKED}}": _masked_table(results, m),
        "{{SECONDS}}": f"{seconds:.0f}" if seconds else "?",
        "{{SLACK}}": str(EXCLUDED_SLACK),
        "{{MIN_PERCENT}}": f"{MIN_COMPARED_FRACTION:.0%}",
        "{{THUMBS}}": "\n\n".join(
            f"**{n}** — {m[n].exercises}\n\n"
            f"![{n}: tracer | POV-Ray | difference]({thumb_dir}/{n}.png)"
            for n in THUMB_CASES if n in m),
    }.items():
        text = text.replace(key, value)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(out, lambda f: f.write(text), mode="w")
    return out
