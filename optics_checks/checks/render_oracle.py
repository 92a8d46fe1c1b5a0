"""Seeded random scenes against an independent oracle of the chapter's model.

Every other render check measures one rule on a hand-made scene; a rule that no scene
happens to exercise passes them all (the held-out mutation sets of docs/render-checks.md
found 5–7 such rules in every fresh 40). This check renders :data:`N_SCENES` small scenes
drawn from a seed, in which every image-changing field of docs/scene-format.md varies over
its range or is left out (so its documented default applies) and the rules meet in
combination: several ambient lights, highlights inside coloured shadows, partial ``kr``
and ``kt``, filtered refraction through nested solids, an open filtering pane, chapter and
POV-Ray spot cones, attenuation, grid area lights, the recursion limit, both depth and
filter conventions and ``min_weight``. Each judged pixel is compared with :class:`Oracle`,
a small vectorised evaluator of the model written from the docs alone (docs/scene-format.md
"How a pixel is computed", docs/chapter-formulas.md §§2–11, docs/povray-semantics.md §4 for
the POV-Ray spot and grid lights); it shares no code with any tracer.

Estimator rule: the oracle traces each pixel at its centre and at 24 sub-pixel points
(the 4 × 4 and 2 × 2 midpoints, the corners and the edge midpoints). A pixel is judged
only where all 25 take the same ray tree (the same object at every node, the same TIR,
children, lit, N·H > 0, spot-region and shadow-crossing decisions for every light point; a
grid light only where all its points see alike), and where the footprint is resolved: the
box-minus-centre differences extrapolated from the two midpoint rules (h² convergence),
E₄ = 16/15·(B₄ − C) and E₂ = 4/3·(B₂ − C), agree within :data:`RESOLVED` of the pixel's
largest. A centre sample and a box average then differ by at most max(|E₂|, |E₄|) +
|E₄ − E₂|, the allowance (as :func:`.render_grid_light.footprint_allowance` does with B₄).
A renderer of unit roundoff u moves each ray by some roundings of the scene's size, a
shift of about 64·u·max(W, H) of a pixel per generation; :func:`roundoff_allowance` adds
that shift times the value's largest change from centre to a footprint corner. Pass: every
judged pixel within :func:`._imaging.pixel_tolerance` plus both allowances. The oracle
traces :data:`N_PIXELS` pixels of each scene (:func:`chosen_pixels`).

Five class scenes (:func:`class_scenes`) follow the drawn ones, for classes of rule no
drawn scene reaches; four are built from a drawn scene: a transmitting object that no
camera ray meets (a generation without a transmitting hit), an index-matched block under
the POV-Ray depth convention (a generation of mixed levels), and every field at the lower
and at the upper end of its documented range (the protocol asks for an image of every
legal scene: a scene the implementation raises on instead of rendering fails the check,
named with the exception, and the other scenes are still judged); the fifth, by hand, a
pane of index ≠ 1 before a glass sphere and a flat mirror of kr = 1 under
``min_weight = 1``, lit by a POV-Ray spot of tightness 1 (:func:`pane_mirror_scene`).

Applies to chapter-model renderers (the reference, its float32 peer, the perturbed
controls). Skips where the adapter declares ``render_limits["chapter_shading"]``
(Mitsuba), and for POV-Ray through its exporter (docs/povray-semantics.md §8, the exact
subset): every scene draws fields with no exact POV-Ray form (the chapter's spot profile,
C_lin beside C_quad, plasticity < 1, glass with kr + kt ≠ 1, whose TIR weight POV-Ray
does not share, or a ``min_weight``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import SceneRefused, check, refused_part
from ..results import Outcome, combine
from ._imaging import REL_TOL, View, convention, pixel_tolerance, render_all
from .render_highlight import require_chapter_shading
from .render_image_output import scene_result
from .render_weights import per_channel

#: Scenes per run, their size and the seed of the first (fixed: the check is deterministic).
N_SCENES = 8
W, H = 40, 30
SEED = 23
#: Pixels the oracle traces per scene, and at most this many per object first met.
N_PIXELS, PER_OBJECT = 320, 32

#: Hits nearer than this to a ray's origin are the origin's own surface (scene sizes ~1).
T_MIN = 1e-6
#: Lights count where N·L̂ exceeds this (docs/scene-format.md, "How a pixel is computed").
MIN_COS_LIGHT = 1e-10
#: Sub-pixel points (x right, y down, in pixels from the centre): the centre first, then
#: the 4 × 4 midpoints (B₄), the 2 × 2 midpoints (B₂), the corners and the edge midpoints.
_K4 = (np.arange(4) + 0.5) / 4 - 0.5
_K2 = (np.arange(2) + 0.5) / 2 - 0.5
OFFSETS = np.array([[0.0, 0.0], *[[a, b] for b in _K4 for a in _K4],
                    *[[a, b] for b in _K2 for a in _K2],
                    [-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5],
                    [0.0, -0.5], [0.0, 0.5], [-0.5, 0.0], [0.5, 0.0]])
MID4, MID2, CORNERS = slice(1, 17), slice(17, 21), slice(21, 25)
#: Largest disagreement, relative, of the two extrapolated centre-to-box differences
#: (from B₂ and from B₄) in a pixel where the shading is resolved (h² convergence).
RESOLVED = 0.25

MATERIAL_DEFAULTS = scenes.MATERIAL_DEFAULTS
DEFAULT_MIN_WEIGHT = 0.5 / 65535.0


# ---------------------------------------------------------------------------------------
# The oracle: a scene dict (as written to the file) → pixel values and ray-tree signatures


@dataclass
class _Object:
    kind: str
    p: dict[str, np.ndarray]
    color: np.ndarray
    ka: float
    kd: float
    ks: float
    n: float
    plasticity: float
    kr: float
    kt: float
    ior: float

    @property
    def solid(self) -> bool:
        """A closed transparent solid: it refracts and enters the ray's media."""
        return self.kt > 0.0 and self.kind in ("sphere", "plane", "box")

    @property
    def filter(self) -> np.ndarray:
        # filter colour S = kt·P, docs/chapter-formulas.md §2
        return self.kt * self.color


@dataclass
class _Light:
    kind: str
    color: np.ndarray
    shadows: bool = True
    position: np.ndarray | None = None  # point, spot, the grid's centre
    travel: np.ndarray | None = None  # directional: the unit direction light travels
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    spot: dict[str, Any] = field(default_factory=dict)
    points: np.ndarray | None = None  # grid lights: the visibility points (K, 3)


def _material(table: dict[str, Any]) -> dict[str, Any]:
    return {k: table.get(k, v) for k, v in MATERIAL_DEFAULTS.items()}


def _objects(sc: dict[str, Any]) -> list[_Object]:
    out = []
    for entry in sc["objects"]:
        m = _material(sc["materials"][entry["material"]])
        p = {k: np.asarray(v, dtype=np.float64) for k, v in entry.items()
             if k not in ("shape", "material")}
        out.append(_Object(entry["shape"], p, np.asarray(m["color"], dtype=np.float64),
                           float(m["ka"]), float(m["kd"]), float(m["ks"]), float(m["n"]),
                           float(m["plasticity"]), float(m["kr"]), float(m["kt"]),
                           float(m["ior"])))
    return out


