import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optics_checks import strategies as sto
from optics_checks.adapters.reference import ReferenceAdapter

REF = ReferenceAdapter()


@given(sto.unit_vectors())
def test_unit_vectors_are_unit(v):
    assert v.shape == (3,) and abs(np.linalg.norm(v) - 1) < 4e-16


@given(sto.unit_vectors(dtype=np.float32))
def test_float32_unit_vectors_are_representable(v):
    assert np.array_equal(v.astype(np.float32).astype(np.float64), v)


@given(sto.refraction_inputs())
def test_directions_travel_toward_the_surface(case):
    d, n, eta = case
    assert float(np.sum(d * n)) <= 0.0 and eta > 0  # the strategy's promise, as written


@given(sto.refraction_inputs(band="near_critical"))
def test_near_critical_band_is_near_the_critical_angle(case):
    d, n, eta = case
    assert eta > 1
    theta = np.arccos(min(1.0, -float(np.sum(d * n))))  # d = −n rounds d·n to −1 − 2⁻⁵²
    assert abs(theta - np.arcsin(1 / eta)) <= 0.1 + 1e-12


@pytest.mark.slow  # 200 hypothesis refractions
@settings(max_examples=200)
@given(sto.refraction_inputs())
def test_reference_refraction_obeys_snell(case):
    d, n, eta = case
    t, tir = REF.refract(d, n, eta)
    if not tir[0]:
        sin_i = np.linalg.norm(np.cross(d[0], n[0]))
        sin_t = np.linalg.norm(np.cross(t[0], n[0]))
        assert abs(eta * sin_i - sin_t) < 1e-13 * (1 + eta) ** 2


@given(sto.sphere_sampler_inputs())
def test_reference_sphere_samples_are_unit(u):
    assert u.shape[1] == 2 and np.all((u >= 0) & (u < 1))
    v = REF.sample_sphere(u)
    assert np.all(np.abs(np.linalg.norm(v, axis=1) - 1) < 1e-15)


@given(sto.relative_etas())
def test_relative_etas_are_positive_and_finite(eta):
    assert np.isfinite(eta) and eta > 0


@given(sto.approaching(1.0))
def test_approaching_is_near_the_point_but_never_at_it(x):
    assert x != 1.0 and 1e-16 < abs(x - 1.0) <= 0.1 + 1e-16


@settings(max_examples=300)
@given(st.data(), st.sampled_from(["any", "grazing", "near_critical"]),
       st.sampled_from([np.float64, np.float32]))
def test_rounded_grazing_directions_keep_d_dot_n_at_most_zero(data, band, dtype):
    # θ = 90° gives d·n = −6e-17 before rounding; rounded, it was once +1.29e-15
    d, n, eta = data.draw(sto.refraction_inputs(band=band, dtype=dtype))
    assert float(np.sum(d * n)) <= 0.0
    assert float(np.sum(d.astype(dtype) * n.astype(dtype))) <= 0.0
