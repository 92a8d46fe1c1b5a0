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
    the scene is in the exact subset (semantics §8): ``|Δ| ≤ 2/65535`` on ≥ 99.9 % of
    the pixels and ``≤ 1e-3`` on all (§10.1: shadow-cache pixels are the only known
    exception).
``exact-contact``
    exact, except for the pixels where POV-Ray's distance tolerances change the answer
    (§5, §10.2: shadow blockers and filters within 1e-3 of the shading point, of the
    previous crossing, or of the light are ignored; §7: hits closer than 1e-4 are
    ignored on every ray) — e.g. where shadow rays graze the intersection curve of two
    overlapping transparent spheres, or rays bounce into the hinge of two mirrors.
    Those pixels are found by rendering the scene a second time with the tolerances
    emulated (:class:`PovrayToleranceWorld`); the tracer must meet the exact criterion on
    all other pixels, and the emulating render must meet it on every pixel.
``masked``
    the scene uses the chapter's own model, exported with ``--approximate``; the
    same criterion applies on the pixels of a geometric mask where the two models
    agree (:func:`agreement_mask`), and the rest is not compared.
"""

from __future__ import annotations

import hashlib
import math
import os
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..compare import Comparison, compare
from ..image import quantize, read_png
from ..render import render, with_overrides
from ..scene import Scene, load_scene
from ..world import World
from .export import export_scene
from .run import povray_command, povray_version, render_sdl

#: The golden folder of a source checkout: <repo>/golden.
DEFAULT_ROOT = Path(__file__).resolve().parents[2] / "golden"

TOLERANCE_CLASSES = ("exact", "exact-contact", "masked")

#: POV-Ray's shadow rays ignore surfaces within this distance of the shading point,
#: of the previous surface crossed, and of the light (semantics §5, §10.2).
POV_SHADOW_TOLERANCE = 1.0e-3
#: POV-Ray ignores intersections closer than this on every ray (§7 MIN_ISECT_DEPTH).
POV_MIN_ISECT_DEPTH = 1.0e-4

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
    """Parse ``root/manifest.toml``."""
    data = tomllib.loads((root / "manifest.toml").read_text(encoding="utf-8"))
    cases = []
    known = set(Case.__dataclass_fields__)
    for i, raw in enumerate(data.get("case", [])):
        extra = set(raw) - known
        if extra:
            raise ValueError(f"manifest case[{i}]: unknown key(s) {', '.join(sorted(extra))}")
        c = Case(**raw)
        if c.tolerance not in TOLERANCE_CLASSES:
            raise ValueError(f"manifest case {c.name!r}: tolerance must be one of "
                             f"{', '.join(TOLERANCE_CLASSES)}")
        if c.tolerance == "masked" and c.mask not in MASKS:
            raise ValueError(f"manifest case {c.name!r}: mask must be one of {', '.join(MASKS)}")
        cases.append(c)
    return Manifest(data.get("povray_version", ""), cases)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    s = str(v).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


def write_manifest(m: Manifest, root: Path = DEFAULT_ROOT) -> None:
    """Write ``root/manifest.toml`` (keys in a fixed order)."""
    lines = [
        "# Golden images: POV-Ray 3.7 renders of golden/scenes/*.toml (issue #5).",
        "# Generated fields (pov, image, sha256, command, povray_*, notes) are rewritten by",
        "# `reference-tracer golden regenerate`; the others describe the case.",
        "",
        f"povray_version = {_toml_value(m.povray_version)}",
    ]
    for c in m.cases:
        lines += ["", "[[case]]"]
        for key in Case.__dataclass_fields__:
            v = getattr(c, key)
            if key == "mask" and not v:
                continue
            if key == "notes" and not v:
                continue
            lines.append(f"{key} = {_toml_value(v)}")
    (root / "manifest.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")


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
    """The world and, per pixel, the camera ray's refined first hit point, its normal
    facing the camera and its object (-1 on a miss; point and normal then 0)."""
    from ..camera import primary_rays

    im = scene.image
    o, d = primary_rays(scene.camera, im.width, im.height, np.arange(im.width * im.height))
    world = World(scene)
    hits = world.intersect(np.ascontiguousarray(o), d)
    p, n = np.array(np.broadcast_to(o, d.shape)), np.zeros_like(d)
    obj = np.full(d.shape[1], -1)
    p[:, hits.ray], n[:, hits.ray], obj[hits.ray] = hits.point, hits.facing, hits.obj
    return world, p, n, obj


def agreement_mask(scene: Scene, kind: str, margin_deg: float = 0.25) -> np.ndarray:
    """Pixels (H, W) where the chapter's model and POV-Ray's closest scene agree.

    Computed from the geometry of the camera rays' first hits; every mask requires
    a scene without reflection or transmission rays reaching the compared pixels
    (the primary hit must be opaque with ``kr = 0``).

    ``outside-spot-cones``
        the first hit lies outside every chapter-profile spotlight's cone by more than
        ``margin_deg`` (there both profiles are 0; inside, linear ≠ smoothstep).
    ``unlit``
        no light reaches the first hit (N·L ≤ 0 or an opaque blocker): only the ambient
        term, where attenuation models cannot differ.
    ``no-transparent-crossing``
        no shadow ray from the first hit crosses a closed transparent object (once per
        object, S, and once per surface, S², then agree).
    """
    from ..lights import SpotLight
    from ..rays import SHADOW_END, spawn

    im = scene.image
    world, p, n, obj = _primary_hits(scene)
    hit = obj >= 0
    ok = np.ones(obj.shape, dtype=bool)
    tab = world.table
    oi = np.where(hit, obj, 0)
    ok &= ~hit | ((tab.kr[oi] == 0) & (tab.kt[oi] == 0))
    if kind == "outside-spot-cones":
        for light in scene.lights:
            if isinstance(light, SpotLight) and light.profile == "chapter":
                v = p - light.position
                cos_a = np.sum(v * light.axis, axis=0) / np.linalg.norm(v, axis=0)
                limit = math.cos(math.radians(light.angle / 2.0 + margin_deg))
                ok &= ~hit | (cos_a < limit)
    elif kind in ("unlit", "no-transparent-crossing"):
        idx = np.flatnonzero(hit)
        ph, nh = p[:, idx], n[:, idx]
        lit = np.zeros(idx.size, dtype=bool)
        crossing = np.zeros(idx.size, dtype=bool)
        for light in scene.lights:
            for ill in light.illuminate(ph):
                # samples (k, M), shadow rays (R, k, M): layout of lights/base.py
                facing = (np.sum(nh[:, None, :] * ill.wi, axis=0) > 0) & (ill.factor > 0)
                if not ill.shadows:
                    lit |= facing.any(axis=0)
                for tg in ill.shadows:
                    m = ph.shape[1]
                    wi, t_max = tg.wi.reshape(3, -1), tg.t_max.reshape(-1)
                    at = np.arange(t_max.size) % m
                    face = np.broadcast_to(facing, tg.t_max.shape).reshape(-1)
                    o = spawn(ph[:, at], nh[:, at], wi)
                    tr = world.transmittance(o, wi, t_max * SHADOW_END, "surface")
                    lit |= (face & np.any(tr > 0, axis=0)).reshape(-1, m).any(axis=0)
                    for i in world.transparent:
                        if not tab.closed[i]:
                            continue
                        r = world.shapes[i].roots(o, wi)
                        cross = face & ((r > 0) & (r < t_max)).any(axis=0)
                        crossing |= cross.reshape(-1, m).any(axis=0)
        bad = lit if kind == "unlit" else crossing
        ok[idx[bad]] = False
    else:
        raise ValueError(f"unknown mask {kind!r}")
    return ok.reshape(im.height, im.width)


class PovrayToleranceWorld(World):
    """Ray queries with POV-Ray's distance tolerances (§5, §7, §10.2).

    Shadow rays skip every surface closer than :data:`POV_SHADOW_TOLERANCE` to their
    origin, to the previous surface they crossed (POV-Ray restarts the shadow ray at
    each crossing), or to the light; the nearest-hit query ignores roots below
    :data:`POV_MIN_ISECT_DEPTH`. Used only to find and explain the pixels of an
    ``exact-contact`` case (``render(scene, world=PovrayToleranceWorld)``); the
    tracer itself is exact.
    """

    def nearest(self, o, d):
        """Nearest hit ignoring roots closer than POV-Ray's MIN_ISECT_DEPTH (§7, §10.2)."""
        n = o.shape[1]
        t_best = np.full(n, np.inf)
        obj = np.full(n, -1, dtype=np.int64)
        for i, shape in enumerate(self.shapes):
            r = shape.roots(o, d)
            t = np.where(r >= POV_MIN_ISECT_DEPTH, r, np.inf).min(axis=0)
            closer = t < t_best
            t_best = np.where(closer, t, t_best)
            obj[closer] = i
        return t_best, obj

    def occluder_masks(self, p, centre, radius, own, front, along_shading=True):
        """No culling: POV-Ray's tolerances make the exact crossing rules inapplicable."""
        return [None] * len(self.shapes), None

    def transmittance(self, o, d, t_max, filter_mode, maybe=None):
        """Filters of the surfaces crossed, each more than 1e-3 past the last (§5)."""
        n = o.shape[1]
        ts, ids = [], []
        for i, shape in enumerate(self.shapes):
            r = shape.roots(o, d)
            ts.append(np.where(np.isfinite(r), r, np.inf))
            ids.append(np.full(r.shape, i))
        t = np.concatenate(ts, axis=0)
        obj = np.concatenate(ids, axis=0)
        order = np.argsort(t, axis=0, kind="stable")
        t = np.take_along_axis(t, order, axis=0)
        obj = np.take_along_axis(obj, order, axis=0)
        last = np.zeros(n)
        trans = np.ones((3, n))
        filt = np.where(self.table.kt[None, :] > 0, self.table.filter, 0.0)
        for k in range(t.shape[0]):
            take = (t[k] > last + POV_SHADOW_TOLERANCE) & (t[k] < t_max - POV_SHADOW_TOLERANCE)
            if take.any():
                trans[:, take] *= filt[:, obj[k, take]]
                last = np.where(take, t[k], last)
        return trans


