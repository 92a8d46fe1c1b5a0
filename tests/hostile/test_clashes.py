"""No output is an input or another output (docs/hostile-input.md, "Outputs"): every
command refuses such a command line with one line and exit 2 before doing any work, and
the input is left byte for byte as it was. The same file is recognised however it is
spelt: the same name, ``./name``, an absolute path, ``dir/../name``, a symbolic link to
it, a hard link to it."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from . import harness

ROOT = Path(__file__).resolve().parents[2]
SNELL = ROOT / "optics_checks" / "lab" / "data" / "snell_acrylic.csv"


def _spell(d: Path, name: str, how: str) -> str:
    """Another spelling of ``d/name`` (creating the link it needs)."""
    if how == "same":
        return name
    if how == "dot":
        return f"./{name}"
    if how == "absolute":
        return str(d / name)
    if how == "dotdot":
        (d / "sub").mkdir(exist_ok=True)
        return f"sub/../{name}"
    if how == "symlinked dir":
        if not (d / "alias").exists():
            os.symlink(d, d / "alias")
        return f"alias/{name}"
    if how == "hard link":
        link = d / f"hard-{name}"
        if not link.exists():
            os.link(d / name, link)
        return link.name
    raise ValueError(how)


SPELLINGS = ("same", "dot", "absolute", "dotdot", "symlinked dir", "hard link")


def _files(d: Path) -> None:
    (d / "s.toml").write_text(harness.TINY_SCENE)
    (d / "scene.png").write_text(harness.TINY_SCENE)  # a TOML scene with a .png name
    shutil.copy(SNELL, d / "d.csv")
    shutil.copy(SNELL, d / "d.png")  # a CSV whose default plot name is itself


def _tracer(argv):
    from reference_tracer.cli import main

    return main(argv)


def _checks(argv):
    from optics_checks.cli import main

    return main(argv)


#: (command, argv with {X} for the clashing spelling, the input it names, program)
CASES = [
    (_tracer, ["render", "s.toml", "-o", "{X}", "--width", "4", "--height", "3"], "s.toml"),
    (_tracer, ["render", "s.toml", "--stats-json", "{X}", "-o", "o.png"], "s.toml"),
    (_tracer, ["render", "s.toml", "--preview", "{X}", "-o", "o.png"], "s.toml"),
    (_tracer, ["render", "{X}"], "scene.png"),  # the default output is SCENE.png
    (_tracer, ["povray", "s.toml", "--export-only", "--pov", "{X}"], "s.toml"),
    (_tracer, ["povray", "s.toml", "-o", "{X}"], "s.toml"),
    (_tracer, ["compare", "d.png", "s.toml", "--heatmap", "{X}"], "d.png"),
    (_checks, ["lab", "snell", "d.csv", "--json-file", "{X}"], "d.csv"),
    (_checks, ["lab", "snell", "d.csv", "--plot", "{X}"], "d.csv"),
    (_checks, ["lab", "snell", "{X}"], "d.png"),  # the default plot is DATA.png
    (_checks, ["campaign", "{X}", "--out", "."], "d.csv"),  # hypothetical: summary.csv
]


@pytest.mark.parametrize("how", SPELLINGS)
@pytest.mark.parametrize("case", range(len(CASES)), ids=lambda k: " ".join(CASES[k][1][:3]))
def test_an_output_onto_an_input_is_refused(tmp_path, case, how):
    main, argv, target = CASES[case]
    _files(tmp_path)
    if argv[1] == "{X}" and argv[0] == "campaign":
        shutil.copy(tmp_path / "d.csv", tmp_path / "summary.csv")
        target = "summary.csv"
    spelt = _spell(tmp_path, target, how)
    argv = [a.replace("{X}", spelt) for a in argv]
    before = (tmp_path / target).read_bytes()
    prog = "optics-checks" if main is _checks else "reference-tracer"
    out = harness.command_outcome(main, argv, tmp_path, prog)
    assert out.kind == harness.REJECTED, out.detail
    assert "input" in out.detail, out.detail
    assert (tmp_path / target).read_bytes() == before


@pytest.mark.parametrize("main, argv", [
    (_tracer, ["render", "s.toml", "-o", "a.png", "--preview", "{X}"]),
    (_tracer, ["render", "s.toml", "-o", "a.png", "--stats-json", "{X}"]),
    (_tracer, ["povray", "s.toml", "-o", "a.png", "--pov", "{X}"]),
    (_checks, ["lab", "snell", "d.csv", "--plot", "a.png", "--json-file", "{X}"]),
    (_checks, ["run", "--impl", "reference", "--only", "snell", "--json", "a.png",
               "--junit", "{X}"]),
], ids=lambda v: v if isinstance(v, str) else "")
@pytest.mark.parametrize("how", ["same", "dot", "absolute", "symlinked dir"])
def test_two_outputs_onto_one_file_are_refused(tmp_path, main, argv, how):
    _files(tmp_path)
    spelt = {"same": "a.png", "dot": "./a.png", "absolute": str(tmp_path / "a.png"),
             "symlinked dir": _spell(tmp_path, "a.png", "symlinked dir")}[how]
    argv = [a.replace("{X}", spelt) for a in argv]
    prog = "optics-checks" if main is _checks else "reference-tracer"
    out = harness.command_outcome(main, argv, tmp_path, prog)
    assert out.kind == harness.REJECTED, out.detail
    assert "name the same file" in out.detail


def test_a_distinct_output_is_still_accepted(tmp_path):
    """Control: the refusal is about identity, not about names that look alike."""
    _files(tmp_path)
    out = harness.command_outcome(_tracer, ["render", "s.toml", "-o", "s.toml.png", "-q"],
                                  tmp_path, "reference-tracer", expect_written=("s.toml.png",))
    assert out.kind == harness.ACCEPTED, out.detail


def test_refuse_clashes_compares_files_not_names(tmp_path):
    from safe_io import PathClash, refuse_clashes

    (tmp_path / "a").write_text("x")
    os.link(tmp_path / "a", tmp_path / "b")
    with pytest.raises(PathClash, match="input IN"):
        refuse_clashes([("IN", tmp_path / "a")], [("--out", tmp_path / "b")])
    refuse_clashes([("IN", tmp_path / "a")], [("--out", tmp_path / "c"), ("--x", None)])
    with pytest.raises(PathClash, match="--y and --out name the same file"):
        refuse_clashes([], [("--out", tmp_path / "new"), ("--y", tmp_path / "." / "new")])


def test_run_outputs_may_not_overwrite_the_implementation_or_the_report(tmp_path):
    (tmp_path / "mine.py").write_text(
        "import numpy as np\n"
        "def reflect(d, n):\n"
        "    return d - 2 * np.sum(d * n, axis=1, keepdims=True) * n\n")
    for argv, needle in (
            (["run", "--impl", "mine", "--only", "reflection", "--json", "mine.py"],
             "is the input --impl"),
            (["run", "--impl", "mine", "--only", "reflection", "--junit", "r/index.html",
              "--report", "r"], "name the same file")):
        (tmp_path / "r").mkdir(exist_ok=True)
        out = harness.command_outcome(_checks, argv, tmp_path, "optics-checks")
        assert out.kind == harness.REJECTED and needle in out.detail, out.detail
