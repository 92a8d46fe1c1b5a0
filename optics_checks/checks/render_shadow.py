"""Coloured shadows: the shadow of stacked transparent filters is the product of their colours.

A white diffuse floor is lit by a directional light through one, then two, index-matched
transparent slabs (filter colour ``S = kt·P``). A shadow ray is straight and multiplies the
light by ``S`` once per object crossed (``conventions["shadow_filter"] = "object"``, the
chapter's rule and the default) or once per surface crossing (``"surface"``, POV-Ray,
docs/povray-semantics.md §5: a slab filters by S²). The scene is written in the
implementation's declared convention (``[shading] filter``), so either convention can pass,
and each is held to its own prediction. The camera looks straight down beside the slabs and
never sees them.

Prediction (docs/chapter-formulas.md §2, §3): lit floor ``kd·P·(N·L̂)·C``; shadowed floor
``K·lit`` with ``K = Π S_i`` (object) or ``Π S_i²`` (surface), per channel.
"""

from __future__ import annotations

import numpy as np

from .. import scenes
from ..protocol import Subject
from ..registry import check
from ..results import Outcome, combine, worst_case
from ._imaging import View, convention, pixel_tolerance, render_all, save_failure

W, H = 96, 72
KD = 0.9
#: Direction the light travels; the shadow of a point at height z moves by 2z in x.
LIGHT_DIR = np.array([1.0, 0.0, -0.5])
#: (filter colour, kt, z of the bottom face) of each 2 × 2 × 0.05 slab centred on the z axis.
FILTERS = (((1.0, 0.6, 0.3), 0.8, 2.0), ((0.5, 0.9, 1.0), 0.7, 2.3))
SLAB_HALF, SLAB_THICK = 1.0, 0.05
VIEW = View((4.35, 0.0, 8.0), (4.35, 0.0, 0.0), (0.0, 1.0, 0.0), 40.0)
#: Margin (floor units, ≫ 1 px = 0.061) kept from every shadow boundary.
MARGIN = 0.2


