"""Hostile lab CSVs: extreme but finite numbers, sizes, non-regular files, and the
progress bar of long files.

Each extreme value from the issue is either rejected on one line naming the row and
column (exit 2), or gives a correct, finite result.
"""

from __future__ import annotations

import json
import os
import sys

import pytest

from optics_checks.cli import main
from optics_checks.lab import data as lab_data

from .harness import ACCEPTED, REJECTED, command_outcome


def run(tmp_path, command: str, text: str | bytes, *extra: str):
    p = tmp_path / "data.csv"
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    return command_outcome(main, ["lab", command, str(p), "--no-plot", *extra], tmp_path,
                           "optics-checks lab")


@pytest.mark.parametrize("command,text,message", [
    ("critical", "critical_deg\n1e-200\n42\n", "critical_deg 1e-200 is outside [0.001, 90]"),
    ("critical", "critical_deg,critical_err_deg\n42,1e-300\n",
     "critical_err_deg '1e-300' must be from 1e-06 to 90 degrees"),
    ("mirrors", "angle_deg,images\n1e-307,3\n", "angle_deg 1e-307 is outside [0.001, 180]"),
    ("mirrors", "angle_deg,images\n90,1e20\n", "images '1e20' is not a whole number from 0"),
    ("snell", "incidence_deg,refraction_deg,incidence_err_deg\n30,19,1e-300\n",
     "incidence_err_deg '1e-300' must be from 1e-06"),
    ("snell", "incidence_deg,refraction_deg,refraction_err_deg\n30,19,1e308\n",
     "refraction_err_deg '1e308' must be from 1e-06"),
    ("snell", "incidence_deg,refraction_deg\n30," + "9" * 5000 + "\n", "is not a finite number"),
    ("snell", "incidence_deg,refraction_deg\n30,\x1b[31m\n", "'\\x1b[31m' is not a number"),
    ("snell", b"incidence_deg,refraction_deg\n30,19\xff\n", "not UTF-8 text"),
    ("snell", 'incidence_deg,refraction_deg\n30,"19\n', "not a readable CSV file"),
])
def test_extreme_values_are_rejected_on_one_line(tmp_path, command, text, message):
    out = run(tmp_path, command, text)
    assert out.kind == REJECTED, out.detail
    assert message in out.detail


@pytest.mark.parametrize("command,text", [
    ("snell", "incidence_deg,refraction_deg\n1e-307,1e-307\n30,19.47\n"),
    ("snell", "incidence_deg,refraction_deg,incidence_err_deg,refraction_err_deg\n"
              "30,19.47,1e-6,1e-6\n45,28.13,90,90\n"),
    ("critical", "critical_deg,critical_err_deg\n0.001,1e-6\n"),
    ("critical", "critical_deg\n90\n89.999\n"),
    ("mirrors", "angle_deg,images\n0.001,359999\n"),
])
def test_extreme_values_in_range_give_finite_results(tmp_path, command, text):
    out = run(tmp_path, command, text, "--json")
    assert out.kind == ACCEPTED, out.detail


def test_critical_angle_at_the_minimum_gives_the_right_index(tmp_path, capsys):
    p = tmp_path / "c.csv"
    p.write_text("critical_deg,critical_err_deg\n0.001,1e-6\n")
    assert main(["lab", "critical", str(p), "--no-plot", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    import math

    assert res["n"] == pytest.approx(1 / math.sin(math.radians(0.001)), rel=1e-9)


@pytest.mark.parametrize("kind", ["fifo", "dev_zero", "too_big"])
def test_non_regular_or_huge_files(tmp_path, kind, monkeypatch):
    p = tmp_path / "data.csv"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "too_big":
        monkeypatch.setattr(lab_data, "MAX_CSV_BYTES", 100)
        p.write_text("critical_deg\n" + "42\n" * 100)
    else:
        p = "/dev/zero"
    with pytest.raises(lab_data.LabDataError, match="not a regular file|over the limit"):
        lab_data.read_table(p, lab_data.CRITICAL_COLUMNS)


def test_row_cap(tmp_path, monkeypatch):
    monkeypatch.setattr(lab_data, "MAX_ROWS", 5)
    p = tmp_path / "data.csv"
    p.write_text("critical_deg\n" + "42\n" * 6)
    with pytest.raises(lab_data.LabDataError, match="6 data rows, over the limit of 5"):
        lab_data.read_table(p, lab_data.CRITICAL_COLUMNS)


def test_progress_bar_on_a_terminal_only(tmp_path, monkeypatch, capsys):
    p = tmp_path / "data.csv"
    p.write_text("critical_deg\n" + "42\n" * 20_000)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    lab_data.read_table(p, lab_data.CRITICAL_COLUMNS)
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    import tqdm

    real = tqdm.tqdm
    seen = {}

    def spy(*a, **k):
        seen.update(k)
        return real(*a, **{**k, "delay": 0})

    monkeypatch.setattr(tqdm, "tqdm", spy)
    table = lab_data.read_table(p, lab_data.CRITICAL_COLUMNS)
    assert len(table.rows) == 20_000
    assert seen["total"] == 20_000 and seen["unit"] == "row"
    assert "reading data.csv" in capsys.readouterr().err


@pytest.mark.parametrize("target", ["fifo", "link", "nodir/x.json"])
def test_bad_json_file_leaves_no_plot(tmp_path, target):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "victim").write_text("keep")
    os.symlink(tmp_path / "victim", tmp_path / "link")
    p = tmp_path / "data.csv"
    p.write_text("critical_deg\n41.5\n42\n")
    out = command_outcome(main, ["lab", "critical", str(p), "--plot", str(tmp_path / "p.png"),
                                 "--json-file", str(tmp_path / target)], tmp_path,
                          "optics-checks lab")
    assert out.kind == REJECTED, out.detail
    assert not (tmp_path / "p.png").exists() and (tmp_path / "victim").read_text() == "keep"


def test_run_json_to_a_device_is_refused_before_any_check(tmp_path, monkeypatch):
    from optics_checks import registry

    def never(*a, **k):
        raise AssertionError("checks ran before the output was checked")

    monkeypatch.setattr(registry, "run_checks", never)
    out = command_outcome(main, ["run", "--impl", "reference", "--json", "/dev/null"],
                          tmp_path, "optics-checks")
    assert out.kind == REJECTED and "character device" in out.detail
