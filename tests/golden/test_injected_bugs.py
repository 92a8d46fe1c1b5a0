"""The goldens catch the bugs they are written for: each injected bug fails its cases.

The cases are checked without re-rendering POV-Ray (its stored images are the
reference; ``test_golden.py`` re-renders them). A case fails through its POV-Ray
comparison, its closed-form oracle (masked cases) or its excluded-pixel count
(exact-contact cases).
"""

from __future__ import annotations

import pytest

from reference_tracer.povray import golden

from .injected import BUGS, FAMILIES

pytestmark = pytest.mark.slow

CASES = {c.name: c for c in golden.read_manifest().cases}


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_injected_bug_fails_its_golden_cases(bug, monkeypatch):
    inject, expected = BUGS[bug]
    inject(monkeypatch)
    passed = {name for name in sorted(expected)
              if golden.check_case(CASES[name], povray=False).passed}
    assert not passed, f"{bug}: these cases still pass: {sorted(passed)}"


def test_transparent_no_shadow_is_caught_by_the_exclusion_count(monkeypatch):
    """The issue's example: the bug once hid in 4727 excluded pixels of `reference`."""
    BUGS["transparent-no-shadow"][0](monkeypatch)
    r = golden.check_case(CASES["reference"], povray=False)
    assert r.excluded > CASES["reference"].excluded + golden.EXCLUDED_SLACK
    assert any("manifest records" in p for p in r.problems), r.problems
    assert not r.comparison.passed  # and the unjustified pixels fail the comparison


#: The smallest ε of each family that docs/golden.md reports the goldens detect.
DETECTED = {"η × (1 + ε)": 1e-6, "attenuated light × (1 + ε)": 1e-4,
            "spot angle × (1 + ε)": 1e-4, "shadow transmittance ^ (1 + ε)": 1e-3}


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_smallest_reported_perturbation_is_detected(family, monkeypatch):
    make, names = FAMILIES[family]
    make(1.0 + DETECTED[family])(monkeypatch)
    assert any(not golden.check_case(CASES[n], povray=False).passed for n in names), family


def test_golden_check_exits_1_when_a_bug_fails_a_case(monkeypatch, capsys):
    from reference_tracer.cli import main

    assert main(["golden", "check", "shadow_one", "--no-povray"]) == 0
    BUGS["transparent-no-shadow"][0](monkeypatch)
    assert main(["golden", "check", "shadow_one", "--no-povray"]) == 1
    assert "0 of 1 golden cases pass" in capsys.readouterr().out
