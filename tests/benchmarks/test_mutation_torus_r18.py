"""Torus shadow-shortcut mutants argued in benchmarks/mutation.py's VERDICTS
(docs/function-checks.md §4, twelfth stop: the torus certificates).

* Sound certificates (``occludes``/``clears`` that certify other segments than the
  original, each still a full margin from the surface: 1723, 1735, 1797) and cautious ones
  (certify a subset: 1777, 1779) give the same answer of the whole segment query
  (certificates, then the quartic) on every segment of a battery aimed at their premises:
  mid-plane crossings inside the tube with the start or the end outside, unbounded rows,
  starts outside the slab moving toward it and away, flat segments (dz = 0 exactly), starts
  in the hole at every height up to the slab's edge, tori with R > 1 > r and r > 1, and the
  triage's 18,000 random segments. Each also changes a certificate's output on the battery
  (the premise is reached), and a killable mutant (1816) changes an answer (the control).
* The support-flag mutants that only narrow the outer half (1894, 1895, 1898, 1899, 1902)
  render three scenes bit for bit in both precisions: a matte torus lit from outside by
  two area lights (the flag fires on ~15 % of its shading points) and render_torus_shadow's
  scene; the shortcut's points then go to the quartic, which finds no crossing for a ray
  leaving the outer half. Control: the flag claimed everywhere changes the images.
* The slack mutants 1892, 1897, 1900 (accuracy) change the flag, in float64, only at
  points whose distance to the axis exceeds R: on the outer half, where it is right.
"""

from __future__ import annotations

import numpy as np
import pytest
from quick_sample import slow_but

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks.checks import shadow_segments as SS

SAME_ANSWERS = (1723, 1735, 1777, 1779, 1797)
NARROWER_SUPPORT = (1894, 1895, 1898, 1899, 1902)
SLACK_ACCURACY = (1892, 1897, 1900)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _torus_module(m):
    return S._module(m, "reference_tracer.shapes.torus", "reference_tracer.shapes")


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=0)


def _tori():
    """(centre, axis, R, r) of the battery's tori: the checked torus at three scales, one
    on the z axis (flat segments exactly), R > 1 > r and r > 1."""
    out = [(np.array([0.2, -0.1, 0.3]) * s, (0.3, 0.2, 0.9), s, 0.35 * s)
           for s in (0.01, 1.0, 100.0)]
    return out + [(np.zeros(3), (0.0, 0.0, 1.0), 2.0, 0.5), (np.array([1.0, 2.0, -1.0]),
                  (0.0, 0.6, 0.8), 3.0, 0.5), (np.zeros(3), (1.0, 0.0, 0.0), 40.0, 7.0)]


def _aimed(rng, c, axis, big, small, n=1500):
    """Segments (o, d, t_max) aimed at the certificates' premises about one torus."""
    ax = _unit(axis)
    e1 = _unit(np.cross(ax, [1.0, 0.0, 0.0]) if abs(ax[0]) < 0.9 else np.cross(ax, [0, 1.0, 0]))
    e2 = np.cross(ax, e1)

    def at(rho, z, phi):
        return (c[:, None] + rho * (np.cos(phi) * e1[:, None] + np.sin(phi) * e2[:, None])
                + z * ax[:, None])

    phi = rng.uniform(0, 2 * np.pi, (6, n))
    o, q = [], []
    # mid-plane crossings inside the tube: start outside / end inside and the reverse
    w = small * rng.uniform(-0.9, 0.9, n)
    inside = at(big + w, 0.0 * w, phi[0])
    outside = at(big + rng.uniform(-2, 2, n) * small, rng.choice([-1, 1], n) * small
                 * rng.uniform(1.01, 3, n), phi[1])
    deep = at(big + 0.5 * w, -0.5 * (outside - c[:, None]).T @ ax, phi[0])
    o += [outside, deep, deep]
    q += [2 * inside - outside, outside, 2 * inside - deep]
    # starts outside the widened slab moving toward it and away; flat ones
    hgt = rng.choice([-1, 1], n) * small * (1 + 10.0 ** rng.uniform(-7, 0.5, n))
    start = at(rng.uniform(0, 2 * big, n), hgt, phi[2])
    o += [start, start]
    q += [at(rng.uniform(0, 2 * big, n), rng.uniform(-2, 2, n) * small, phi[3]),
          at(rng.uniform(0, 2 * big, n), hgt * rng.uniform(0.0, 1.0, n), phi[3])]
    # starts in the hole at every height, up to the slab's edge
    z = rng.choice([-1, 1], n) * small * (1 - 10.0 ** rng.uniform(-12, 0, n))
    hole = big - np.sqrt(np.maximum(small * small - z * z, 0.0))
    start = at(hole * rng.uniform(0, 1, n) ** rng.choice([1, 0.05], n), z, phi[4])
    o += [start, start]
    q += [at(rng.uniform(0, 1.5 * big, n), z + rng.normal(size=n) * small, phi[5]),
          start + rng.normal(size=(3, n)) * big * 10.0 ** rng.uniform(-3, 0, n)]
    o, q = np.concatenate(o, axis=1), np.concatenate(q, axis=1)
    v = q - o
    tm = np.linalg.norm(v, axis=0)
    d = v / tm
    tm = np.where(rng.random(tm.size) < 0.15, np.inf, tm)
    return o, d, tm