def _grid_points(centre: np.ndarray, a1: np.ndarray, a2: np.ndarray, grid) -> np.ndarray:
    """POV-Ray's area_light grid spanning the full axes, edges included (offset 0 when a
    side has one point), docs/povray-semantics.md §4."""
    n1, n2 = int(grid[0]), int(grid[1])
    u = np.arange(n1) / (n1 - 1) - 0.5 if n1 > 1 else np.zeros(1)
    v = np.arange(n2) / (n2 - 1) - 0.5 if n2 > 1 else np.zeros(1)
    return (centre + u[:, None, None] * a1 + v[None, :, None] * a2).reshape(-1, 3)


def _lights(sc: dict[str, Any]) -> tuple[np.ndarray, list[_Light]]:
    ambient = np.zeros(3)
    out = []
    for t in sc["lights"]:
        color = np.asarray(t.get("color", [1.0, 1.0, 1.0]), dtype=np.float64)
        kind = t["type"]
        if kind == "ambient":  # several ambient lights add, docs/scene-format.md
            ambient = ambient + color
            continue
        light = _Light(kind, color, bool(t.get("shadows", True)))
        light.attenuation = tuple(float(a) for a in t.get("attenuation", [1.0, 0.0, 0.0]))
        if kind == "directional":
            o = np.asarray(t["direction"], dtype=np.float64)
            light.travel = o / np.linalg.norm(o)
        elif kind in ("point", "spot"):
            light.position = np.asarray(t["position"], dtype=np.float64)
            if kind == "spot":
                axis = np.asarray(t["direction"], dtype=np.float64)
                light.spot = {"axis": axis / np.linalg.norm(axis),
                              "profile": t.get("profile", "chapter"),
                              **{k: float(t[k]) for k in ("angle", "c_max", "c_min", "radius",
                                                          "falloff", "tightness") if k in t}}
        elif kind == "window":
            light.position = np.asarray(t["center"], dtype=np.float64)
            light.points = _grid_points(light.position, np.asarray(t["axis1"], float),
                                        np.asarray(t["axis2"], float), t["grid"])
        elif kind == "tube":
            a, b = np.asarray(t["start"], float), np.asarray(t["end"], float)
            light.position = (a + b) / 2
            light.points = _grid_points(light.position, b - a, np.zeros(3), t["grid"])
        else:
            raise ValueError(f"the oracle has no {kind!r} light")
        out.append(light)
    return ambient, out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _roots(obj: _Object, o: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Ray parameters (M, 2) where rays o + t·d (unit d) meet ``obj`` (NaN: none)."""
    m = len(o)
    out = np.full((m, 2), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        if obj.kind == "sphere":
            oc = o - obj.p["center"]
            b = _dot(d, oc)
            disc = b * b - (_dot(oc, oc) - obj.p["radius"] ** 2)
            root = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
            out[:, 0], out[:, 1] = -b - root, -b + root
        elif obj.kind == "plane":
            nrm = obj.p["normal"] / np.linalg.norm(obj.p["normal"])
            out[:, 0] = _dot(obj.p.get("point", np.zeros(3)) - o, nrm) / _dot(d, nrm)
        elif obj.kind == "rectangle":
            c, e1, e2 = obj.p["corner"], obj.p["edge1"], obj.p["edge2"]
            nrm = np.cross(e1, e2)
            t = _dot(c - o, nrm) / _dot(d, nrm)
            q = o + t[:, None] * d - c
            g11, g12, g22 = e1 @ e1, e1 @ e2, e2 @ e2
            det = g11 * g22 - g12 * g12
            s = (_dot(q, e1) * g22 - _dot(q, e2) * g12) / det
            r = (_dot(q, e2) * g11 - _dot(q, e1) * g12) / det
            out[:, 0] = np.where((s >= 0) & (s <= 1) & (r >= 0) & (r <= 1), t, np.nan)
        elif obj.kind == "box":
            half = np.broadcast_to(obj.p["size"], (3,)) / 2.0
            lo = (obj.p["center"] - half - o) / d
            hi = (obj.p["center"] + half - o) / d
            # (elementwise over the three slabs: a reduction along a short axis is slow)
            a, b = np.minimum(lo, hi), np.maximum(lo, hi)
            near = np.maximum(np.maximum(a[:, 0], a[:, 1]), a[:, 2])
            far = np.minimum(np.minimum(b[:, 0], b[:, 1]), b[:, 2])
            ok = near <= far
            out[:, 0], out[:, 1] = np.where(ok, near, np.nan), np.where(ok, far, np.nan)
        else:
            raise ValueError(f"the oracle has no {obj.kind!r} shape")
    return out


def _normal(obj: _Object, p: np.ndarray) -> np.ndarray:
    """Outward unit normals (M, 3) of ``obj`` at points p (the solid side is inside)."""
    if obj.kind == "sphere":
        v = p - obj.p["center"]
        return v / np.linalg.norm(v, axis=1, keepdims=True)
    if obj.kind == "box":
        half = np.broadcast_to(obj.p["size"], (3,)) / 2.0
        q = (p - obj.p["center"]) / half
        axis = np.argmax(np.abs(q), axis=1)
        nrm = np.zeros_like(p)
        nrm[np.arange(len(p)), axis] = np.sign(q[np.arange(len(p)), axis])
        return nrm
    if obj.kind == "plane":
        nrm = obj.p["normal"] / np.linalg.norm(obj.p["normal"])
    else:
        nrm = np.cross(obj.p["edge1"], obj.p["edge2"])
        nrm = nrm / np.linalg.norm(nrm)
    return np.broadcast_to(nrm, p.shape)


class Oracle:
    """The chapter's model of one scene dict (docs/scene-format.md, "How a pixel is
    computed"); :meth:`trace` shades rays and records each one's discrete decisions."""

    def __init__(self, sc: dict[str, Any]):
        self.sc = sc
        self.objects = _objects(sc)
        self.ambient, self.lights = _lights(sc)
        img = sc.get("image", {})
        self.background = np.asarray(img.get("background", [0.0, 0.0, 0.0]), dtype=np.float64)
        self.max_depth = int(img.get("max_depth", 5))
        self.povray_depth = img.get("depth_convention", "chapter") == "povray"
        self.min_weight = float(img.get("min_weight", DEFAULT_MIN_WEIGHT))
        self.surface_filter = sc.get("shading", {}).get("filter", "object") == "surface"

    # -- geometry --------------------------------------------------------------------------
    def nearest(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit beyond :data:`T_MIN`: distances (M,) (inf: none) and objects (M,)."""
        best, which = np.full(len(o), np.inf), np.full(len(o), -1)
        for k, obj in enumerate(self.objects):
            r = _roots(obj, o, d)
            r = np.where(r > T_MIN, r, np.inf)
            r = np.minimum(r[:, 0], r[:, 1])
            closer = r < best
            best, which = np.where(closer, r, best), np.where(closer, k, which)
        return best, which

    def transmittance(self, p: np.ndarray, to: np.ndarray, dist: np.ndarray,
                      sig: list[np.ndarray]) -> np.ndarray:
        """Shadow-ray filter (M, 3) from points p along unit ``to`` up to ``dist``:
        docs/chapter-formulas.md §2 (opaque → 0; each transparent object crossed filters by
        S once, or once per crossing under ``filter = "surface"``)."""
        return self.transmittances(p, to[None], dist[None], sig)[0]

    def transmittances(self, p: np.ndarray, to: np.ndarray, dist: np.ndarray,
                       sig: list[np.ndarray]) -> np.ndarray:
        """:meth:`transmittance` toward K targets at once: ``to`` (K, M, 3), ``dist`` (K, M)
        → (K, M, 3), one batch of K·M shadow rays; the crossings are recorded target by
        target, object by object."""
        k_n, m = dist.shape
        pk = np.broadcast_to(p, (k_n, m, 3)).reshape(-1, 3)
        tk, dk = to.reshape(-1, 3), dist.reshape(-1)
        v = np.ones((k_n * m, 3))
        counts = []
        for obj in self.objects:
            r = _roots(obj, pk, tk)
            ahead = (r > T_MIN) & (r < dk[:, None])
            crossings = ahead[:, 0].astype(np.int64) + ahead[:, 1]
            counts.append(crossings.reshape(k_n, m))
            if obj.kt == 0.0:
                v = np.where(crossings[:, None] > 0, 0.0, v)
            elif self.surface_filter:
                v = v * obj.filter ** crossings[:, None]
            else:
                v = np.where(crossings[:, None] > 0, v * obj.filter, v)
        sig.extend(c[q] for q in range(k_n) for c in counts)
        return v.reshape(k_n, m, 3)

    # -- lights ---------------------------------------------------------------------------
    def _factor(self, light: _Light, p: np.ndarray, sig: list[np.ndarray]
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """L̂ (M, 3), distance (M,) and the scalar factor (M,): attenuation × spot profile."""
        if light.kind == "directional":
            # docs/chapter-formulas.md §5: L̂ = −ô, no attenuation, t_max = ∞
            return np.broadcast_to(-light.travel, p.shape), np.full(len(p), np.inf), \
                np.ones(len(p))
        to = light.position - p
        dist = np.linalg.norm(to, axis=1)
        l_hat = to / dist[:, None]
        c0, c1, c2 = light.attenuation
        # A = 1/(C_const + C_lin d + C_quad d²), docs/chapter-formulas.md §6
        f = 1.0 / (c0 + c1 * dist + c2 * dist * dist)
        if light.kind == "spot":
            s = light.spot
            cos_a = _dot(-l_hat, s["axis"])
            if s["profile"] == "chapter":
                # C = C_max − (C_max − C_min)(1 − cos α)/(1 − cos(θ/2)) inside the cone,
                # docs/chapter-formulas.md §8
                half = math.cos(math.radians(s["angle"]) / 2.0)
                c_max, c_min = s.get("c_max", 1.0), s.get("c_min", 0.0)
                inside = cos_a >= half
                prof = np.where(inside, c_max - (c_max - c_min) * (1 - cos_a) / (1 - half), 0.0)
                sig.append(inside.astype(int))
            else:
                # cos^tightness × smoothstep(cos falloff, cos radius, cos θ),
                # docs/povray-semantics.md §4
                hi = math.cos(math.radians(s.get("radius", 30.0)))
                lo = math.cos(math.radians(s.get("falloff", 45.0)))
                a = np.where(cos_a > 0, np.abs(cos_a) ** s.get("tightness", 0.0), 0.0)
                band = (hi > 0) & (cos_a < hi)
                with np.errstate(invalid="ignore", divide="ignore"):
                    x = np.clip((cos_a - lo) / (hi - lo), 0.0, 1.0)
                smooth = np.where(cos_a < lo, 0.0, (3 - 2 * x) * x * x)
                prof = np.where(band, a * smooth, a)
                sig.append((cos_a > 0).astype(int) + 2 * band + 4 * (cos_a < lo))
            f = f * prof
        return l_hat, dist, f

    def direct(self, p: np.ndarray, nf: np.ndarray, e: np.ndarray, obj: list[_Object],
               idx: np.ndarray, sig: list[np.ndarray]) -> np.ndarray:
        """Ambient + Σ lights F·[S_d max(0, N·L̂) + S_s max(0, N·H)^n] (M, 3),
        docs/chapter-formulas.md §3, with N facing the ray (nf) and E toward the eye."""
        table = np.array([[*o.color, o.ka, o.kd, o.ks, o.n, o.plasticity] for o in obj])
        mat = table[np.maximum(idx, 0)]
        color, ka, kd, ks, shin, plast = (mat[:, :3], mat[:, 3:4], mat[:, 4:5], mat[:, 5:6],
                                          mat[:, 6], mat[:, 7:8])
        s_d = kd * color
        s_s = ks * (plast + (1 - plast) * color)  # docs/chapter-formulas.md §3
        out = ka * color * self.ambient
        for light in self.lights:
            l_hat, dist, f = self._factor(light, p, sig)
            n_l = _dot(nf, l_hat)
            lit = (n_l > MIN_COS_LIGHT) & (f > 0)
            sig.append(lit.astype(int))
            h = e + l_hat
            h = h / np.linalg.norm(h, axis=1, keepdims=True)  # docs/chapter-formulas.md §3
            n_h = _dot(nf, h)
            sig.append((n_h > 0).astype(int))
            spec = np.where(n_h > 0, np.maximum(n_h, 0.0) ** shin, 0.0)
            vis = np.ones((len(p), 3))
            if light.shadows:
                if light.points is None:
                    vis = self.transmittance(p, l_hat, dist, sig)
                else:
                    # grid lights: shaded from the centre × the grid's weighted visibility;
                    # judged only where every grid point sees alike, so V is that value (a
                    # ray whose points disagree records its own index: its pixel's
                    # sub-samples then differ, and the pixel is not judged)
                    to = light.points[:, None, :] - p[None]
                    dq = np.linalg.norm(to, axis=2)
                    views = self.transmittances(p, to / dq[..., None], dq, sig)
                    vis = views[0]
                    alike = np.all(views == vis, axis=(0, 2))
                    sig.append(np.where(alike, 0, np.arange(1, len(p) + 1)))
            weight = np.where(lit, f, 0.0)[:, None] * vis
            out = out + light.color * weight * (s_d * n_l[:, None] + s_s * spec[:, None])
        return out

    # -- the ray tree ---------------------------------------------------------------------
    def trace(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
        """Pixel values (M, 3) of camera rays o + t·d and the list of their discrete
        decisions (each (M,) int, −9 where a ray tree has no such node), in a fixed order."""
        m = len(o)
        self._m = m
        sig: list[np.ndarray] = []
        out = np.zeros((m, 3))
        # media: the order each closed transparent solid was entered in (0: not inside)
        inside = np.zeros((m, len(self.objects)), dtype=int)
        self._shade(np.arange(m), o, d, np.ones((m, 3)), np.ones(m, dtype=int), inside, sig,
                    out)
        return out, sig

    def _record(self, sig: list[np.ndarray], ids: np.ndarray, local: list[np.ndarray]) -> None:
        """Append one (M,) code of the decisions ``local`` of rays ``ids`` (−9 elsewhere):
        a polynomial hash, equal codes for equal decisions (wrapping int64 arithmetic)."""
        code = np.zeros(len(ids), dtype=np.int64)
        for a in local:
            code = code * np.int64(1_000_003) + a.astype(np.int64)
        full = np.full(self._m, -9, dtype=np.int64)
        full[ids] = code
        sig.append(full)

    def _shade(self, ids, o, d, w, level, inside, sig, out) -> None:
        """Add the shading of rays ``ids`` (their o, d, weight, level, media) to ``out``."""
        if ids.size == 0:
            sig.append(np.full(self._m, -9, dtype=np.int64))
            return
        t, idx = self.nearest(o, d)
        self._record(sig, ids, [idx])
        hit = idx >= 0
        np.add.at(out, ids[~hit], w[~hit] * self.background)
        if not hit.any():
            return
        h = np.flatnonzero(hit)
        ids, o, d, w, level, inside, t, idx = (ids[h], o[h], d[h], w[h], level[h], inside[h],
                                               t[h], idx[h])
        p = o + t[:, None] * d
        nrm = np.zeros_like(p)
        for k, obj in enumerate(self.objects):
            sel = idx == k
            if sel.any():
                nrm[sel] = _normal(obj, p[sel])
        front = _dot(d, nrm) < 0.0  # entering the solid side
        nf = np.where(front[:, None], nrm, -nrm)  # N facing the incoming ray
        e = -d
        hit_sig: list[np.ndarray] = []
        np.add.at(out, ids, w * self.direct(p, nf, e, self.objects, idx, hit_sig))
        kr = np.array([ob.kr for ob in self.objects])[idx]
        kt = np.array([ob.kt for ob in self.objects])[idx]
        recurse = level < self.max_depth
        # refraction with the media on both sides, docs/chapter-formulas.md §11
        ior = np.array([ob.ior for ob in self.objects])
        solid = np.array([ob.solid for ob in self.objects])[idx]
        order = inside.max(axis=1)

        def innermost(ins):
            top = np.argmax(ins, axis=1)
            return np.where(ins.max(axis=1) > 0, ior[top], 1.0)

        entering = recurse & (kt > 0) & solid & front
        leaving = recurse & (kt > 0) & solid & ~front
        new_inside = inside.copy()
        rows = np.flatnonzero(entering)
        new_inside[rows, idx[rows]] = order[rows] + 1
        rows = np.flatnonzero(leaving)
        new_inside[rows, idx[rows]] = 0
        n1 = np.where(leaving, ior[idx], innermost(inside))
        n2 = np.where(entering, ior[idx], innermost(new_inside))
        eta = np.where(solid, n1 / n2, 1.0)
        cos1 = _dot(e, nf)
        k = 1.0 - eta * eta * (1.0 - cos1 * cos1)
        matched = eta == 1.0
        transmits = recurse & (kt > 0)
        tir = transmits & ~matched & (k < 0.0)
        # T = n v + [n (E·N) − √(1 − n²(1 − (E·N)²))] N, docs/chapter-formulas.md §11
        t_dir = eta[:, None] * d + (eta * cos1 - np.sqrt(np.maximum(k, 0.0)))[:, None] * nf
        t_dir = np.where(matched[:, None], d, t_dir)
        filt = np.array([ob.filter for ob in self.objects])[idx]
        if not self.surface_filter:  # object mode: a closed solid filters on entering only
            filt = np.where((solid & ~front)[:, None], 1.0, filt)
        wt = w * filt
        keep_t = transmits & ~tir & (wt.max(axis=1) >= self.min_weight)
        # the transmitted share goes to the reflected ray under TIR, docs/scene-format.md
        wr = w * np.where(recurse, kr + np.where(tir, kt, 0.0), 0.0)[:, None]
        keep_r = (wr.max(axis=1) > 0) & (wr.max(axis=1) >= self.min_weight)
        hit_sig += [tir.astype(int), keep_t.astype(int), keep_r.astype(int)]
        self._record(sig, ids, hit_sig)
        # R = v − 2(v·N)N, docs/chapter-formulas.md §11
        r_dir = d - 2.0 * _dot(d, nf)[:, None] * nf
        r = np.flatnonzero(keep_r)
        self._shade(ids[r], p[r], r_dir[r], wr[r], level[r] + 1, inside[r], sig, out)
        t_level = level + np.where(self.povray_depth & matched, 0, 1)
        q = np.flatnonzero(keep_t)
        self._shade(ids[q], p[q], t_dir[q], wt[q], t_level[q],
                    np.where(solid[q, None], new_inside[q], inside[q]), sig, out)


# ---------------------------------------------------------------------------------------
# Scenes from a seed


def _maybe(rng: np.random.Generator, table: dict[str, Any], key: str, value: Any,
           p_leave: float = 0.4) -> None:
    """Write ``key`` unless the draw leaves it out (its documented default applies)."""
    if rng.random() >= p_leave:
        table[key] = value


def _colour(rng: np.random.Generator, lo: float = 0.2, hi: float = 1.0) -> list[float]:
    return [round(float(x), 4) for x in rng.uniform(lo, hi, 3)]


def _mat(rng: np.random.Generator, **fixed: Any) -> dict[str, Any]:
    """A material with each field drawn over its range or left out."""
    m: dict[str, Any] = {}
    _maybe(rng, m, "color", _colour(rng))
    _maybe(rng, m, "ka", round(float(rng.uniform(0.0, 0.4)), 4))
    _maybe(rng, m, "kd", round(float(rng.uniform(0.1, 0.9)), 4))
    _maybe(rng, m, "ks", round(float(rng.uniform(0.0, 0.9)), 4))
    _maybe(rng, m, "n", round(float(rng.uniform(2.0, 120.0)), 3))
    _maybe(rng, m, "plasticity", round(float(rng.uniform(0.0, 1.0)), 4))
    m.update(fixed)
    return m


def _spheres(rng: np.random.Generator, count: int, box: tuple[np.ndarray, np.ndarray]
             ) -> list[tuple[np.ndarray, float]]:
    """``count`` spheres over the floor, apart from each other, from the floor and from
    ``box`` (centre, size): no two solids touch or overlap."""
    out: list[tuple[np.ndarray, float]] = []
    bc, bs = box
    while len(out) < count:
        r = float(rng.uniform(0.45, 1.0))
        c = np.array([*rng.uniform(-3.0, 3.0, 2), r + rng.uniform(0.1, 0.8)])
        gap = np.linalg.norm(np.maximum(np.abs(c - bc) - bs / 2, 0.0))  # to the box
        if gap > r + 0.15 and all(np.linalg.norm(c - c2) > r + r2 + 0.15 for c2, r2 in out):
            out.append((np.round(c, 4), round(r, 4)))
    return out


#: The two lights besides the ambient ones in scene k (k mod 8): each kind in 2–3 scenes.
LIGHT_SETS = (("spot:chapter", "window"), ("directional", "point"), ("spot:povray", "tube"),
              ("point", "window"), ("directional", "spot:povray"), ("spot:chapter", "tube"),
              ("spot:povray", "window"), ("point", "tube"))


def random_scene(seed: int, filter_convention: str | None = None, variant: int = 0,
                 groups: tuple[int, ...] | None = None) -> dict[str, Any]:
    """One small scene drawn from ``seed``: a floor and some of five object groups (matte
    sphere; mirror sphere; glass sphere with a nested sphere; glass box with a nested box;
    a filtering pane), always a transparent one; one or two ambient lights and two of a
    directional, a point, a spot and a grid light (:data:`LIGHT_SETS` by ``variant``);
    the image, camera and shading fields drawn or left out. ``filter_convention`` fixes
    ``[shading] filter`` (else it is drawn); ``groups`` (indices into the five) fixes the
    groups kept, after the same draws."""
    rng = np.random.default_rng(seed)
    az, el, dist = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, 0.95), rng.uniform(4.5, 6.0)
    cam: dict[str, Any] = {
        "position": [round(float(x), 4) for x in
                     dist * np.array([math.cos(az) * math.cos(el), math.sin(az) * math.cos(el),
                                      math.sin(el)])],
        "look_at": [round(float(x), 4) for x in (*rng.uniform(-0.4, 0.4, 2),
                                                 rng.uniform(0.3, 0.9))]}
    _maybe(rng, cam, "up", [round(float(x), 4) for x in (*rng.uniform(-0.2, 0.2, 2), 1.0)])
    _maybe(rng, cam, "fov", round(float(rng.uniform(40.0, 70.0)), 3))
    img: dict[str, Any] = {"width": W, "height": H}
    _maybe(rng, img, "background", _colour(rng, 0.0, 0.5))
    _maybe(rng, img, "max_depth", int(rng.integers(1, 5)))
    _maybe(rng, img, "depth_convention", str(rng.choice(["chapter", "povray"])))
    _maybe(rng, img, "min_weight", float(rng.choice([0.0, 0.02, 0.06])), 0.5)
    conv = filter_convention or str(rng.choice(["object", "surface"]))

    slab_size = np.round(rng.uniform([2.0, 2.0, 0.4], [3.0, 3.0, 0.9]), 4)
    slab_c = np.round(np.array([*rng.uniform(-0.5, 0.5, 2),
                                slab_size[2] / 2 + rng.uniform(0.1, 0.6)]), 4)
    core_size = np.round(slab_size * rng.uniform(0.3, 0.6, 3), 4)
    core_c = np.round(slab_c + (slab_size - core_size) / 2 * rng.uniform(-0.5, 0.5, 3), 4)
    (c_m, r_m), (c_r, r_r), (c_g, r_g) = _spheres(rng, 3, (slab_c, slab_size))
    inner_r = round(r_g * float(rng.uniform(0.35, 0.55)), 4)
    off = rng.normal(size=3)
    inner_c = np.round(c_g + off / np.linalg.norm(off) * (r_g - inner_r) * 0.4, 4)
    mats = {
        "floor": _mat(rng, kr=round(float(rng.uniform(0.0, 0.4)), 4) * (rng.random() < 0.5)),
        "matte": _mat(rng),
        "mirror": _mat(rng, kr=round(float(rng.uniform(0.3, 0.95)), 4)),
        "glass": _mat(rng, kt=round(float(rng.uniform(0.3, 0.95)), 4),
                      ior=round(float(rng.uniform(1.05, 1.6)), 4),
                      kr=round(float(rng.uniform(0.0, 0.4)), 4)),
        "slab": _mat(rng, kt=round(float(rng.uniform(0.3, 0.95)), 4),
                     ior=round(float(rng.uniform(1.05, 1.9)), 4),
                     kr=round(float(rng.uniform(0.0, 0.3)), 4) * (rng.random() < 0.5)),
        "block": _mat(rng, kt=round(float(rng.uniform(0.3, 0.95)), 4),
                      ior=round(float(rng.uniform(1.0, 2.2)), 4)),
        "core": _mat(rng, kt=round(float(rng.uniform(0.3, 0.95)), 4),
                     ior=round(float(rng.uniform(1.0, 2.2)), 4)),
        "tint": _mat(rng, kt=round(float(rng.uniform(0.3, 0.95)), 4)),
    }
    if rng.random() < 0.3:  # an index-matched core: no refraction, no level (povray depth)
        mats["core"]["ior"] = mats["glass"]["ior"]
    if rng.random() < 0.3:
        mats["block"]["ior"] = mats["slab"]["ior"]
    pane_z = round(float(rng.uniform(2.3, 3.2)), 4)
    pc = rng.uniform(-1.5, 1.5, 2)
    objs = [
        {"shape": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0],
         "material": "floor"},
        {"shape": "sphere", "center": c_m.tolist(), "radius": r_m, "material": "matte"},
        {"shape": "sphere", "center": c_r.tolist(), "radius": r_r, "material": "mirror"},
        {"shape": "sphere", "center": c_g.tolist(), "radius": r_g, "material": "glass"},
        {"shape": "sphere", "center": inner_c.tolist(), "radius": inner_r, "material": "core"},
        {"shape": "box", "center": slab_c.tolist(), "size": slab_size.tolist(),
         "material": "slab"},
        {"shape": "box", "center": core_c.tolist(), "size": core_size.tolist(),
         "material": "block"},
        {"shape": "rectangle", "corner": [round(float(pc[0]), 4), round(float(pc[1]), 4), pane_z],
         "edge1": [1.6, 0.3, 0.0], "edge2": [-0.2, 1.4, 0.0], "material": "tint"},
    ]
    lights: list[dict[str, Any]] = []
    for _ in range(int(rng.integers(1, 3))):
        amb = {"type": "ambient"}
        _maybe(rng, amb, "color", _colour(rng, 0.05, 0.35))
        lights.append(amb)

    def above(lo: float, hi: float) -> list[float]:
        return [round(float(x), 4) for x in (*rng.uniform(-3.0, 3.0, 2), rng.uniform(lo, hi))]

    def light(kind: str, **fields: Any) -> dict[str, Any]:
        t: dict[str, Any] = {"type": kind, **fields}
        _maybe(rng, t, "color", _colour(rng, 0.15, 0.6))
        _maybe(rng, t, "shadows", bool(rng.random() < 0.8))
        return t

    def attenuation(t: dict[str, Any]) -> dict[str, Any]:
        _maybe(rng, t, "attenuation", [round(float(x), 4) for x in
                                       (rng.uniform(0.3, 1.5), rng.uniform(0, 0.2),
                                        rng.uniform(0, 0.05))])
        return t

    travel = np.array([*rng.uniform(-0.8, 0.8, 2), -1.0])
    lights.append(light("directional", direction=[round(float(x), 4) for x in travel]))
    lights.append(attenuation(light("point", position=above(3.5, 6.0))))
    target = np.array([*rng.uniform(-1.0, 1.0, 2), 0.0])
    chosen = LIGHT_SETS[variant % len(LIGHT_SETS)]
    spot = "povray" if "spot:povray" in chosen else "chapter"
    area = "window" if "window" in chosen else "tube"
    pos = np.array(above(4.0, 6.0))
    t = light("spot", position=pos.tolist(), direction=[round(float(x), 4) for x in target - pos])
    if spot == "chapter":
        t["angle"] = round(float(rng.uniform(40.0, 120.0)), 3)
        _maybe(rng, t, "profile", "chapter")
        _maybe(rng, t, "c_max", round(float(rng.uniform(0.6, 1.0)), 4))
        _maybe(rng, t, "c_min", round(float(rng.uniform(0.0, 0.5)), 4))
    else:
        t["profile"] = "povray"
        radius = float(rng.uniform(10.0, 35.0))
        _maybe(rng, t, "radius", round(radius, 3), 0.25)
        inner = t.get("radius", 30.0)  # falloff ≥ radius, docs/povray-semantics.md §4
        _maybe(rng, t, "falloff", round(inner + float(rng.uniform(5.0, 25.0)), 3))
        _maybe(rng, t, "tightness", round(float(rng.uniform(0.0, 12.0)), 3))
    lights.append(attenuation(t))
    if area == "window":
        grid = [int(rng.integers(2, 4)), int(rng.integers(1, 3))]
        if variant == 3:  # 1 × n: one point across axis1, docs/povray-semantics.md §4
            grid = [1, grid[0]]
        a1 = [round(float(rng.uniform(0.2, 0.5)), 4), 0.0, round(float(rng.uniform(-.05, .05)), 4)]
        a2 = [0.0, round(float(rng.uniform(0.2, 0.4)), 4), round(float(rng.uniform(0.0, 0.1)), 4)]
        lights.append(attenuation(light("window", center=above(4.0, 6.0), axis1=a1, axis2=a2,
                                        strategy="grid", grid=grid)))
    else:
        a = np.array(above(4.0, 6.0))
        lights.append(attenuation(light("tube", start=a.tolist(),
                                        end=[round(float(x), 4) for x in a + [0.2, -0.25, 0.1]],
                                        strategy="grid", grid=[int(rng.integers(2, 5)), 1])))
    # A small scene: the floor and some of the object groups (always a transparent one),
    # the ambient lights and the two of :data:`LIGHT_SETS`, so most footprints are smooth
    chosen_groups = groups
    groups = [("matte",), ("mirror",), ("glass", "core"), ("slab", "block"), ("tint",)]
    keep = {g for g in groups if rng.random() < 0.5}
    if not keep & {groups[2], groups[3]}:
        keep.add(groups[2 + int(rng.integers(0, 2))])
    if chosen_groups is not None:
        keep = {groups[k] for k in chosen_groups}
    kept = {"floor", *(m for g in keep for m in g)}
    objs = [o for o in objs if o["material"] in kept]
    kinds = {c.split(":")[0] for c in chosen}
    lights = [t for t in lights if t["type"] == "ambient" or t["type"] in kinds]
    return {"camera": cam, "image": img, "shading": {"filter": conv},
            "materials": {k: v for k, v in mats.items() if k in kept},
            "objects": objs, "lights": lights}


#: The four class scenes beside the drawn ones (:func:`class_scenes`): their sizes and the
#: pixels the oracle traces in the unseen-glass scene (every pixel of the others).
W_CLASS, H_CLASS, N_CLASS_PIXELS = 24, 18, 200
W_BOUND, H_BOUND = 16, 12


def _eye_basis(sc: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    eye = np.asarray(sc["camera"]["position"], dtype=np.float64)
    fwd = np.asarray(sc["camera"]["look_at"], dtype=np.float64) - eye
    return eye, fwd / np.linalg.norm(fwd)


def unseen_glass_scene(seed: int, filter_convention: str | None = None) -> dict[str, Any]:
    """A drawn scene with the matte and mirror spheres and the filtering pane only, the pane
    moved behind the camera (every corner behind the eye's plane): the scene has a
    transmitting object that no camera ray meets, so the first generation of rays holds
    no transmitting hit (``max_depth = 3``: the generations after it exist). Only mirror
    rays and shadow rays reach the pane; the floor and the matte sphere take no reflected
    ray when their kr is 0 (docs/scene-format.md, "How a pixel is computed")."""
    sc = random_scene(seed, filter_convention, 1, groups=(0, 1, 4))
    sc["image"].update(width=W_CLASS, height=H_CLASS, max_depth=3)
    eye, fwd = _eye_basis(sc)
    pane = next(o for o in sc["objects"] if o["material"] == "tint")
    middle = eye - 1.8 * fwd + np.array([0.0, 0.0, 0.4])
    half = 0.5 * (np.asarray(pane["edge1"]) + np.asarray(pane["edge2"]))
    pane["corner"] = [round(float(x), 4) for x in middle - half]
    return sc


def matched_depth_scene(seed: int, filter_convention: str | None = None) -> dict[str, Any]:
    """The glass box with an index-matched box inside, seen close up from above (a
    directional and a point light) under
    ``depth_convention = "povray"`` with ``max_depth = 3``: a ray crossing the matched box
    costs no level, so one generation holds rays of different levels, and those below the
    limit still recurse while others stop (docs/scene-format.md, ``[image]``)."""
    sc = random_scene(seed, filter_convention, 1, groups=(3,))
    sc["image"].update(width=W_CLASS, height=H_CLASS, max_depth=3,
                       depth_convention="povray")
    sc["image"].pop("min_weight", None)
    sc["materials"]["block"]["ior"] = sc["materials"]["slab"]["ior"]
    slab = next(o for o in sc["objects"] if o["material"] == "slab")
    centre, size = np.asarray(slab["center"]), np.asarray(slab["size"])
    sc["camera"] = {"position": [round(float(x), 4) for x in
                                 centre + size.max() * np.array([0.15, -0.25, 1.6])],
                    "look_at": [round(float(x), 4) for x in centre],
                    "up": [0.0, 1.0, 0.0], "fov": 45.0}
    return sc


#: Each field at the ends of its documented range (docs/hostile-input.md, "Documented
#: limits"): a legal scene the reader must accept and the renderer must render. The low
#: scene takes every lower end, the high scene every upper end, where the oracle can
#: still tell the pixels apart (the fov ends, 0.001° and 179°, flatten the view or
#: stretch its edges; they are the camera's, not the shading's, and are left out).
BOUNDARY = {
    "low": {"material": {"ka": 0.0, "ks": 0.0, "n": 1e-30, "plasticity": 0.0, "kr": 0.0},
            "glass": {"ior": 1e-3, "kt": 1.0, "color": [1.0, 1.0, 1.0]},
            "attenuation": [1.0, 1e-12, 1e-12],
            "chapter": {"angle": 1e-3, "c_max": 0.0, "c_min": 0.0},
            "povray": {"radius": 0.0, "falloff": 0.0, "tightness": 0.0},
            "image": {"max_depth": 1, "min_weight": 0.0}},
    "high": {"material": {"ks": 1e6, "n": 1e6, "plasticity": 1.0, "kr": 1.0},
             "glass": {"ior": 1e3, "kt": 1.0, "color": [1.0, 1.0, 1.0]},
             "attenuation": [1e12, 1e12, 1e12],
             "chapter": {"angle": 180.0, "c_max": 1.0, "c_min": 1.0},
             "povray": {"radius": 90.0, "falloff": 90.0, "tightness": 1e6},
             "image": {"min_weight": 1.0}},
}


def boundary_scene(seed: int, end: str, filter_convention: str | None = None
                   ) -> dict[str, Any]:
    """A drawn scene (every object group) with each field at one end of its documented
    range (:data:`BOUNDARY`), and both spot profiles: the render protocol asks for an
    image of every legal scene, so a reader that rejects a legal extreme fails here."""
    b = BOUNDARY[end]
    sc = random_scene(seed, filter_convention, 0, groups=(0, 1, 2, 3, 4))
    sc["image"].update(width=W_BOUND, height=H_BOUND, **b["image"])
    for m in sc["materials"].values():
        if m.get("kt", 0.0) > 0.0:
            m.update(b["glass"])
        else:
            m.update(b["material"])
    spots = []
    for t in sc["lights"]:
        if t["type"] in ("point", "spot", "tube", "window"):
            t["attenuation"] = list(b["attenuation"])
        if t["type"] == "spot":
            for k in ("angle", "c_max", "c_min", "radius", "falloff", "tightness"):
                t.pop(k, None)
            t.update(profile="chapter", **b["chapter"])
            spots.append({k: v for k, v in t.items() if k not in b["chapter"]}
                         | {"profile": "povray", **b["povray"]})
    sc["lights"] += spots
    return sc


def pane_mirror_scene(filter_convention: str | None = None) -> dict[str, Any]:
    """A clear pane of index 1.4 (an open shape: it changes no medium, so a ray crosses it
    unbent, and the glass sphere behind it refracts from n = 1, docs/scene-format.md
    "How a pixel is computed") in front of a clear glass sphere, and a flat mirror of
    kr = 1 seen whole, beside a matte sphere, under ``min_weight = 1``: every reflected
    and transmitted weight is exactly 1, the threshold, and is traced (a weight is
    dropped only below ``min_weight``). A POV-Ray spot of tightness exactly 1 (the factor
    cos α, docs/povray-semantics.md §4) covers the view. Not drawn: the drawn scenes' panes
    have index 1, their mirrors curve, so no footprint there holds a weight at the
    threshold whole, and their tightness is never 1 (held-out mutants 377, 99, 700)."""
    clear = {"color": [1.0, 1.0, 1.0], "ka": 0.0, "kd": 0.0, "ks": 0.0, "kt": 1.0}
    return {
        "camera": {"position": [0.8, -4.2, 2.0], "look_at": [0.4, 0.5, 0.8],
                   "up": [0.0, 0.0, 1.0], "fov": 52.0},
        "image": {"width": W_CLASS, "height": H_CLASS, "background": [0.1, 0.15, 0.3],
                  "min_weight": 1.0, "max_depth": 4},
        "shading": {"filter": filter_convention or "object"},
        "materials": {
            "floor": {"color": [0.8, 0.7, 0.5], "ka": 0.3, "kd": 0.6, "ks": 0.0},
            "matte": {"color": [0.3, 0.8, 0.4], "ka": 0.3, "kd": 0.7, "ks": 0.0},
            "mirror": {"color": [0.9, 0.9, 0.9], "ka": 0.05, "kd": 0.1, "ks": 0.0,
                       "kr": 1.0},
            "glass": {**clear, "ior": 1.5},
            "pane": {**clear, "ior": 1.4}},
        "objects": [
            {"shape": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0],
             "material": "floor"},
            {"shape": "sphere", "center": [0.9, 0.6, 0.85], "radius": 0.8,
             "material": "glass"},
            {"shape": "sphere", "center": [-0.4, 1.8, 0.5], "radius": 0.5,
             "material": "matte"},
            {"shape": "rectangle", "corner": [-0.3, -2.0, 0.05], "edge1": [2.6, 0.0, 0.0],
             "edge2": [0.0, 0.0, 2.3], "material": "pane"},
            {"shape": "rectangle", "corner": [-1.6, -1.5, 0.02], "edge1": [2.0, 3.4, 0.0],
             "edge2": [0.0, 0.0, 2.0], "material": "mirror"}],
        "lights": [{"type": "ambient", "color": [0.25, 0.25, 0.25]},
                   {"type": "point", "position": [2.5, -3.0, 5.0],
                    "color": [0.8, 0.8, 0.8]},
                   {"type": "spot", "profile": "povray", "position": [0.5, -0.5, 6.0],
                    "direction": [-0.2, 0.6, -6.0], "radius": 60.0, "falloff": 80.0,
                    "tightness": 1.0, "color": [0.5, 0.4, 0.3]}]}


CLASS_NAMES = ("oracle_unseen_glass", "oracle_matched_depth", "oracle_bounds_low",
               "oracle_bounds_high", "oracle_pane_mirror")


def class_scenes(declared: str | None = None) -> dict[str, dict[str, Any]]:
    """The scenes aimed at classes of rule the drawn scenes leave out: a transmitting object
    no camera ray meets, mixed levels in one generation, the range ends, and a pane and a
    mirror at the weight threshold."""
    base = SEED * 1000 + N_SCENES
    made = (unseen_glass_scene(base, declared), matched_depth_scene(base + 1, declared),
            boundary_scene(base + 2, "low", declared), boundary_scene(base + 3, "high", declared),
            pane_mirror_scene(declared))
    return dict(zip(CLASS_NAMES, made, strict=True))


def scenes_for(s: Subject | None = None) -> dict[str, dict[str, Any]]:
    """The check's scenes, in the subject's declared filter convention if it declares one."""
    declared = None
    if s is not None and "shadow_filter" in (getattr(s.impl, "conventions", None) or {}):
        declared = convention(s, "shadow_filter", "object", ("object", "surface"))
    drawn = {f"oracle_{k}": random_scene(SEED * 1000 + k, declared, k) for k in range(N_SCENES)}
    return {**drawn, **class_scenes(declared)}


def camera_rays(sc: dict[str, Any], offsets: np.ndarray = OFFSETS
                ) -> tuple[np.ndarray, np.ndarray]:
    """Eye point (3,) and unit directions (S, H, W, 3) through each pixel's sub-pixel points
    (``offsets`` in pixels, x right, y down), docs/povray-semantics.md §1."""
    cam = sc["camera"]
    view = View(tuple(cam["position"]), tuple(cam["look_at"]), tuple(cam.get("up", (0, 0, 1))),
                float(cam.get("fov", 60.0)))
    w, h = int(sc["image"]["width"]), int(sc["image"]["height"])
    d, r, u = view.basis()
    dl = view.focal(w, h)
    xs = (np.arange(w) + 0.5) / w - 0.5
    ys = 0.5 - (np.arange(h) + 0.5) / h
    x = xs[None, None, :] + offsets[:, 0, None, None] / w
    y = ys[None, :, None] - offsets[:, 1, None, None] / h
    v = (dl * d + (x * (w / h))[..., None] * r + y[..., None] * u)
    v = v / np.linalg.norm(v, axis=-1, keepdims=True)
    return np.asarray(view.position, dtype=np.float64), v


@dataclass
class Prediction:
    """The oracle's answer for one scene, at every pixel (unjudged pixels are 0)."""

    centre: np.ndarray  # (H, W, 3)
    judged: np.ndarray  # (H, W) bool
    footprint: np.ndarray  # (H, W, 3) max(|E₂|, |E₄|) + |E₄ − E₂|
    gradient: np.ndarray  # (H, W, 3) max |C(corner) − C|


def chosen_pixels(sc: dict[str, Any], seed: int, n_pixels: int = N_PIXELS) -> np.ndarray:
    """Flat indices of the pixels the oracle traces: up to :data:`PER_OBJECT` drawn among
    those whose centre ray first meets each object (so the small and the transparent ones
    are sampled as often as the floor), the rest of ``n_pixels`` drawn among all."""
    eye, dirs = camera_rays(sc, OFFSETS[:1])
    flat = dirs.reshape(-1, 3)
    _, first = Oracle(sc).nearest(np.broadcast_to(eye, flat.shape).copy(), flat)
    rng = np.random.default_rng(seed)
    picked = [rng.permutation(np.flatnonzero(first == k))[:PER_OBJECT]
              for k in range(-1, len(sc["objects"]))]
    chosen = np.unique(np.concatenate(picked))
    rest = rng.permutation(np.setdiff1d(np.arange(flat.shape[0]), chosen))
    return np.sort(np.concatenate([chosen, rest[:max(n_pixels - chosen.size, 0)]]))


def traced_pixels(name: str, sc: dict[str, Any]) -> np.ndarray:
    """The pixels the check traces in scene ``name``: :data:`N_PIXELS` of a drawn scene,
    :data:`N_CLASS_PIXELS` of the unseen-glass scene, every pixel of the others (the
    matched-depth scene's mixed generations show only through the small block)."""
    if name.startswith(("oracle_bounds", "oracle_matched", "oracle_pane")):
        return np.arange(int(sc["image"]["width"]) * int(sc["image"]["height"]))
    return chosen_pixels(sc, SEED, N_CLASS_PIXELS if name in CLASS_NAMES else N_PIXELS)


def predict(sc: dict[str, Any], pixels: np.ndarray | None = None) -> Prediction:
    """Trace the sub-pixel points of ``pixels`` (flat indices; default all) of ``sc``
    through :class:`Oracle`."""
    eye, dirs = camera_rays(sc)
    s_n, h, w = dirs.shape[:3]
    pixels = np.arange(h * w) if pixels is None else np.asarray(pixels)
    flat = dirs.reshape(s_n, h * w, 3)[:, pixels].reshape(-1, 3)
    values, sig = Oracle(sc).trace(np.broadcast_to(eye, flat.shape).copy(), flat)
    values = values.reshape(s_n, -1, 3)
    same = np.ones(pixels.size, dtype=bool)
    for a in sig:
        a = a.reshape(s_n, -1)
        same &= np.all(a == a[0], axis=0)
    c = values[0]
    # box average − centre, extrapolated from each midpoint rule (h²: B_k − B ≈ (B₁ − B)/k²)
    e4 = 16.0 / 15.0 * (values[MID4].mean(axis=0) - c)
    e2 = 4.0 / 3.0 * (values[MID2].mean(axis=0) - c)
    gap = np.abs(e4 - e2)
    # (a disagreement below the float32 tolerance of the value cannot matter)
    # (the scale is the pixel's largest channel: a channel where terms of opposite
    # curvature cancel has a small |E| of no fixed ratio, and the allowance adds the gap)
    scale = np.maximum(np.abs(e4), np.abs(e2)).max(axis=1, keepdims=True)
    resolved = np.all(gap <= RESOLVED * scale + REL_TOL * np.maximum(np.abs(c), 1e-3), axis=1)
    grad = np.abs(values[CORNERS] - c).max(axis=0)

    def full(a: np.ndarray, fill: Any = 0.0) -> np.ndarray:
        out = np.full((h * w, *a.shape[1:]), fill, dtype=a.dtype)
        out[pixels] = a
        return out.reshape(h, w, *a.shape[1:])

    return Prediction(full(c), full(same & resolved, False),
                      full(np.maximum(np.abs(e4), np.abs(e2)) + gap), full(grad))


def roundoff_allowance(s: Subject, sc: dict[str, Any], grad: np.ndarray) -> np.ndarray:
    """A renderer of unit roundoff u places each ray within some roundings of the scene's
    size: a shift of 64·u·max(W, H) pixels per generation (one pixel spans about 1/max(W, H)
    of the view), which changes a smooth value by at most that shift × its largest change
    over half a footprint diagonal (``grad``), ×2 to a full pixel's change."""
    img = sc["image"]
    levels = int(img.get("max_depth", 5))
    shift = 64.0 * s.u * max(int(img["width"]), int(img["height"])) * levels
    return 2.0 * shift * grad


@check("render_oracle", "render", {"render"},
       "eight seeded random scenes (every scene field drawn or left to its default; lights of "
       "every kind, nested glass, a filtering pane, mirrors) and five class scenes (unseen "
       "glass, mixed levels, the range ends, a pane and a mirror at min_weight) match an "
       "independent oracle of the chapter's model at every pixel whose footprint takes one "
       "ray tree")
def render_oracle(s: Subject) -> Outcome:
    require_chapter_shading(s)
    named = scenes_for(s)
    parts, notes, results = [], [], []
    for name, sc in named.items():
        try:
            img = render_all(s, {name: sc})[name]
        except SceneRefused as exc:  # a legal scene refused is this check's failed part
            part = refused_part(name, exc.refused[name])
            parts.append(part)
            results.append(scene_result(name, part))
            notes.append(f"{name}: not rendered")
            continue
        pr = predict(sc, traced_pixels(name, sc))
        err = np.where(pr.judged[..., None], np.abs(img - pr.centre), 0.0)
        err = np.where(np.isfinite(err), err, np.inf)
        bound = pixel_tolerance(s, pr.centre) + pr.footprint + roundoff_allowance(
            s, sc, pr.gradient)
        part = per_channel(s, name, img, err, bound,
                           f"{name}: |pixel − oracle| where the footprint takes one ray tree",
                           {"value": img, "predicted": pr.centre})
        parts.append(part)
        results.append(scene_result(name, part))
        notes.append(f"{name}: {int(pr.judged.sum())} of {pr.judged.size} px judged")
    out = combine(*parts, notes=notes)
    out.scenes = results
    return out
