"""Golden images: POV-Ray reproduces every stored image, and the tracer matches it.

Needs POV-Ray; skipped (with the install command) where it is missing. CI always has it.
"""

from __future__ import annotations

import shutil

import pytest

from reference_tracer.povray import golden

NO_POVRAY = "POV-Ray not installed: run `sudo apt-get install -y povray`"
needs_povray = pytest.mark.skipif(shutil.which("povray") is None, reason=NO_POVRAY)

CASES = golden.read_manifest().cases


@pytest.mark.slow  # renders the golden cases
def test_manifest_lists_generated_files():
    assert len(CASES) >= 20
    for c in CASES:
        pov, png = c.paths(golden.DEFAULT_ROOT)
        assert pov.is_file() and png.is_file(), c.name
        assert golden.sha256(png) == c.sha256, c.name
        assert c.command.startswith("povray -D -A +WT1 +FN16 File_Gamma=1.0"), c.name


def test_prism_cases_have_total_internal_reflection():
    tir = {c.name: c.povray_tir_rays for c in CASES if c.name.startswith("prism")}
    assert max(tir.values()) > 300, tir


@needs_povray
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
@pytest.mark.slow
def test_golden_case(case):
    r = golden.check_case(case)
    assert not r.problems, r.problems
    assert r.povray_lsb is not None and r.povray_lsb <= golden.POVRAY_REPRO_LSB
    assert r.comparison.passed, r.comparison.report()
    if r.emulated is not None:
        assert r.emulated.passed, r.emulated.report()


def test_golden_cli_rejects_unknown_case(capsys):
    from reference_tracer.cli import main

    assert main(["golden", "check", "no_such_case"]) == 2
    assert "unknown golden case" in capsys.readouterr().err


def test_manifest_round_trips_through_its_writer(tmp_path):
    """write_manifest (tomli-w) writes back exactly what read_manifest read."""
    m = golden.read_manifest()
    golden.write_manifest(m, tmp_path)
    assert golden.read_manifest(tmp_path) == m
    assert (tmp_path / "manifest.toml").read_text(encoding="utf-8") == \
        (golden.DEFAULT_ROOT / "manifest.toml").read_text(encoding="utf-8")