def _checked(shape, p, q, *_):
    """A shadow_segments case set as (centre, axis, R, r, o, d, t_max)."""
    v = (q - p).T
    tm = np.linalg.norm(v, axis=0)
    return (np.asarray(shape["center"]), shape["axis"], shape["major_radius"],
            shape["minor_radius"], p.T, v / tm, tm)


def _answers(mod):
    """(segment answers, occludes, clears) per battery set."""
    from reference_tracer.object_tests import segment_hits

    rng = np.random.default_rng(18)
    sets = [(c, ax, big, small, *_aimed(rng, c, ax, big, small))
            for c, ax, big, small in _tori()]
    sets += [(c, (0.3, 0.2, 0.9), s, 0.35 * s, a, d, tm)
             for s, c, a, d, tm in S._segments(np.random.default_rng(11))]
    sets += [_checked(*case) for s in (0.01, 1.0, 100.0)
             for case in (SS._torus_margin_cases(s) + SS._torus_pieces_cases(s)
                          + SS._torus_grazing_cases(s))]
    out = []
    for c, ax, big, small, o, d, tm in sets:
        tor = mod.Torus(c, ax, big, small)
        with np.errstate(all="ignore"):
            out.append((segment_hits(tor, True, o, d, tm), tor.occludes(o, d, tm),
                        tor.clears(o, d, tm)))
    return out


@pytest.fixture(scope="module")
def original():
    import reference_tracer.shapes.torus as T

    return _answers(T)


@pytest.mark.parametrize("mid", slow_but(SAME_ANSWERS, SAME_ANSWERS[:1]))  # one quick
def test_sound_or_cautious_certificate_gives_the_same_answers(mid, by_id, original):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    got = _answers(_torus_module(m))
    moved = 0
    for (a0, o0, c0), (a1, o1, c1) in zip(original, got, strict=True):
        assert np.array_equal(a0, a1), (mid, m.key())
        moved += int((o0 != o1).sum() + (c0 != c1).sum())
        # what the mutant certifies is the answer (blocked / clear)
        assert not (o1 & ~a0).any() and not (c1 & a0).any(), mid
    assert moved, f"{mid}: the battery never reaches the changed certificate"


def test_the_battery_sees_a_killable_certificate(by_id, original):
    got = _answers(_torus_module(by_id[1816]))  # the end test's margins added: a leak
    assert any(not np.array_equal(a0, a1) for (a0, _, _), (a1, _, _)
               in zip(original, got, strict=True))


# ------------------------------------------------------------------ the support flag

