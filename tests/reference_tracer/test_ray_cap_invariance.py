"""The image does not depend on the ray cap: pixel sums are exact (pixel_sums.py), so a
generation split at the cap, by pixel ranges or, for one pixel's rays, by halves, renders
the same bits as no split. The two scenes that the cap sweep (benchmarks/ray_cap_sweep.py,
docs/render-checks.md "thirteenth round") found cap-dependent before the exact sums."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks.checks import render_branching_tree, render_pixel_tree
from reference_tracer import integrator
from reference_tracer.render import render
from reference_tracer.scene import parse_scene

UNBOUNDED = 1 << 40


def capped(scene, cap, monkeypatch):
    """The image with ``ray_cap`` forced to ``cap``, and the splits made: (rays, one pixel?)."""
    splits = []
    real_split = integrator.split
    monkeypatch.setattr(integrator, "ray_cap", lambda scene, **kw: cap)
    monkeypatch.setattr(integrator, "split", lambda g: splits.append(
        (g.size, int(g.pixel.min()) == int(g.pixel.max()))) or real_split(g))
    img, _ = render(scene, workers=1)
    return img, splits


def test_a_forced_cap_renders_the_same_bits(monkeypatch):
    # 4 x 4, depth 15, cap 1024: generations of many pixels split by pixel ranges, then
    # one pixel's by halves (cap 64 costs 3.4 CPU-s here: the cap sweep covers it)
    scene = parse_scene(render_branching_tree.scene())
    whole, none = capped(scene, UNBOUNDED, monkeypatch)
    assert none == []
    for cap in (1024,):
        img, splits = capped(scene, cap, monkeypatch)
        assert any(not one for _, one in splits) and any(one for _, one in splits), cap
        assert np.array_equal(img, whole), (cap, float(np.max(np.abs(img - whole))))


def test_a_one_pixel_generation_halved_gives_the_same_bits(monkeypatch):
    # 1 x 1, depth 15: level 15 holds 15,596 rays of the one pixel; a cap of 4096 halves
    # its generations (the split that regrouped float sums before the exact sums)
    scene = parse_scene(render_pixel_tree.scene())
    whole, _ = capped(scene, UNBOUNDED, monkeypatch)
    halved, splits = capped(scene, 4096, monkeypatch)
    assert splits and all(one_pixel for _, one_pixel in splits)
    assert np.array_equal(halved, whole), float(np.max(np.abs(halved - whole)))


@pytest.mark.slow  # the halved generation above is the same property, quick
def test_a_one_pixel_generation_split_at_a_third_gives_the_same_bits(monkeypatch):
    # the split point itself (VERDICTS: "a one-pixel generation split at a third"): any
    # partition of one pixel's rays gives the same exact sums
    scene = parse_scene(render_pixel_tree.scene())
    whole, _ = capped(scene, UNBOUNDED, monkeypatch)

    def third(g):
        part = np.arange(g.size) < g.size // 3
        return [g.take(np.flatnonzero(part)), g.take(np.flatnonzero(~part))]

    monkeypatch.setattr(integrator, "ray_cap", lambda scene, **kw: 4096)
    monkeypatch.setattr(integrator, "split", third)
    img, _ = render(scene, workers=1)
    assert np.array_equal(img, whole), float(np.max(np.abs(img - whole)))
