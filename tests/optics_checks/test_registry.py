import numpy as np
import pytest

from optics_checks import registry
from optics_checks.protocol import Subject


def test_groups_and_names_select_checks():
    names = {c.name for c in registry.select(["snell"])}
    assert names == {"snell_law", "snell_coplanar", "snell_unit", "snell_reversible",
                     "snell_oracle", "snell_near_special"}
    both = registry.select(["tir_condition,fresnel_golden"])
    assert [c.name for c in both] == ["tir_condition", "fresnel_golden"]
    assert {"mirrors_image_count", "render_light_total"} <= \
        {c.name for c in registry.select(["render"])}


def test_unknown_names_are_rejected_with_the_valid_ones():
    with pytest.raises(KeyError, match="groups: reflection, snell"):
        registry.select(["nope"])


def test_every_check_has_a_description_and_known_capabilities():
    from optics_checks.protocol import CAPABILITIES, DECLARED_CAPABILITIES

    for c in registry.all_checks():
        assert c.description and c.requires <= set(CAPABILITIES) | set(DECLARED_CAPABILITIES)


def test_missing_capabilities_skip_and_exceptions_become_errors():
    class Broken:
        def reflect(self, d, n):
            raise RuntimeError("boom")

    results = {r.name: r for r in registry.run_checks(Broken(), ["reflection", "snell"])}
    assert results["snell_law"].status == "skipped"
    assert "lacks refract" in results["snell_law"].message
    assert results["reflection_angle"].status == "error"
    assert "RuntimeError: boom" in results["reflection_angle"].message
    assert not results["reflection_angle"].ok


def test_sidak_count_does_not_depend_on_the_selection():
    from optics_checks.checks.sampling import ALPHA, LEGENDRE_VAR, SAMPLE_SEEDS, sidak_alpha

    m = registry.statistical_test_count()
    assert m == len(SAMPLE_SEEDS) + len(LEGENDRE_VAR) + 2  # χ² per seed, P1, P2, azimuth, z–φ
    assert sidak_alpha() == pytest.approx(1 - (1 - ALPHA) ** (1 / m))


def test_checks_accept_a_subject_directly(reference):
    (r,) = registry.run_checks(Subject(reference, "named"), ["reflection_unit"])
    assert r.status == "passed" and r.cases > 1000 and np.isfinite(r.seconds)
