"""The command line never imports the implementation (its child does), nor the tracer."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

PROBE = textwrap.dedent("""
    import json, sys
    from optics_checks.cli import _parser, main
    _parser()
    after_parser = [m for m in sys.modules if m.startswith("reference_tracer")]
    code = main(sys.argv[1:]) if len(sys.argv) > 1 else None
    names = list(sys.modules)
    print(json.dumps({"after_parser": after_parser, "code": code, "modules": names}))
""")


def probe(tmp_path, *argv):
    (tmp_path / "tiny_impl.py").write_text(
        "import numpy as np\n"
        "def reflect(d, n):\n"
        "    d, n = np.asarray(d), np.asarray(n)\n"
        "    return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n\n", encoding="utf-8")
    proc = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True,
                          cwd=tmp_path, check=False, env={"PYTHONPATH": str(tmp_path),
                                                          "PATH": "/usr/bin:/bin"})
    assert proc.stdout, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_building_the_parser_imports_no_tracer_module(tmp_path):
    assert probe(tmp_path)["after_parser"] == []


@pytest.mark.slow
def test_run_never_imports_the_implementation_in_its_own_process(tmp_path):
    out = probe(tmp_path, "run", "--impl", "tiny_impl", "--only", "reflection")
    mods = out["modules"]
    assert out["code"] == 0  # the child loaded tiny_impl: its reflect passed the checks
    assert "tiny_impl" not in mods
    assert not [m for m in mods if m.startswith("reference_tracer")]
    assert [m for m in mods if m.startswith("optics_checks.checks")]


@pytest.mark.slow
def test_the_reference_tracer_runs_in_the_child_only(tmp_path):
    out = probe(tmp_path, "run", "--impl", "reference", "--only", "reflection")
    assert out["code"] == 0
    assert not [m for m in out["modules"] if m.startswith("reference_tracer")]


def test_the_checks_import_no_scipy_until_a_check_needs_it(tmp_path):
    # scipy.stats alone was ~1 s of CPU (80 % of importing the checks) in every
    # optics-checks process, campaign worker and test subprocess; the checks import it
    # where they use it
    out = probe(tmp_path, "list")
    assert out["code"] == 0
    assert [m for m in out["modules"] if m.startswith("optics_checks.checks.")]
    assert not [m for m in out["modules"] if m == "scipy" or m.startswith("scipy.")]