# Check --------------------------------------------------------------------------------
@dataclass
class CaseResult:
    name: str
    pixels: int = 0
    comparison: Comparison | None = None
    emulated: Comparison | None = None  # exact-contact: POV-Ray's shadow tolerance emulated
    excluded: int = 0  # exact-contact: pixels the shadow tolerance changes
    raw: Comparison | None = None  # exact-contact: the tracer on every pixel, for the record
    povray_lsb: int | None = None  # worst |stored − re-rendered| in 16-bit steps
    problems: list[str] = field(default_factory=list)
    tracer_seconds: float = 0.0
    povray_seconds: float = 0.0

    @property
    def passed(self) -> bool:
        ok = not self.problems and self.comparison is not None and self.comparison.passed
        return ok and (self.emulated is None or self.emulated.passed)


def _read16(path: Path) -> np.ndarray:
    return np.rint(read_png(path) * 65535.0).astype(np.int64)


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
    if exp.sdl != pov.read_text(encoding="utf-8"):
        res.problems.append("exporter output differs from the stored .pov (stale golden)")
    stored = _read16(png)
    if povray:
        with tempfile.TemporaryDirectory(prefix="golden-") as tmp:
            out = Path(tmp) / "again.png"
            t0 = time.perf_counter()
            render_sdl(pov.read_text(encoding="utf-8"), out, c.width, c.height)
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
    mask = agreement_mask(scene, c.mask) if c.tolerance == "masked" else None
    if c.tolerance == "exact-contact":
        emu = quantize(render(scene, workers=1, world=PovrayToleranceWorld)[0]) / 65535.0
        res.emulated = compare(emu, stored / 65535.0)
        mask = np.abs(emu - ours).max(axis=2) <= 0.5 / 65535.0
        res.excluded = int(mask.size - np.count_nonzero(mask))
        res.raw = compare(ours, stored / 65535.0)
    res.comparison = compare(ours, stored / 65535.0, mask)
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
    return (f"{'case':<26} {'class':<7} {'pixels':>7} {'compared':>8} {'worst |d|':>10} "
            f"{'LSB16':>7} {'% <=2LSB':>9} {'POV re':>6}  status")


