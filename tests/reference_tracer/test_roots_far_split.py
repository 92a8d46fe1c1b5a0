"""A near-double root beside one 10⁵–10⁹ times larger (docs/function-checks.md §2): the
resolvent's largest root is then one of a near-double pair whose discriminant rounds to
"one real root", and the other pairing must still be tried.

Row 880 of ``roots_quartic_corpus`` (kind ``far-split``) and a wider quartic (roots
0.0282891209, 0.0282891224, 0.198, −1.5e7) are the cases: the reference before the
eighth stop of 2026-12-24 reported the near-double pair 4.2e-8 apart, outside its radius
(a spurious root); the control with that behaviour fails exactly ``roots_quartic_corpus``.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from mpmath import mp

from optics_checks import controls, registry, run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R
from optics_checks.protocol import Subject
from optics_checks.stability.catalogue import Case
from optics_checks.stability.checks import _poly_record
from reference_tracer import roots

ROW = 880
def _wide_coeffs() -> np.ndarray:
    return np.real(np.poly([0.02828912085059388, 0.028289122386417283,
                            0.19763491463865748, -15038490.282193122]))


def test_the_row_is_the_family():
    _, kinds, clusters = R._table("float64")
    assert kinds[ROW] == "far-split"
    size = sorted((abs(float(mpmath.re(c["centre"]))), c["m"]) for c in clusters[ROW])
    assert [m for _, m in size] == [2, 1, 1]  # the near-double pair is one cluster
    assert size[-1][0] > 1e5 * size[-2][0]


def test_the_reference_passes_the_row_and_the_control_fails_it():
    coeffs, kinds, clusters = R._table("float64")
    case = Case(f"far-split-{ROW}", "quartic", "far-split", "test", "", "", {})
    s = Subject(ReferenceAdapter())
    for impl, want in ((ReferenceAdapter(), "passed"),
                       (controls.QuarticOneRealResolvent(), "failed")):
        got = impl.solve_quartic(coeffs[[ROW]])[0]
        assert _poly_record(case, s, coeffs[ROW], got, clusters[ROW])["status"] == want


def test_the_wider_quartic_keeps_its_near_double_pair():
    coeffs = _wide_coeffs()
    got = roots.quartic(list(coeffs[:, None])).ravel()
    rec = _poly_record(Case("wide", "quartic", "", "", "", "", {}),
                       Subject(ReferenceAdapter()), coeffs, got)
    assert rec["status"] == "passed", rec["note"]


def test_the_deflated_candidate_is_the_separated_resolvent_root():
    """Where Viète gives none (the discriminant rounds positive), the candidate beside the
    largest root is the well separated third root, to 1e-12 relative of mpmath's."""
    a, b, cc, d = (np.array([x]) for x in _wide_coeffs()[1:])
    e = int(np.frexp(max(abs(a[0]), abs(b[0]) ** 0.5, abs(cc[0]) ** (1 / 3),
                         abs(d[0]) ** 0.25))[1])
    a, b, cc, d = np.ldexp(a, -e), np.ldexp(b, -2 * e), np.ldexp(cc, -3 * e), np.ldexp(d, -4 * e)
    r2, r1, r0 = -b, a * cc - 4.0 * d, -(a * a * d - 4.0 * b * d + cc * cc)
    phi = roots._largest_resolvent_root(r2, r1, r0)
    got = roots._other_resolvent_roots(r2, r1, r0, phi).ravel()
    nan = roots._other_resolvent_roots(r2, r1, r0, np.full_like(phi, np.nan)).ravel()
    assert not np.any(np.isfinite(nan))  # Viète's branch does not apply here
    with mp.workdps(50):
        exact = mpmath.polyroots([mpmath.mpf(x[0]) for x in (r0, r1, r2)] + [1],
                                 maxsteps=200, extraprec=200, asc=True)
    third = min(float(mpmath.re(x)) for x in exact)
    assert np.min(np.abs(got - third)) <= 1e-12 * abs(third)


@pytest.mark.slow  # every solve_quartic check on the control (~1 CPU-s); its row stays quick above
def test_the_control_fails_exactly_the_corpus():
    names = [c.name for c in registry.all_checks() if "solve_quartic" in c.requires]
    with np.errstate(all="ignore"):
        results = run_checks(controls.QuarticOneRealResolvent(), names)
    failed = {r.name for r in results if not r.ok}
    assert failed == controls.QuarticOneRealResolvent.caught_by
    (corpus,) = (r for r in results if r.name == "roots_quartic_corpus")
    # (and found rows of pairs near the axis, where one pairing is all there is)
    assert [d["id"] for d in corpus.details if d["status"] == "failed"
            and not d["id"].startswith("found-")] == [f"far-split-{ROW}"]
