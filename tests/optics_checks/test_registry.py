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
    render = {c.name for c in registry.select(["render"])}
    assert "render_light_total" in render
    assert "mirrors_image_count" in render  # every check that renders is primarily render
    assert [c.name for c in registry.select(["mirrors"])] == ["mirrors_image_count"]  # a tag


def test_a_group_selects_exactly_its_checks_not_those_merely_tagged_with_it():
    # the render checks that also carry "energy" are not the energy group
    energy = registry.select(["energy"])
    assert {c.group for c in energy} == {"energy"}
    assert {c.name for c in energy} == {"fresnel_golden", "fresnel_energy", "fresnel_near_special",
                                        "fresnel_reciprocity"}
    tagged = [c.name for c in registry.all_checks() if "energy" in c.groups[1:]]
    assert tagged and not set(tagged) & {c.name for c in energy}
    # a name that is no check's primary group is a tag, and selects the checks carrying it
    geometry = registry.select(["geometry"])
    assert geometry and all("geometry" in c.groups[1:] for c in geometry)
    assert {c.name for c in geometry} == \
        {c.name for c in registry.all_checks() if "geometry" in c.groups}


@pytest.mark.parametrize("only", [[""], [","], [" , "], ["", ""]])
def test_a_selection_naming_nothing_is_an_error(only):
    with pytest.raises(registry.EmptySelection, match="names no check or group"):
        registry.select(only)


def test_discovery_imports_every_check_module():
    """A module under the check packages is found without being listed anywhere: every
    module that declares a check is one discovery imports, and every check is registered."""
    import importlib
    import pkgutil
    import re
    from pathlib import Path

    found = set(registry.check_modules())
    declaring = set()
    for pkg in registry.CHECK_PACKAGES:
        mod = importlib.import_module(pkg)
        for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
            path = Path(importlib.util.find_spec(info.name).origin)
            if re.search(r"^@check\(", path.read_text(encoding="utf-8"), re.M):
                declaring.add(info.name)
    assert declaring and declaring <= found
    modules = {c.func.__module__ for c in registry.all_checks()}
    assert declaring <= modules


def test_a_check_module_outside_the_hand_kept_list_is_discovered(tmp_path, monkeypatch):
    """A new module dropped into a check package registers its checks, listed nowhere."""
    import sys

    pkg = tmp_path / "extra_checks"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "new_module.py").write_text(
        "from optics_checks.registry import check\n"
        "from optics_checks.results import Outcome\n"
        "@check('zz_discovered', 'zz_new', {'reflect'}, 'a check nobody listed')\n"
        "def zz(subject):\n"
        "    return Outcome(True)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "CHECK_PACKAGES", (*registry.CHECK_PACKAGES, "extra_checks"))
    try:
        assert "extra_checks.new_module" in registry.check_modules()
        names = [c.name for c in registry.all_checks()]
        assert names[-1] == "zz_discovered"  # unlisted modules come after the listed ones
        assert [c.name for c in registry.select(["zz_new"])] == ["zz_discovered"]
    finally:
        registry._REGISTRY.pop("zz_discovered", None)
        for m in [m for m in sys.modules if m.startswith("extra_checks")]:
            del sys.modules[m]


def test_old_and_context_style_checks_both_run(tmp_path):
    from optics_checks.context import RunContext
    from optics_checks.results import Outcome

    seen = {}

    def old(subject):
        return Outcome(True, message="old")

    def new(subject, ctx):
        seen["ctx"] = ctx
        return Outcome(True, message=f"seeds {ctx.seeds_for((1, 2))}")

    ctx = RunContext(artifacts=tmp_path, seeds=(7, 8), spec="mod:obj")
    subject = Subject(object(), "x")
    a = registry.run_check(registry.Check("a", ("g",), frozenset(), "", old), subject, None, ctx)
    b = registry.run_check(registry.Check("b", ("g",), frozenset(), "", new, 2, (1, 2)),
                           subject, None, ctx)
    assert a.message == "old" and b.message == "seeds (7, 8)" and seen["ctx"] is ctx
    assert a.reproduce == "optics-checks run --impl mod:obj --only a"
    assert b.reproduce == "optics-checks run --impl mod:obj --only b --seeds 7,8"


def test_seeds_are_validated_against_the_checks_own_sets():
    from optics_checks.context import SeedError

    assert registry.validate_seeds("5,6,7,8") == (5, 6, 7, 8)
    assert registry.validate_seeds([5, 6, 7, 8]) == (5, 6, 7, 8)
    for bad, why in (("1,2,3", "expected 4 seeds"), ("1,x,3,4", "seed 2 must be an integer"),
                     ("", "got none"), ("-1,2,3,4", r"seed 1 must be in \[0")):
        with pytest.raises(SeedError, match=why):
            registry.validate_seeds(bad)


def test_the_render_cache_belongs_to_the_context_not_to_the_module(tmp_path):
    """Two runs with two contexts render twice; one context renders a scene once."""
    from optics_checks import scenes
    from optics_checks.checks import _imaging
    from optics_checks.context import RunContext

    calls = []

    class Counting:
        def render(self, path, w, h):
            calls.append(path)
            return np.zeros((h, w, 3))

    sc = scenes.scene(scenes.camera((0, -5, 1), (0, 0, 0), (0, 0, 1), 40),
                      scenes.image(4, 3), materials={}, objects=[], lights=[])
    for _ in range(2):
        s = Subject(Counting(), "c")
        RunContext(artifacts=tmp_path).bind(s)
        _imaging.render_all(s, {"a": sc})
        _imaging.render_all(s, {"a": sc})
    assert len(calls) == 2
    # one context moved to another subject forgets the first one's images
    ctx = RunContext(artifacts=tmp_path)
    for _ in range(2):
        s = Subject(Counting(), "d")
        ctx.bind(s)
        _imaging.render_all(s, {"a": sc})
    assert len(calls) == 4
    assert not [n for n in vars(_imaging) if n.isupper() and "CACHE" in n]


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