def _extra(r: CaseResult) -> str:
    if r.emulated is None:
        return ""
    return (f"  ({r.excluded} px changed by POV-Ray's 1e-3/1e-4 tolerances; emulated: "
            f"worst {r.emulated.max:.2e}, {100 * r.emulated.fraction_within:.3f} %)")


def format_row(c: Case, r: CaseResult) -> str:
    cmp = r.comparison
    if cmp is None:
        return f"{c.name:<26} {c.tolerance:<7} {r.pixels:>7} {'-':>8} {'-':>10} {'-':>7} " \
               f"{'-':>9} {'-':>6}  FAIL"
    pov = "-" if r.povray_lsb is None else f"{r.povray_lsb}"
    return (f"{c.name:<26} {c.tolerance:<7} {r.pixels:>7} {cmp.compared:>8} {cmp.max:>10.2e} "
            f"{cmp.max * 65535:>7.2f} {100 * cmp.fraction_within:>9.3f} {pov:>6}  "
            f"{'pass' if r.passed else 'FAIL'}{_extra(r)}")


# Report -------------------------------------------------------------------------------
#: Cases shown as thumbnails (tracer | POV-Ray | difference) in the README section.
THUMB_CASES = ("reference", "area_grid_10", "shadow_two", "mirrors_45", "prism_depth10",
               "torus_tangent")