def _render_scenes():
    from optics_checks import scenes
    from optics_checks.checks import render_torus_shadow as ts
    from optics_checks.checks._imaging import View

    view = View((0.3, -4.0, 2.5), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 40.0)
    lights = [scenes.window_grid_light([3.0, -2.0, 1.5], [0, 0.6, 0], [0, 0, 0.6], [4, 4],
                                       [1, 1, 1]),
              scenes.window_grid_light([-2.0, -3.0, 0.4], [0.6, 0, 0], [0, 0, 0.6], [3, 3],
                                       [1, 1, 1])]
    out = []
    for prec in ("float64", "float32"):
        for light in lights:
            sc = scenes.scene(view.table(), scenes.image(40, 40, max_depth=2),
                              {"matte": scenes.material([0.8, 0.6, 0.4], ka=0.2, kd=0.7)},
                              [scenes.shape("torus", [0.1, 0.2, -0.1], [0.2, 0.1, 1.0], 1.0,
                                            0.4, mat="matte")],
                              [scenes.ambient_light([1, 1, 1]), light])
            sc["image"]["precision"] = prec
            out.append(sc)
        sc = ts.scene()
        sc["image"]["precision"] = prec
        out.append(sc)
    return out


def _images(supports=None):
    import reference_tracer.shapes.torus as T
    from reference_tracer.render import render
    from reference_tracer.scene import parse_scene

    saved = T.Torus.supports
    if supports is not None:
        T.Torus.supports = supports
    try:
        return [render(parse_scene(sc), workers=1)[0] for sc in _render_scenes()]
    finally:
        T.Torus.supports = saved


@pytest.fixture(scope="module")
def images():
    return _images()


@pytest.mark.parametrize("mid", slow_but(NARROWER_SUPPORT, NARROWER_SUPPORT[:1]))  # one quick
def test_narrower_support_renders_the_same_bits(mid, by_id, images):
    m = by_id[mid]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    got = _images(_torus_module(m).Torus.supports)
    for a, b in zip(images, got, strict=True):
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), mid


def test_support_claimed_everywhere_changes_the_images(images):
    got = _images(lambda self, p: np.ones(p.shape[1], dtype=bool))
    assert any(a.tobytes() != b.tobytes() for a, b in zip(images, got, strict=True))


@pytest.mark.parametrize("mid", SLACK_ACCURACY)
def test_slack_mutants_flag_only_outer_half_points(mid, by_id):
    import reference_tracer.shapes.torus as T

    rng = np.random.default_rng(mid)
    mod = _torus_module(by_id[mid])
    changed = 0
    for c, ax, big, small in _tori():
        ax = _unit(ax)
        # surface points near the crests (ρ − R within 1e-15..1e-6 of R) and at the slack's
        # edge (ρ ≈ R(1 + 1e-9))
        n = 4000
        phi, sign = rng.uniform(0, 2 * np.pi, n), rng.choice([-1.0, 1.0], n)
        off = np.concatenate([big * 10.0 ** rng.uniform(-15, -6, n // 2)
                              * rng.choice([-1.0, 1.0], n // 2),  # at the crests
                              big * 1e-9 * (1 + rng.uniform(-1e-4, 1e-4, n - n // 2))])
        e1 = _unit(np.cross(ax, [1.0, 0.0, 0.0]) if abs(ax[0]) < 0.9 else np.cross(ax, [0, 1, 0]))
        e2 = np.cross(ax, e1)
        radial = np.cos(phi) * e1[:, None] + np.sin(phi) * e2[:, None]
        z = sign * np.sqrt(np.maximum(small * small - off * off, 0.0))
        p = c[:, None] + (big + off) * radial + z * ax[:, None]
        p = np.concatenate([p, T.Torus(c, ax, big, small).refine(p)], axis=1)
        a = T.Torus(c, ax, big, small).supports(p)
        b = mod.Torus(c, ax, big, small).supports(p)
        q = p - c[:, None]
        rho = np.linalg.norm(q - np.outer(ax, ax @ q), axis=0)
        assert np.all(rho[a != b] > big), mid
        changed += int((a != b).sum())
    assert changed, f"{mid}: no flag changes on the battery"
