"""Which pixels POV-Ray's distance tolerances may change, from the rays' roots alone."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from reference_tracer.povray import golden
from reference_tracer.povray.tolerances import (
    CONTACT_KINDS,
    POV_SHADOW_TOLERANCE,
    _shadow_contacts,
    contact_pixels,
)

from .injected import transparent_casts_no_shadow

CASES = {c.name: c for c in golden.read_manifest().cases}


def _scene(name):
    return CASES[name].load(golden.DEFAULT_ROOT)


@pytest.mark.parametrize(("roots", "t_max", "kind"), [
    ([5e-4, 2.0], 10.0, "shadow-start-1e-3"),  # a surface right at the shading point
    ([2.0, 9.9995], 10.0, "shadow-end-1e-3"),  # a surface right at the light
    ([2.0, 2.0004], 10.0, "shadow-gap-1e-3"),  # two crossings 4e-4 apart
])
def test_each_shadow_contact_kind(roots, t_max, kind):
    r = np.array(roots + [np.inf])[:, None]
    got = {k for k, v in _shadow_contacts(r, np.array([t_max])).items() if v[0]}
    assert got == {kind}


def test_shadow_rays_clear_of_every_tolerance_have_no_contact():
    tol = POV_SHADOW_TOLERANCE
    r = np.array([[-1.0, 3 * tol, 2.0, 2.0 + 3 * tol, np.inf]]).T  # negative: behind
    assert not any(v[0] for v in _shadow_contacts(r, np.array([1.0 + 2.0])).values())


def test_mirror_hinge_is_a_hit_contact_and_an_exact_case_has_none():
    hinge = contact_pixels(_scene("mirrors_60"))
    assert hinge.counts() == {k: (2 if k == "hit-1e-4" else 0) for k in CONTACT_KINDS}
    assert not contact_pixels(_scene("shadow_one")).any.any()


@pytest.mark.slow  # renders
def test_contacts_do_not_depend_on_shading(monkeypatch):
    """Flags come from roots only: a shadow-filter bug cannot create or hide one."""
    before = contact_pixels(_scene("reference")).flags
    transparent_casts_no_shadow(monkeypatch)
    assert np.array_equal(contact_pixels(_scene("reference")).flags, before)


@pytest.mark.slow
def test_every_excluded_pixel_is_justified_and_the_count_is_recorded():
    for name in ("reference", "shadow_two", "mirrors_60", "mirrors_30"):
        c = CASES[name]
        r = golden.check_case(c, povray=False)
        assert r.passed, (name, r.problems)
        assert r.unjustified == 0, name  # every differing pixel has a contact
        assert abs(r.excluded - c.excluded) <= golden.EXCLUDED_SLACK, name
        assert 0 < r.excluded <= r.contact, name
        assert r.emulated.passed, name  # emulating the tolerances explains them all


@pytest.mark.slow  # renders
def test_an_exclusion_count_that_grows_fails():
    c = CASES["reference"]
    r = golden.check_case(dataclasses.replace(c, excluded=c.excluded - 10), povray=False)
    assert not r.passed and "manifest records" in r.problems[0]


def test_multi_point_lights_have_shadow_masks():
    """agreement_mask once raised ValueError for a light with several points."""
    masks = {kind: golden.agreement_mask(_scene("area_grid_8"), kind)
             for kind in ("unlit", "no-transparent-crossing")}
    assert all(m.shape == (120, 160) for m in masks.values())
    unlit = masks["unlit"]  # (computed once: it was computed twice)
    assert 0 < np.count_nonzero(unlit) < unlit.size


def test_manifest_requires_exclusion_records_for_exact_contact(tmp_path):
    text = (golden.DEFAULT_ROOT / "manifest.toml").read_text(encoding="utf-8")
    first = text.index('excluded = ')
    line_end = text.index("\n", text.index("excluded_why", first))
    (tmp_path / "manifest.toml").write_text(text[:first] + text[line_end + 1:])
    with pytest.raises(ValueError, match="excluded"):
        golden.read_manifest(tmp_path)


def test_a_few_unexplained_pixels_fail_an_exact_case(monkeypatch):
    """The exact criterion alone lets 19 px of 19200 be off by up to 1e-3; a golden case
    does not: a pixel beyond 2/65535 needs a POV-Ray tolerance contact to explain it."""
    real = golden.render

    def nudged(scene, **kw):
        img, stats = real(scene, **kw)
        img = img.copy()
        img[60, 40:45] += 4.0 / 65535.0  # 5 px, 4 LSB: within 99.9 % and under 1e-3
        return img, stats

    monkeypatch.setattr(golden, "render", nudged)
    r = golden.check_case(CASES["attenuation"], povray=False)
    assert r.comparison.passed  # the bare criterion would pass
    assert not r.passed and r.unjustified == 5 and "no ray within" in r.problems[0]


def test_excluded_why_must_name_the_contact_kinds():
    c = CASES["mirrors_60"]
    assert golden.check_case(c, povray=False).passed
    vague = dataclasses.replace(c, excluded_why="rays reflected into the hinge")
    r = golden.check_case(vague, povray=False)
    assert not r.passed and "hit-1e-4" in r.problems[0]
