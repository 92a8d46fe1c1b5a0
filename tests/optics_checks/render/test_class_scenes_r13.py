"""The thirteenth round's class scene: render_mirror_weight's caustic case (docs/render-checks.md,
"Rule coverage", thirteenth round), made for the census survivors 80 and 81 (the caustic term
of ``Integrator.step``, which no render-group scene reached).

The scene's geometry is asserted from the scene itself (no render): every camera ray, at
16 × 16 sub-pixels (a supersampler's too), ends on the floor in the ball's shadow with its
whole gather disc inside it, and in the mirrored view it meets the mirror wall first and
never the ball. That each control (``thirteenth_round_controls``) fails exactly its check over
the render group is tested with the eighth round's, in test_class_scenes_r8.py."""

from __future__ import annotations

import numpy as np
from scipy import stats

from optics_checks.checks import render_weights as rw
from reference_tracer.scene import parse_scene

SUB = 16


def _misses_ball(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether every segment a → b (N, 3) keeps clear of the ball."""
    c, r = np.asarray(rw.CAUSTIC_BALL[0]), rw.CAUSTIC_BALL[1]
    ab = b - a
    t = np.clip(np.sum((c - a) * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
    return bool((np.linalg.norm(a + t[:, None] * ab - c, axis=1) > r).all())


def _floor_points(view: str) -> np.ndarray:
    """Where each sub-pixel ray meets the floor (N, 3), through the mirror when mirrored."""
    v = rw.CAUSTIC_VIEWS[view]
    eye = np.asarray(v.position)
    pts = v.floor_points(rw.CAUSTIC_W * SUB, rw.CAUSTIC_H * SUB).reshape(-1, 3)
    assert np.isfinite(pts).all()
    if view == "direct":
        assert _misses_ball(np.broadcast_to(eye, pts.shape), pts)
        return pts
    (cx, cy, cz), (sx, sy, sz) = rw.CAUSTIC_MIRROR
    wall = cx + sx / 2.0  # the face toward the ball
    t = (wall - eye[0]) / (pts[:, 0] - eye[0])  # the ray reaches the wall before the floor
    on = eye + t[:, None] * (pts - eye)
    assert ((t > 0) & (t < 1)).all()
    assert (np.abs(on[:, 1] - cy) < sy / 2).all() and (np.abs(on[:, 2] - cz) < sz / 2).all()
    real = pts * [-1.0, 1.0, 1.0] + [2.0 * wall, 0.0, 0.0]  # unfolded: reflected in the wall
    assert _misses_ball(np.broadcast_to(eye, on.shape), on) and _misses_ball(on, real)
    return real


def test_every_gather_disc_lies_in_the_balls_shadow():
    (bx, by, _), r_ball = rw.CAUSTIC_BALL
    for view in rw.CAUSTIC_VIEWS:
        q = _floor_points(view)
        reach = np.hypot(q[:, 0] - bx, q[:, 1] - by) + rw.CAUSTIC_R
        assert reach.max() < r_ball, view


def test_caustic_scenes_load_and_ask_what_the_prediction_assumes():
    """The ball is the only photon target, clear, index-matched and not a mirror (photons
    pass straight through with weight 1); the light is straight down; the mirror has the
    weight the prediction multiplies by, and no local shading."""
    for view in rw.CAUSTIC_VIEWS:
        sc = rw.caustic_scene(view)
        parse_scene(sc)  # the format accepts it
        assert sc["photons"]["targets"] == [0] and not sc["photons"].get("fresnel", False)
        ball = sc["materials"][sc["objects"][0]["material"]]
        assert ball["kt"] == 1.0 and ball["color"] == [1.0, 1.0, 1.0]
        assert "kr" not in ball and ball.get("ior", 1.0) == 1.0
        assert sc["lights"] == [{"type": "directional", "direction": [0.0, 0.0, -1.0],
                                 "color": list(rw.CAUSTIC_C), "shadows": True}]
    mirror = rw.caustic_scene("mirrored")["materials"]["mirror"]
    assert mirror["kr"] == rw.CAUSTIC_KR and mirror["kd"] == mirror["ks"] == mirror["ka"] == 0


def test_binomial_bound_is_narrower_than_the_weight_it_must_tell_apart():
    """The bound (α = 1e-9) is within ±11 %, so kr = 0.5 applied twice or not at all
    (×0.5, ×2) and a subtracted or inverted caustic all fall outside it."""
    lo, hi = stats.binom.interval(1.0 - rw.CAUSTIC_ALPHA, rw.CAUSTIC_N, rw.CAUSTIC_R ** 2)
    mean = rw.CAUSTIC_N * rw.CAUSTIC_R ** 2
    assert 0.89 < lo / mean < 1.0 < hi / mean < 1.11
