"""Reflection and refraction against the chapter's JUnit vectors (docs/chapter-formulas.md §11)."""

from __future__ import annotations

import numpy as np
import pytest

from reference_tracer.optics import fresnel, reflect, refract


def unit(*v):
    a = np.array(v, dtype=np.float64)
    return (a / np.linalg.norm(a)).reshape(3, 1)


@pytest.mark.parametrize("sign", [1, -1])
def test_reflexion_test3_matches_simrenderer(sign):
    # SIMRenderer reflexionTest3a/3b: R is invariant under N -> -N.
    r = reflect(unit(4, 5, 7), sign * unit(4, 8, 9))
    expected = [-0.2016524884745054, -0.7195327429658487, -0.664536609745529]
    np.testing.assert_allclose(r[:, 0], expected, rtol=0, atol=4e-16)


@pytest.mark.parametrize("v, n, n1, n2, expected", [
    ((2.3, -2.5, 0), (1.1, 2.9, 0), 1.3, 1.8, (0.3329180135506553, -0.942955776403902, 0)),
    ((-1.8, -0.7, 0), (2.8, 3.1, 0), 1.3, 1.7, (-0.8842263948388124, -0.4670585430867921, 0)),
    ((-1.8, -0.7, 0), (2.8, 3.1, 0), 1.7, 1.3, (-0.9782082673419917, -0.20762607183053589, 0)),
])
def test_refraction_matches_simrenderer_vectors(v, n, n1, n2, expected):
    d, nn = unit(*v), unit(*n)
    if (d.T @ nn)[0, 0] > 0:  # the chapter flips N to face the incoming ray
        nn = -nn
    t, tir = refract(d, nn, n1 / n2)
    assert not tir[0]
    np.testing.assert_allclose(t[:, 0], expected, rtol=0, atol=4e-16)


def test_tir_criterion_matches_simrenderer():
    # Test-2 vectors: 1.3 -> 1.8 never TIR; 1.8 -> 1.3 TIR (isTotalInternalReflection tests).
    d, n = unit(2.3, -2.5, 0), -unit(1.1, 2.9, 0)
    assert not refract(d, n, 1.3 / 1.8)[1][0]
    assert refract(d, n, 1.8 / 1.3)[1][0]


def test_tir_at_and_around_the_critical_angle():
    eta = 1.5
    theta_c = np.arcsin(1 / eta)
    angles = theta_c + np.array([-1e-9, -1e-12, 1e-12, 1e-9])
    d = np.stack((np.sin(angles), np.zeros(4), -np.cos(angles)))
    n = np.tile([[0.0], [0.0], [1.0]], 4)
    _, tir = refract(d, n, eta)
    assert tir.tolist() == [False, False, True, True]


def test_fresnel_golden_values_at_eta_1_5():
    # docs/verification-methods.md §0 (Mitsuba test values)
    c = np.cos(np.radians([0.0, 45.0, 80.0]))
    np.testing.assert_allclose(fresnel(c, 1 / 1.5), [0.04, 0.0502399110122, 0.387704354691473],
                               rtol=1e-11)
    assert fresnel(np.cos(np.radians(60.0)), 1.5) == 1.0  # beyond the critical angle
