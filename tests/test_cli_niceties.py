"""Command-line niceties of both tools (issue 28, item 5): --version and __version__,
"did you mean" for --impl and --only, the current directory importable for --impl, help
text without RST markup, and compare's --fail/--failpercent/--warn gate."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent
ROOT = ROOT.parent
BIN = Path(sys.executable).parent
VERSION = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"][
    "version"]


def run(tool: str, *argv: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN / tool), *argv], capture_output=True, text=True,
                          timeout=300, cwd=cwd)


@pytest.mark.parametrize("tool", ["reference-tracer", "optics-checks"])
def test_version(tool):
    import optics_checks
    import reference_tracer

    assert reference_tracer.__version__ == optics_checks.__version__ == VERSION
    p = run(tool, "--version")
    assert p.returncode == 0 and p.stdout == f"{tool} {VERSION}\n"


HELPS = [("reference-tracer", ()), ("reference-tracer", ("render",)),
         ("reference-tracer", ("povray",)), ("reference-tracer", ("compare",)),
         ("reference-tracer", ("golden",)), ("optics-checks", ()), ("optics-checks", ("run",)),
         ("optics-checks", ("campaign",)), ("optics-checks", ("lab",)),
         ("optics-checks", ("lab", "snell")), ("optics-checks", ("lab", "prism"))]


@pytest.mark.parametrize("tool, sub", HELPS, ids=lambda v: " ".join(v) if v else "")
@pytest.mark.slow  # real CLI processes
def test_help_is_plain_text(tool, sub):
    p = run(tool, *sub, "--help")
    assert p.returncode == 0
    assert not re.search(r"``|:[a-z]+:`", p.stdout), p.stdout


def test_plain_strips_markup():
    from optics_checks.messages import plain

    assert plain("``optics-checks``: see :func:`~a.b.c` and :mod:`x`") == \
        "optics-checks: see a.b.c and x"


@pytest.mark.parametrize("argv, hint", [
    (["run", "--impl", "refrence"], "did you mean 'reference'?"),
    (["run", "--impl", "reference", "--only", "snel"], "did you mean 'snell'?"),
    (["run", "--impl", "optics_checks.peers:Textbok"], "did you mean 'Textbook'?"),
])
def test_did_you_mean(argv, hint):
    import contextlib
    import io

    from optics_checks.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        assert main(argv) == 2
    assert hint in err.getvalue() and err.getvalue().count("\n") == 1


def test_no_suggestion_for_a_far_name():
    from optics_checks.messages import did_you_mean

    assert did_you_mean("zzzz", ["reference", "povray"]) == ""


@pytest.mark.slow  # a real optics-checks process
def test_a_module_in_the_current_directory_is_found(tmp_path):
    (tmp_path / "mine.py").write_text(
        "import numpy as np\n"
        "def reflect(d, n):\n"
        "    return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n\n")
    p = run("optics-checks", "run", "--impl", "mine", "--only", "reflection", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "5 passed" in p.stdout


def test_the_hint_when_the_current_directory_is_not_on_the_path(tmp_path, monkeypatch):
    """The library call (not the command line) says why ./mine.py was not found."""
    from optics_checks.protocol import ImplementationError, load_implementation

    (tmp_path / "mine2.py").write_text("def reflect(d, n):\n    return d\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", str(tmp_path))])
    with pytest.raises(ImplementationError, match="not on the import path"):
        load_implementation("mine2")


def _pair(tmp_path, delta: float, n_bad: int):
    from reference_tracer.image import write_png16

    a = np.full((10, 10, 3), 0.5)
    b = a.copy()
    b.reshape(-1, 3)[:n_bad] += delta
    write_png16(tmp_path / "a.png", a)
    write_png16(tmp_path / "b.png", b)


def _compare(tmp_path, monkeypatch, capsys, argv) -> tuple[int, str, str]:
    """``reference-tracer compare a.png b.png ARGV`` in this process, from ``tmp_path``:
    (exit status, stdout, stderr). The console script's own process is tested by
    ``test_version`` and tests/reference_tracer/test_cli.py; the gate is ``main``'s."""
    from reference_tracer.cli import main

    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    try:
        code = main(["compare", "a.png", "b.png", *argv])
    except SystemExit as e:  # argparse's one-line error (``OneLineParser.error``)
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("argv, code, needle", [
    ([], 1, "exact-subset tolerance: FAIL"),  # the default gate: 1e-3 on every pixel
    (["--fail", "0.01"], 0, "thresholds: PASS"),
    (["--fail", "0.001", "--failpercent", "4"], 0, "thresholds: PASS"),
    (["--fail", "0.001", "--failpercent", "2"], 1, "thresholds: FAIL"),
    (["--failpercent", "5"], 0, "beyond --fail 0.001  3 pixels (3.000 %"),
    (["--fail", "1", "--warn", "2lsb"], 0, "beyond --warn 3.0518e-05  3 pixels  WARNING"),
])
def test_compare_thresholds(tmp_path, monkeypatch, capsys, argv, code, needle):
    _pair(tmp_path, 0.002, 3)
    status, out, err = _compare(tmp_path, monkeypatch, capsys, argv)
    assert status == code, out + err
    assert needle in out


@pytest.mark.parametrize("argv", [["--fail", "-1"], ["--fail", "nan"], ["--failpercent", "101"],
                                  ["--warn", "x"]])
def test_compare_threshold_options_are_checked(tmp_path, monkeypatch, capsys, argv):
    _pair(tmp_path, 0.002, 3)
    status, _, err = _compare(tmp_path, monkeypatch, capsys, argv)
    assert status == 2 and err.count("\n") == 1 and argv[0] in err
