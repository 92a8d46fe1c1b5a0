"""The image a user gets: the implementation's own encoded PNG, decoded and held to the
encoding the docs state.

The protocol's ``render`` hands back linear floats, so no other check ever sees the
encoder: the transfer curve, the quantisation and its rounding, the clipping, the channel
order, the row order and the bit depth of the written file. These checks ask for the file
itself (the optional capabilities ``render_png`` and ``render_preview``), decode it with
pypng (raw integers, the header's bit depth and colour type, the gAMA chunk) and compare
each judged pixel with the encoding of a value known in closed form.

The scene (:func:`patch_scene`) is a wall of emitting rectangles (ambient-only materials,
``ka = 1``, under one ambient light of colour 1: radiance = colour, exactly, in any
precision) facing a camera on its axis, one rectangle per block of 3 × 7 pixels (the image,
48 × 70, is taller than one 64-row block of the encoder past its width: rows counted from
the width lose some), the block edges on pixel edges (the wall is parallel to the image
plane, so the map is affine). Only
the centre pixel of each block is judged: its whole footprint sees one patch, so a
centre-sampling and an area-averaging renderer give it the same value. The 480 channel
values (:func:`patch_values`) are distinct and shuffled over the channels and the rows, so
that a swapped channel order or a flipped image cannot agree; they are

* just below and just above the half steps of the output (``(m + ½ ± 0.03)/65535`` for
  the 16-bit file; for the preview, sRGB⁻¹ of ``(m + ½ ± 0.05)/255``, the linear segment
  below 0.0031308 included): nearest rounding versus truncation, a scale of 65536 or 256,
  a wrong transfer curve;
* exact steps ``k/65535``, 0, 1;
* above 1 (up to 7), with the other channels of the same pixel below 1: clipping per
  channel versus a hue-preserving scale, and a wrap-around of an unclipped value.

Prediction, docs/povray-semantics.md §2: ``floor(clip(x, 0, 1)·65535 + ½)`` for the 16-bit
file (:func:`optics_checks.files.to_integers`), ``floor(sRGB(clip(x))·255 + ½)`` for the
preview (:func:`optics_checks.files.srgb`), with ``x`` the value rounded to the
implementation's declared precision. Where the exact ``x·top`` (or ``sRGB(x)·top``) lies
within 4 roundings (of that precision) of a half step, either neighbour is accepted (an
implementation's own evaluation may round there either way); the designed values stay
0.03 steps away, so no judged value is ambiguous in float64 or float32. Bound: half a
step (the file holds integers, so any difference fails).

* ``render_png_encoding``: 16-bit, RGB (no alpha, no palette, no grey), gAMA 1.0 (the file
  is linear; a viewer reading an untagged or 0.45455-tagged PNG shows it as sRGB), the
  declared size, every judged pixel exact.
* ``render_preview_encoding``: 8-bit, RGB, the declared size, every judged pixel exact (a
  gAMA chunk, where written, must say 0.45455; none is also sRGB to a viewer).

An implementation without the capability skips (Mitsuba and the POV-Ray adapter return
linear images only).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import png

from safe_io.read import read_bytes

from .. import scenes
from ..files import srgb, to_integers
from ..protocol import ProtocolError, Subject
from ..registry import check
from ..results import Outcome, worst_case
from ._imaging import View

#: Patches across and down; pixels per patch across and down (the centre pixel is judged).
#: The blocks are taller than wide so that the image (48 × 70) is taller than one
#: 64-row block beyond its width: an encoder that counts its row blocks from the width
#: (held-out mutant 459) loses the rows below 64.
COLS, ROWS, BLOCK, BLOCK_H = 16, 10, 3, 7
W, H = COLS * BLOCK, ROWS * BLOCK_H
#: On the wall's axis; the wall x = DISTANCE is parallel to the image plane.
VIEW = View((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 50.0)
DISTANCE = 10.0
#: Each rectangle is this many pixels smaller than its block on every side (no two share
#: an edge; the judged centre pixel stays 1 px inside).
INSET = 0.25
#: Offsets from a half step of the designed near-half values, in output steps.
NEAR_HALF_16, NEAR_HALF_8 = 0.03, 0.05
#: The preview's gAMA, where present (1/2.2 as PNG stores it, 45455/100000).
PREVIEW_GAMMA = 0.45455
#: Roundings (of the declared precision) of slack in deciding that a value lies at a half
#: step: 4·2⁻²⁴·65535 = 0.016 steps in float32, under the designed 0.03.
HALF_ROUNDINGS = 4.0


def _srgb_inverse(y: np.ndarray) -> np.ndarray:
    """Linear values whose sRGB encoding (IEC 61966-2-1) is ``y`` in [0, 1]."""
    y = np.asarray(y, dtype=np.float64)
    return np.where(y <= 0.04045, y / 12.92, ((y + 0.055) / 1.055) ** 2.4)


def _half_distance(t: np.ndarray) -> np.ndarray:
    """Distance of ``t`` from the nearest half step ``m + ½``."""
    return np.abs(t - np.floor(t) - 0.5)


def _clear(v: np.ndarray, designed: float = 0.001) -> np.ndarray:
    """Whether ``v`` lies at least 0.03 steps from every half step of both encodings, but
    for the designed ones (within ``designed`` steps of :data:`NEAR_HALF_16` or
    :data:`NEAR_HALF_8` from a half in one of them)."""
    d16, d8 = _half_distance(v * 65535), _half_distance(srgb(v) * 255)
    far16, far8 = d16 >= NEAR_HALF_16 - designed, d8 >= NEAR_HALF_16 - designed
    return far16 & far8


def patch_values(seed: int = 23) -> np.ndarray:
    """The (ROWS, COLS, 3) linear values of the patches (see the module docstring)."""
    n = ROWS * COLS * 3
    rng = np.random.default_rng(seed)
    steps16 = np.unique(np.round(np.geomspace(1, 65533, 90)).astype(np.int64))
    near16 = np.concatenate([(steps16 + 0.5 - NEAR_HALF_16) / 65535,
                             (steps16 + 0.5 + NEAR_HALF_16) / 65535])
    steps8 = np.unique(np.concatenate([np.arange(0, 12), np.round(np.geomspace(12, 254, 60))]))
    near8 = np.concatenate([_srgb_inverse((steps8 + 0.5 - NEAR_HALF_8) / 255),
                            _srgb_inverse((steps8 + 0.5 + NEAR_HALF_8) / 255)])
    exact = np.array([0.0, 1.0, 1.0 / 65535, 0.5, 0.25, 4096.0 / 65535])
    over = np.array([1.0 + 2.0**-20, 1.001, 1.25, 1.5, 2.0, 3.0, 7.0])
    vals = np.unique(np.concatenate([near16, near8]))
    # each near one encoding's half steps, none near the other's
    vals = np.concatenate([vals[_clear(vals)], exact])
    fill = n - vals.size - over.size
    if fill < 0:
        raise ValueError(f"{vals.size + over.size} designed values for {n} channels")
    # the rest: uniform in [0, 1), as far from a half step as the designed ones
    cand = rng.uniform(0.0, 1.0, 4 * fill)
    vals = rng.permutation(np.concatenate([vals, cand[_clear(cand, 0.0)][:fill]]))
    # each value above 1 in a pixel of its own, beside two below 1 (clip per channel vs hue)
    slot = np.zeros((ROWS * COLS, 3), dtype=bool)
    pix = rng.choice(ROWS * COLS, over.size, replace=False)
    slot[pix, rng.integers(0, 3, over.size)] = True
    out = np.empty((ROWS * COLS, 3))
    out[slot], out[~slot] = over, vals
    return out.reshape(ROWS, COLS, 3)


def _corner_point(col: float, row: float) -> np.ndarray:
    """The point of the wall seen through continuous pixel coordinates (col, row)
    (pixel centres at integers; the inverse of :meth:`View.project`)."""
    d, r, u = VIEW.basis()
    dl = VIEW.focal(W, H)
    x0 = (col + 0.5) / W - 0.5
    y0 = 0.5 - (row + 0.5) / H
    return np.asarray(VIEW.position) + DISTANCE * (d + (x0 * W / H / dl) * r + (y0 / dl) * u)


def patch_scene(values: np.ndarray) -> dict:
    """The wall of emitting rectangles, one per block, radiance = ``values[row, col]``."""
    mats, objs = {}, []
    for j in range(ROWS):
        for i in range(COLS):
            lo_c, lo_r = i * BLOCK - 0.5 + INSET, j * BLOCK_H - 0.5 + INSET
            hi_c, hi_r = (i + 1) * BLOCK - 0.5 - INSET, (j + 1) * BLOCK_H - 0.5 - INSET
            corner = _corner_point(lo_c, hi_r)  # bottom left
            e1 = _corner_point(hi_c, hi_r) - corner  # along the row, to the right
            e2 = _corner_point(lo_c, lo_r) - corner  # up
            name = f"p{j}_{i}"
            mats[name] = scenes.material([float(v) for v in values[j, i]], ka=1.0)
            # edge1 × edge2 toward the camera (the emitting side of a one-sided emitter)
            if np.dot(np.cross(e1, e2), VIEW.basis()[0]) > 0:
                e1, e2 = e2, e1
            objs.append(scenes.rectangle(corner.tolist(), e1.tolist(), e2.tolist(), name))
    return scenes.scene(VIEW.table(), scenes.image(W, H, max_depth=1), mats, objs,
                        [scenes.ambient_light([1.0, 1.0, 1.0])])


def judged_pixels() -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns (ROWS, COLS) of the judged centre pixels."""
    rows = np.arange(ROWS) * BLOCK_H + BLOCK_H // 2
    cols = np.arange(COLS) * BLOCK + BLOCK // 2
    return np.meshgrid(rows, cols, indexing="ij")