def scene(n_filters: int, filter_convention: str) -> dict:
    """Floor, ``n_filters`` stacked slabs, one directional light, in the given convention."""
    mats = {"floor": scenes.material([1.0, 1.0, 1.0], kd=KD)}
    objs = [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor")]
    for i, (col, kt, z0) in enumerate(FILTERS[:n_filters]):
        mats[f"filter{i}"] = scenes.material(col, kt=kt)
        objs.append(scenes.box([0.0, 0.0, z0 + SLAB_THICK / 2],
                               [2 * SLAB_HALF, 2 * SLAB_HALF, SLAB_THICK], f"filter{i}"))
    # depth_convention povray: an index-matched crossing costs no level (exact export)
    return scenes.scene(VIEW.table(), scenes.image(W, H, depth_convention="povray"), mats, objs,
                        [scenes.directional_light(LIGHT_DIR.tolist(), [1.0, 1.0, 1.0])],
                        filter_convention)


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes this check renders (for :mod:`.render_energy_bound`)."""
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    return {f"shadow_{n}filter": scene(n, conv) for n in (1, 2)}


def _regions(n_filters: int) -> tuple[np.ndarray, np.ndarray]:
    """Masks (H, W): pixels whose shadow ray crosses every face of every slab, and pixels
    whose shadow ray misses every slab, each at least :data:`MARGIN` from a boundary."""
    p = VIEW.floor_points(W, H)
    to_light = -LIGHT_DIR / np.linalg.norm(LIGHT_DIR)
    inside_all = np.ones((H, W), dtype=bool)
    outside_all = np.ones((H, W), dtype=bool)
    for _, _, z0 in FILTERS[:n_filters]:
        for z in (z0, z0 + SLAB_THICK):  # both faces: shadow ray p + s·ℓ̂ at height z
            q = p + ((z - p[..., 2]) / to_light[2])[..., None] * to_light
            qx, qy = np.abs(q[..., 0]), np.abs(q[..., 1])
            inside_all &= (qx < SLAB_HALF - MARGIN) & (qy < SLAB_HALF - MARGIN)
            outside_all &= (qx > SLAB_HALF + MARGIN) | (qy > SLAB_HALF + MARGIN)
    return inside_all, outside_all


@check("render_shadow_filter_product", "render", {"render"},
       "shadow of one and of two stacked transparent filters: shadowed/lit = Π S (per object) "
       "or Π S² (per surface crossing), as the implementation declares")
def render_shadow_filter_product(s: Subject) -> Outcome:
    conv = convention(s, "shadow_filter", "object", ("object", "surface"))
    imgs = render_all(s, check_scenes(s))
    ell = -LIGHT_DIR / np.linalg.norm(LIGHT_DIR)
    lit_pred = KD * ell[2]  # kd·P·(N·L̂)·C with P = C = 1, N = +z (docs/chapter-formulas.md §3)
    parts, notes = [], []
    for n in (1, 2):
        img = imgs[f"shadow_{n}filter"]
        shadow, lit = _regions(n)
        if not shadow.any() or not lit.any():  # pragma: no cover - geometry bug
            return Outcome(False, message=f"{n} filter(s): no shadow or lit pixels to compare")
        # K = Π S_i (object) or Π S_i² (surface) per channel
        # (docs/chapter-formulas.md §2; docs/povray-semantics.md §5)
        s_i = np.array([kt * np.asarray(col) for col, kt, _ in FILTERS[:n]])
        k = np.prod(s_i ** (2 if conv == "surface" else 1), axis=0)
        lit_px, sh_px = img[lit], img[shadow]
        lit_mean = lit_px.mean(axis=0)
        ratio = sh_px / lit_mean
        # |Δ(a/b)| ≤ (Δa + (a/b)Δb)/b, Δ = the pixel tolerance
        bound = (pixel_tolerance(s, sh_px) + k * pixel_tolerance(s, lit_mean)) / lit_mean
        rows, cols = np.nonzero(shadow)
        r_out = worst_case(np.abs(ratio - k).ravel(), bound.ravel(),
                           {"filters": np.full(ratio.size, n),
                            "channel": np.tile(np.arange(3), len(rows)),
                            "row": np.repeat(rows, 3), "col": np.repeat(cols, 3),
                            "ratio": ratio.ravel(), "predicted": np.tile(k, len(rows))},
                           f"|shadowed/lit − Π S| ({n} filter(s))")
        l_out = worst_case(np.abs(lit_px - lit_pred).ravel(),
                           pixel_tolerance(s, lit_pred).ravel() * np.ones(lit_px.size),
                           {"filters": np.full(lit_px.size, n), "lit": lit_px.ravel()},
                           f"|lit − kd·N·L| ({n} filter(s))")
        out = combine(r_out, l_out)
        notes.append(f"{n} filter(s): ratio {np.round(ratio.mean(axis=0), 6).tolist()} vs "
                     f"predicted {np.round(k, 6).tolist()}")
        if not out.passed:
            out.message += "; " + save_failure(s, f"render_shadow_{n}filter", img,
                                               _edges(n))
        parts.append(out)
    return combine(*parts, notes=[f"convention {conv!r}", *notes,
                                  "tolerance: half an output step per pixel + 64 float32 "
                                  "roundings, propagated through the ratio"])


def _edges(n_filters: int) -> list[tuple[np.ndarray, tuple[float, float, float]]]:
    """The analysed regions outlined for the diagnostic (shadow magenta, lit green)."""
    from ._imaging import MEASURED, PREDICTED

    shadow, lit = _regions(n_filters)

    def outline(m: np.ndarray) -> np.ndarray:
        inner = m.copy()
        inner[1:-1, 1:-1] = m[1:-1, 1:-1] & m[:-2, 1:-1] & m[2:, 1:-1] & m[1:-1, :-2] & m[1:-1, 2:]
        return m & ~inner

    return [(outline(shadow), PREDICTED), (outline(lit), MEASURED)]
