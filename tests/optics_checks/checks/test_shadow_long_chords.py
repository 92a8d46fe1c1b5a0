"""The long in-slab torus chords of ``shadow_segments``: a pieces certificate that takes a
piece's ρ range from its ends (missing the nearest approach to the axis inside it) clears
them, and only them; the reference blocks them."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.checks import shadow_segments as S


@pytest.mark.slow  # mpmath crossings of every chord (2.2 s)
def test_the_long_chords_cross_the_tube_and_one_piece_spans_the_torus():
    shape, p, q, centre, radius = S._torus_long_chords(1.0)
    table = [b for b in S._table("float64") if b["scale"] == 1.0 and b["light"][1] == 12.0]
    assert table and all(v is True for v in table[0]["verdict"])  # blocked, by mpmath
    big, small = shape["major_radius"], shape["minor_radius"]
    # the piece [lo + (hi - lo)/2, lo + 3(hi - lo)/4] of the flat-in-slab chord spans it
    a, b = p + 0.5 * (q - p), p + 0.75 * (q - p)
    c = np.asarray(shape["center"])
    assert np.all(np.linalg.norm(a - c, axis=1) > big + small)
    assert np.all(np.linalg.norm(b - c, axis=1) > big + small)
    assert np.all(np.linalg.norm(a - c, axis=1) < radius)


@pytest.mark.slow  # the whole shadow_segments check on a control (1.6 s)
def test_ends_only_pieces_control_fails_exactly_shadow_segments():
    control = controls.TorusPiecesRhoAtEnds
    with np.errstate(all="ignore"):
        results = run_checks(control(), ["shadows", "intersections", "batch_intersect"])
    failed = {r.name for r in results if not r.ok}
    assert failed == control.caught_by
    (res,) = [r for r in results if r.name == "shadow_segments"]
    assert res.status == "failed"
    first = res.counterexample
    length = np.linalg.norm(np.asarray(first["p"]) - np.asarray(first["q"]))
    assert length > 10 * first["scale"]  # the first wrong answer is a long chord