def allowed(values: np.ndarray, bits: int, curve, u: float
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Predicted integers, the other integer also accepted (or the same), and whether the
    value lies within :data:`HALF_ROUNDINGS` roundings ``u`` of a half step
    (docs/povray-semantics.md §2)."""
    top = (1 << bits) - 1
    enc = curve(values)
    t = np.clip(enc, 0.0, 1.0) * top
    pred = to_integers(enc, bits).astype(np.int64)
    frac = t - np.floor(t)
    at_half = np.abs(frac - 0.5) <= HALF_ROUNDINGS * u * np.maximum(t, 1.0)
    other = np.where(at_half, np.where(pred > np.floor(t), pred - 1, pred + 1), pred)
    return pred, other, at_half


#: Largest image file read: 16-bit RGB of the patch wall is ~9 kB uncompressed.
MAX_FILE_BYTES = 1 << 20


def decode(path: Path, what: str = "the image file") -> tuple[np.ndarray, dict]:
    """Raw integers (H, W, planes) and pypng's info dict of a PNG file (at most
    :data:`MAX_FILE_BYTES`); ``what`` names the file in a :class:`ProtocolError`."""
    data = read_bytes(path, f"{what} {path.name}", max_bytes=MAX_FILE_BYTES,
                      error=ProtocolError)
    try:
        w, h, rows, info = png.Reader(bytes=data).read()
        a = np.vstack([np.asarray(r, dtype=np.int64) for r in rows])
    except Exception as exc:  # pypng's FormatError family, zlib errors
        raise ProtocolError(f"{what} is not a readable PNG ({type(exc).__name__}: "
                            f"{exc})") from None
    planes = int(info["planes"])
    if a.shape != (h, w * planes):  # a file whose image data ends early (or runs on)
        raise ProtocolError(f"{what} holds {a.shape[0]} rows of {a.shape[1]} samples; "
                            f"its header says {h} rows of {w} × {planes}")
    return a.reshape(h, w, planes), info


def _format(info: dict, bits: int, gamma: float, gamma_required: bool
            ) -> list[str]:
    """What the header gets wrong (empty: nothing)."""
    bad = []
    if info["bitdepth"] != bits:
        bad.append(f"bit depth {info['bitdepth']}, not {bits}")
    if info["greyscale"] or info["alpha"] or info.get("palette") is not None:
        kind = ("palette" if info.get("palette") is not None else
                "grey" if info["greyscale"] else "RGB") + (" + alpha" if info["alpha"] else "")
        bad.append(f"colour type {kind}, not RGB")
    g = info.get("gamma")
    if g is None and gamma_required:
        bad.append(f"no gAMA chunk (the linear file must say gAMA {gamma:g})")
    elif g is not None and abs(float(g) - gamma) > 1e-5:
        bad.append(f"gAMA {float(g):g}, not {gamma:g}")
    return bad


def _judge(s: Subject, path: Path, bits: int, curve, gamma: float,
           gamma_required: bool, what: str) -> Outcome:
    values = s.exact(patch_values())
    img, info = decode(path, what)
    problems = _format(info, bits, gamma, gamma_required)
    if img.shape[:2] != (H, W):
        problems.append(f"size {img.shape[1]}×{img.shape[0]}, not {W}×{H}")
    if problems:
        return Outcome(False, float("inf"), 0.0, {"header": info_summary(info)}, 1,
                       f"{what}: " + "; ".join(problems))
    rr, cc = judged_pixels()
    got = img[rr, cc, :3]
    pred, other, at_half = allowed(values, bits, curve, s.u)
    err = np.minimum(np.abs(got - pred), np.abs(got - other)).astype(np.float64)
    part = worst_case(err.reshape(-1), 0.5, {
        "row": np.repeat(rr.reshape(-1), 3), "col": np.repeat(cc.reshape(-1), 3),
        "channel": np.tile(np.arange(3), rr.size), "linear": values.reshape(-1),
        "decoded": got.reshape(-1), "predicted": pred.reshape(-1)},
        f"|decoded − predicted| ({what}, output steps)")
    part.message += (f"; {err.size} channel values judged ({int(np.count_nonzero(values > 1))} "
                     f"above 1, {int(np.count_nonzero(at_half))} at a half step)")
    return part


def info_summary(info: dict) -> dict:
    """The header fields the checks read, as plain data."""
    return {"bitdepth": int(info["bitdepth"]), "greyscale": bool(info["greyscale"]),
            "alpha": bool(info["alpha"]), "palette": info.get("palette") is not None,
            "gamma": None if info.get("gamma") is None else float(info["gamma"])}


def _written(s: Subject, method: str, name: str) -> Outcome:
    """Write the patch scene, have ``s`` encode it with ``method``, judge the file."""
    with tempfile.TemporaryDirectory(prefix="optics_checks_png_") as tmp:
        scene_path = scenes.write_scene(Path(tmp) / "patches.toml", patch_scene(patch_values()))
        out = Path(tmp) / f"{name}.png"
        getattr(s, method)(scene_path, W, H, out)
        if method == "render_png":
            res = _judge(s, out, 16, lambda v: v, 1.0, True, "render_png's 16-bit linear file")
        else:
            res = _judge(s, out, 8, srgb, PREVIEW_GAMMA, False,
                         "render_preview's 8-bit sRGB preview")
    res.scenes = [scene_result("patches", res)]
    return res


def scene_entry(scene: str, status: str, message: str, worst_error=None, bound=None) -> dict:
    """One entry of an outcome's ``scenes`` (:attr:`optics_checks.results.CheckResult.scenes`):
    ``status`` passed, failed or skipped."""
    return {"scene": scene, "status": status, "worst_error": worst_error, "bound": bound,
            "message": message}


def scene_result(scene: str, out: Outcome) -> dict:
    """The :func:`scene_entry` of one scene's judged outcome ``out``."""
    return scene_entry(scene, "passed" if out.passed else "failed", out.message,
                       out.worst_error, out.bound)


@check("render_png_encoding", ("render", "image_output"), {"render_png"},
       "the implementation's own 16-bit PNG of a wall of emitters of known radiance, "
       "decoded: 16-bit RGB, gAMA 1.0, each channel floor(clip(x)·65535 + ½) (half steps, "
       "values above 1, channel and row order)")
def render_png_encoding(s: Subject) -> Outcome:
    return _written(s, "render_png", "render_png_encoding")


@check("render_preview_encoding", ("render", "image_output"), {"render_preview"},
       "the implementation's own 8-bit preview of the same wall, decoded: 8-bit RGB, each "
       "channel floor(sRGB(clip(x))·255 + ½) (the linear segment, half steps, clipping)")
def render_preview_encoding(s: Subject) -> Outcome:
    return _written(s, "render_preview", "render_preview_encoding")
