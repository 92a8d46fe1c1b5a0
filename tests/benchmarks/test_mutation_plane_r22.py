"""The plane's shadow cull (``Plane.may_shadow``, mutants 1534, 1536, 1537, 1540;
docs/function-checks.md §4, sixteenth stop), declared in benchmarks/mutation.py's VERDICTS.

``may_shadow`` drops the plane from a hit's shadow rays where the light's sphere lies
wholly on one side, ``s_l > R``, and the hit point on the same closed side, ``s_p ≥ 0``
(or the mirror, ``s_l < −R``, ``s_p ≤ 0``). Two mutants cull a subset of those hits
(FEWER: 1534 joins the two sides by ``&``, which never holds, 1537 keeps ``s_p = 0``
points of the first side); the plane's roots then decide the rays the original dropped.
Two cull a superset, only at the tie ``s_l = ±R`` exactly (MORE: 1536, 1540, a light's
sphere touching the plane). The cull reads the hit point ``p``, not the shadow ray's
spawned origin, so a ray the original drops may still cross the plane as computed: one
spawned across it (a point closer to the plane than its offset, 2048u·P at most) or one
ending on a light point stored within rounding of a touching sphere; the protocol
leaves both answers free (``intersect_spawned``'s neighbour band, ``occluded``'s end
band). So the verdict is accuracy-only, measured here: the masks on aimed inputs, and
the lit-plane scenes (spheres resting on the floor, lights above, touching it, below)
rendered bit for bit under each mutant.
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from optics_checks import render_scenes, scenes
from optics_checks.checks import render_area_light as ra
from reference_tracer.render import render, with_overrides
from reference_tracer.scene import parse_scene
from reference_tracer.shapes import plane

FEWER = (1534, 1537)
MORE = (1536, 1540)


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _mutated(m):
    return S._module(m, f"plane_r22_{m.id}", "reference_tracer.shapes").Plane.may_shadow


def test_the_sets_are_the_live_points_of_the_cull_and_declared(by_id):
    mine = {i for i, m in by_id.items() if m.scope == "Plane.may_shadow"
            and "test_mutation_plane_r22.py" in (M.VERDICTS.get(m.key()) or ("", ""))[1]}
    assert mine == set(FEWER) | set(MORE)
    assert all(M.VERDICTS[by_id[i].key()][0] == "accuracy" for i in mine)


def _cases(rng):
    """Planes (axis-aligned, so points lie exactly in them, and tilted), points on,
    above and below them, and lights beyond, touching (s_l = ±R exactly), across."""
    out = []
    for k in range(8):
        if k < 4:
            n, off = np.eye(3)[k % 3], float(rng.integers(-3, 4))
        else:
            n, off = rng.normal(size=3), float(rng.normal())
        pl = plane.Plane(n / np.linalg.norm(n) * off if k < 4 else rng.normal(size=3), n)
        p = rng.normal(size=(3, 3000)) * 2.0
        if k < 4:  # a third exactly in the plane (s_p == 0)
            p[k % 3, :1000] = off
        for radius in (0.0, 0.5, 2.0):
            for s in (radius, -radius, radius + 0.25, -radius - 0.25, 0.0, 3.0, -3.0):
                # a centre at signed distance s from the plane (exactly, axis-aligned)
                out.append((pl, p, (s + pl.offset) * pl.n, radius, s))
    return out


@pytest.mark.parametrize("mid", FEWER + MORE)
def test_the_mask_changes_only_as_declared(mid, by_id):
    m = by_id[mid]
    real, mut = plane.Plane.may_shadow, _mutated(m)
    fewer = tie = 0
    for pl, p, c, radius, _ in _cases(np.random.default_rng(mid)):
        a, b = real(pl, p, c, radius), mut(pl, p, c, radius)
        s_l = float((pl.n.T @ c)[0, 0]) - pl.offset
        if mid in FEWER:
            assert not (a & ~b).any(), mid  # tests every ray the original tests
            fewer += int((b & ~a).sum())
        else:
            assert not (b & ~a).any(), mid  # drops only rays the original tests...
            if (a & ~b).any():  # ...and only with the sphere touching the plane
                assert abs(s_l) == radius, (mid, s_l, radius)
                tie += 1
    assert (fewer if mid in FEWER else tie) > 0  # the inputs reach the difference


def _touching(centre_z: float, radius: float, below: bool) -> float | None:
    """The height ``z_t`` of a plane ``z = z_t`` (normal +z) that the light's culling
    sphere (its ``bounds()``, radius inflated by 1e-9) touches as computed: ``s_l``
    equals ``±R`` bit for bit, the tie of 1536 (light above) and 1540 (below)."""
    want = -radius if below else radius
    up = down = centre_z + radius if below else centre_z - radius
    for _ in range(256):  # the nearest heights first, both ways
        for z in (up, down):
            if centre_z - z == want:
                return float(z)
        up, down = np.nextafter(up, np.inf), np.nextafter(down, -np.inf)
    return None  # cz − z is exact there (Sterbenz), on a coarser grid than R: no tie


def _scene(light: dict, balls: list, extra: list):
    return with_overrides(parse_scene(render_scenes.lit_plane_scene(
        ra.VIEW.table(), 16, 12, ra.FLOOR, [light], extra_objects=[*balls, *extra])), 16, 12)


def _scenes() -> list:
    balls = [scenes.shape("sphere", [x, y, r], r, mat="floor")  # resting on the floor
             for x, y, r in ((0.0, 0.0, 0.3), (0.9, -0.4, 0.25), (-0.8, 0.5, 0.5))]
    balls.append(scenes.shape("sphere", [0.4, 0.8, 0.2 + 1e-13], 0.2, mat="floor"))
    out = []
    for centre, radius in (([0.5, 0.3, 5.0], 0.2),     # above
                           ([2.0, 0.3, 0.4], 0.4),     # near the floor from above
                           ([0.5, 0.3, -0.4], 0.4),    # near it from below
                           ([0.5, 0.3, -3.0], 0.5)):   # below
        light = dict(ra.PANE_LIGHT, center=centre, radius=radius)
        sc = _scene(light, balls, [])
        out.append(sc)
        # a second plane that the light's culling sphere touches exactly (the tie)
        (c, r), = [lt.bounds() for lt in sc.lights if lt.bounds() is not None]
        below = centre[2] < 0.0
        z_t = _touching(float(c[2, 0]), r, below)
        if z_t is not None:
            out.append(_scene(light, balls, [scenes.plane([0.0, 0.0, z_t], [0.0, 0.0, 1.0],
                                                          "floor")]))
    assert len(out) >= 6  # the two lights near the floor have their touching plane
    return out


@pytest.fixture(scope="module")
def plane_renders():
    sc = _scenes()
    return sc, [render(s, workers=1)[0].tobytes() for s in sc]


# six 16×12 renders per mutant, ~0.05 CPU-s
@pytest.mark.parametrize("mid", FEWER + MORE)
def test_the_lit_plane_scenes_render_bit_for_bit(mid, by_id, plane_renders, monkeypatch):
    m = by_id[mid]
    real, mut = plane.Plane.may_shadow, _mutated(m)
    moved = [0, 0]

    def counted(shape, p, centre, radius):
        a, b = real(shape, p, centre, radius), mut(shape, p, centre, radius)
        moved[0] += a.size
        moved[1] += int((a != b).sum())
        return b

    monkeypatch.setattr(plane.Plane, "may_shadow", counted)
    sc, want = plane_renders
    for s, w in zip(sc, want, strict=True):
        assert render(s, workers=1)[0].tobytes() == w, (mid, m.key())
    assert moved[0] > 0  # the scenes reach the cull
    # and its difference: every mutant here changes the mask of some hit
    assert moved[1] > 0, mid
