import numpy as np
import pytest

from optics_checks.protocol import (
    Implementation,
    ImplementationError,
    ProtocolError,
    Subject,
    capabilities,
    load_implementation,
    precision,
    unit_roundoff,
)


class OnlyReflect:
    def reflect(self, d, n):
        return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n


class WrongShape:
    def reflect(self, d, n):
        return d.T


def test_capabilities_are_the_callable_protocol_members(reference):
    assert capabilities(OnlyReflect()) == {"reflect"}
    assert {"reflect", "refract", "fresnel", "sample_sphere"} <= capabilities(reference)
    assert isinstance(reference, Implementation)


def test_precision_defaults_to_float64_and_scales_the_unit_roundoff():
    assert precision(OnlyReflect()) == np.float64
    assert unit_roundoff(np.dtype(np.float32)) == 2.0**-24
    assert unit_roundoff(np.dtype(np.float64)) == 2.0**-53


def test_precision_rejects_other_dtypes():
    class Half(OnlyReflect):
        dtype = np.float16

    with pytest.raises(ImplementationError, match="float32 or float64"):
        precision(Half())


def test_subject_rounds_inputs_to_the_working_precision():
    class F32(OnlyReflect):
        dtype = np.float32

    s = Subject(F32())
    x = s.exact([0.1])
    assert x.dtype == np.float64 and x[0] == float(np.float32(0.1))


def test_subject_rejects_wrong_output_shapes():
    d = np.array([[0.0, 0.0, -1.0]] * 4)
    with pytest.raises(ProtocolError, match=r"expected shape \(4, 3\)"):
        Subject(WrongShape()).reflect(d, -d)


@pytest.mark.parametrize("spec, message", [
    ("", "empty"),
    ("no_such_module_xyz:thing", "cannot import module"),
    ("optics_checks.controls:NoSuchThing", "has no attribute"),
    ("numpy:linalg", "provides none of"),
])
def test_load_implementation_explains_bad_specs(spec, message):
    with pytest.raises(ImplementationError, match=message):
        load_implementation(spec)


def test_load_implementation_resolves_short_names_and_instantiates_classes():
    impl = load_implementation("reference")
    assert type(impl).__name__ == "ReferenceAdapter"
    assert type(load_implementation("optics_checks.controls:SchlickFresnel")).__name__ == \
        "SchlickFresnel"


def test_reference_adapter_uses_n_by_3_arrays(reference):
    d = np.array([[0.6, 0.0, -0.8], [0.0, 0.0, -1.0]])
    n = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    assert np.allclose(reference.reflect(d, n), [[0.6, 0.0, 0.8], [0.0, 0.0, 1.0]])
    t, tir = reference.refract(d, n, 1.0)
    assert t.shape == (2, 3) and tir.shape == (2,) and np.allclose(t, d)
    assert reference.sample_sphere(np.zeros((5, 2))).shape == (5, 3)
