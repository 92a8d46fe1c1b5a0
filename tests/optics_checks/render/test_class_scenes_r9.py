"""The ninth round's class scenes (render_oracle's pane-and-mirror scene, the 48 × 70 PNG
wall of the image-output checks, render_area_light's one-point lights) and their controls
(docs/render-checks.md, "Rule coverage", ninth round).

The scene properties are asserted from the scenes themselves (no render, but the short
PNG); that each control (``ninth_round_controls``) fails exactly its checks over the
render group is tested with the eighth round's, in test_class_scenes_r8.py."""

from __future__ import annotations

import io as _io
import math

import numpy as np
import png
import pytest

from optics_checks.checks import render_area_light as ra
from optics_checks.checks import render_image_output as rio
from optics_checks.checks import render_oracle as ro
from optics_checks.protocol import ProtocolError
from reference_tracer import image, sampling
from reference_tracer.scene import parse_scene


def _first_hits(sc: dict, pixels: np.ndarray) -> np.ndarray:
    """The object each centre camera ray of ``pixels`` (a boolean (H, W) mask) meets first."""
    eye, dirs = ro.camera_rays(sc, ro.OFFSETS[:1])
    flat = dirs.reshape(-1, 3)[pixels.ravel()]
    return ro.Oracle(sc).nearest(np.broadcast_to(eye, flat.shape).copy(), flat)[1]


def test_pane_mirror_scene_judges_a_pane_before_glass_and_a_whole_mirror():
    """Judged pixels see the glass sphere through a pane of index ≠ 1 (an open shape), and
    see a kr = 1 flat mirror whose reflected weight is exactly ``min_weight``; a POV-Ray
    spot of tightness exactly 1 lights the scene."""
    sc = ro.class_scenes()["oracle_pane_mirror"]
    mats, objs = sc["materials"], sc["objects"]
    kinds = [o["shape"] for o in objs]
    pane, glass = kinds.index("rectangle"), kinds.index("sphere")
    mirror = len(kinds) - 1
    assert mats["pane"]["ior"] != 1.0 and mats["pane"]["kt"] == 1.0
    assert mats[objs[mirror]["material"]]["kr"] == 1.0 and sc["image"]["min_weight"] == 1.0
    spots = [t for t in sc["lights"] if t["type"] == "spot"]
    assert [(t["profile"], t["tightness"]) for t in spots] == [("povray", 1.0)]
    judged = ro.predict(sc, ro.traced_pixels("oracle_pane_mirror", sc)).judged
    first = _first_hits(sc, judged)
    assert np.count_nonzero(first == mirror) >= 10
    # rays through the pane that go on to meet the glass sphere (the pane is unbent)
    eye, dirs = ro.camera_rays(sc, ro.OFFSETS[:1])
    d = dirs.reshape(-1, 3)[judged.ravel()][first == pane]
    t, _ = ro.Oracle(sc).nearest(np.broadcast_to(eye, d.shape).copy(), d)
    beyond = eye + (t[:, None] + 1e-6) * d
    _, behind = ro.Oracle(sc).nearest(beyond, d)
    assert np.count_nonzero(behind == glass) >= 10


def test_one_point_lights_take_every_strategy_on_every_shape_at_one_point():
    """Each sampled strategy on each shape it is legal for (docs/scene-format.md), with
    samples = 1 (grid [1, 1]); the reader makes one point of each."""
    lights = ra.one_point_lights()
    got = {(t["type"], t["strategy"]) for t in lights}
    legal = {(k, st) for k in ("sphere", "tube", "window") for st in sampling.STRATEGIES
             if not (st == "grid" and k == "sphere") and not (st == "seed-naive" and k != "sphere")}
    assert got == legal
    assert all(t.get("samples", 1) == 1 and t.get("grid", [1, 1]) == [1, 1] for t in lights)
    loaded = parse_scene(ra.light_scenes(None)["area_one"]).lights
    assert [li.points.shape for li in loaded] == [(3, 1)] * len(lights)


def test_one_point_spread_bounds_any_point_of_each_light():
    """:func:`one_point_spread` bounds the floor's change for a point anywhere on a
    light's surface, drawn independently of the nodes (uniform (u, v), 2,000 points)."""
    p = ra.VIEW.floor_points(ra.W, ra.H).reshape(-1, 3)[::7]
    rng = np.random.default_rng(5)
    for t in ra.one_point_lights():
        spread = ra.one_point_spread([t], p)[:, 0]
        q = ra.surface_point(t, rng.random(2000), rng.random(2000))
        at_q = ra.fibonacci_floor(t, q[:, None], p) * ra.light_scale(t)[0]
        at_c = ra.one_point_floor([t], p)[:, 0]
        worst = np.abs(at_q - at_c[None]).max(axis=0)
        assert np.all(worst <= spread), t
        assert np.all(worst >= spread / ra.ONE_MARGIN * 0.8), t  # and not loose


def test_png_wall_is_taller_than_a_row_block_past_its_width():
    assert rio.H > image.ROW_BLOCK * math.ceil(rio.W / image.ROW_BLOCK)
    rr, cc = rio.judged_pixels()
    assert rr.max() >= image.ROW_BLOCK  # judged rows below the first block


def test_decode_rejects_a_file_whose_rows_end_early(tmp_path):
    """A PNG whose header promises more rows than its data holds is a protocol error (as
    the encoder of held-out mutant 459 writes one), not a crash."""
    w, h = 4, 6
    buf = _io.BytesIO()
    png.Writer(w, h, bitdepth=8, greyscale=False).write_packed(
        buf, [bytes(3 * w) for _ in range(h - 2)])
    path = tmp_path / "short.png"
    path.write_bytes(buf.getvalue())
    with pytest.raises(ProtocolError, match="holds 4 rows"):
        rio.decode(path)