def write_thumbnail(path: Path, ours: np.ndarray, pov: np.ndarray) -> None:
    """An 8-bit strip: tracer | POV-Ray (sRGB-encoded for display) | heat map of |Δ|."""
    import png

    from ..compare import heatmap
    from ..image import atomic_write, srgb_encode

    sheet = np.concatenate([srgb_encode(ours), srgb_encode(pov), heatmap(ours, pov)], axis=1)
    q = quantize(sheet, 8)
    h, w, _ = q.shape
    writer = png.Writer(w, h, bitdepth=8, greyscale=False)
    atomic_write(path, lambda fh: writer.write_array(fh, q.reshape(-1)))


def write_report(results: list[CaseResult], root: Path = DEFAULT_ROOT,
                 seconds: float | None = None) -> Path:
    """Write ``root/README_SECTION.md`` (table of every case) and ``root/thumbs/*.png``."""
    m = {c.name: c for c in read_manifest(root).cases}
    thumbs = root / "thumbs"
    thumbs.mkdir(exist_ok=True)
    for name in THUMB_CASES:
        if name in m:
            c = m[name]
            ours = quantize(render(c.load(root), workers=1)[0]) / 65535.0
            write_thumbnail(thumbs / f"{name}.png", ours, read_png(c.paths(root)[1]))
    rows = []
    for r in results:
        c, cmp = m[r.name], r.comparison
        if cmp is None:
            continue
        note = ""
        if c.tolerance == "masked":
            note = f"mask `{c.mask}`: {cmp.compared} of {r.pixels} px compared"
        elif r.emulated is not None:
            note = (f"{r.excluded} px changed by POV-Ray's 1e-3/1e-4 tolerances; with them "
                    f"emulated: worst {r.emulated.max:.2e} on all px; without excluding them: "
                    f"worst {r.raw.max:.2e}, {100 * r.raw.fraction_within:.3f} % within")
        rows.append(f"| `{c.name}` | {c.exercises} | {c.tolerance} | {c.width}x{c.height} | "
                    f"{cmp.max:.2e} ({cmp.max * 65535:.1f} LSB) | "
                    f"{100 * cmp.fraction_within:.3f} | "
                    f"{'-' if r.povray_lsb is None else r.povray_lsb} | "
                    f"{'pass' if r.passed else 'FAIL'} | {note} |")
    text = (root / "README_SECTION.template.md").read_text(encoding="utf-8")
    table = "\n".join([
        "| case | exercises | class | size | worst \\|Δ\\| (tracer vs POV-Ray) | % px within "
        "2/65535 | POV-Ray re-render (LSB) | status | notes |",
        "|---|---|---|---|---|---|---|---|---|", *rows])
    text = text.replace("{{TABLE}}", table)
    text = text.replace("{{SECONDS}}", f"{seconds:.0f}" if seconds else "?")
    text = text.replace("{{THUMBS}}", "\n\n".join(
        f"**{n}** — {m[n].exercises}\n\n"
        f"![{n}: tracer | POV-Ray | difference](golden/thumbs/{n}.png)"
        for n in THUMB_CASES if n in m))
    out = root / "README_SECTION.md"
    out.write_text(text, encoding="utf-8")
    return out
