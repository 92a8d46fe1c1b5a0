"""The catalogue is complete, named and documented; list and README show every case."""

import re
from pathlib import Path

from optics_checks.cli import _list
from optics_checks.registry import select
from optics_checks.stability import CASES, FAMILIES, by_family
from optics_checks.stability.catalogue import OPT_IN_FAMILIES

README = Path(__file__).parents[3] / "docs" / "stability.md"


def test_at_least_30_named_documented_cases():
    assert len(CASES) >= 30
    assert len({c.id for c in CASES}) == len(CASES)
    for c in CASES:
        assert re.fullmatch(r"[a-z0-9]+(-[a-z0-9.]+)*", c.id), c.id
        assert c.why and c.source and c.quantity and c.bound and c.family in FAMILIES
    assert all(by_family(f) for f in FAMILIES)


def test_every_case_is_listed_by_the_cli_and_the_readme():
    listing = _list().replace("\n    ", " ")
    text = README.read_text(encoding="utf-8")
    for c in CASES:
        assert c.id in listing, c.id
        assert f"`{c.id}`" in text, c.id


def test_stability_group_selects_one_check_per_family():
    names = {c.name for c in select(["stability"])}
    assert names == {f"stability_{f}" for f in FAMILIES if f not in OPT_IN_FAMILIES}


def test_out_of_domain_cases_are_opt_in_only():
    # refract-normal-wrong-side feeds d·n > 0, which the protocol excludes: it lives in the
    # robustness group, run only when named.
    assert [c.id for c in by_family("robustness")] == ["refract-normal-wrong-side"]
    assert "robustness_refraction" not in {c.name for c in select(None)}
    assert {c.name for c in select(["robustness"])} == {"robustness_refraction"}
