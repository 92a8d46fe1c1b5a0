"""The lab command line: bad input (exit 2, row named), JSON, plots, --simulate, mirrors."""

from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from optics_checks.lab import add_lab_parser, run_lab
from optics_checks.lab.cli import main

#: One worker for the tests here (and in the other lab test file): the quick loop's only
#: matplotlib plots are in these two files, and a worker's first plot imports matplotlib and
#: loads its fonts (~0.5-0.9 CPU-s); under `pytest -n 2` each worker used to pay it.
pytestmark = pytest.mark.xdist_group("lab_plots")

DATA = resources.files("optics_checks.lab") / "data"
HEAD = "incidence_deg,refraction_deg,direction\n"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def csv(tmp_path, text, name="DATA.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


BAD = [  # (command, file text, expected message fragment)
    ("snell", HEAD + "10,6.7,in\n20,13,in\n30,abc,in\n",
     "row 3 (line 4): refraction_deg 'abc' is not a number"),
    ("snell", HEAD + "10,6.7,in\n95,40,in\n",
     "row 2 (line 3): incidence_deg 95 is outside [0, 90]"),
    ("snell", HEAD + "-5,3,in\n",
     "row 1 (line 2): incidence_deg -5 is outside [0, 90]"),
    ("snell", HEAD + "10,6.7,in\n20,13,sideways\n",
     "row 2 (line 3): direction 'sideways' must be 'in' or 'out'"),
    ("snell", HEAD + "10,6.7,in\n20,,in\n",
     "row 2 (line 3): refraction_deg is empty"),
    ("snell", HEAD + "10,6.7,in\n20,13\n",
     "row 2 (line 3): 2 fields, expected 3"),
    ("snell", HEAD + "10,nan,in\n",
     "row 1 (line 2): refraction_deg 'nan' is not a finite number"),
    ("snell", "incidence_deg,direction\n10,in\n",
     "header: missing column 'refraction_deg'"),
    ("snell", "incidence_deg,refraction_deg,incidence_deg\n1,2,3\n",
     "header: duplicate column 'incidence_deg'"),
    ("snell", "incidence_deg,refraction_deg,incidence_error\n1,2,3\n",
     "header: unknown column 'incidence_error'"),
    ("snell", "",
     "empty file"),
    ("snell", "# only a comment\n\n",
     "empty file"),
    ("snell", HEAD,
     "0 data rows, need at least 1"),
    ("snell", HEAD + "10,6.7,in\n",
     "1 row with a refracted ray, need at least 2 to fit n and estimate the scatter"),
    ("snell", HEAD + "50,,out\n60,,out\n",
     "0 rows with a refracted ray, need at least 2"),
    ("snell", "incidence_deg,refraction_deg,refraction_err_deg\n10,6.7,0\n",
     "row 1 (line 2): refraction_err_deg '0' must be from 1e-06 to 90 degrees"),
    ("critical", "critical_deg\n42\n0\n",
     "row 2 (line 3): critical_deg 0 is outside [0.001, 90]"),
    ("critical", "critical_deg\n42\n",
     "1 row, need at least 2"),
    ("mirrors", "angle_deg,images\n60,5\n45,seven\n",
     "row 2 (line 3): images 'seven' is not a number"),
    ("mirrors", "angle_deg,images\n60,5\n45,7.5\n",
     "row 2 (line 3): images '7.5' is not a whole number"),
    ("mirrors", "angle_deg,images,object_angle_deg\n60,5,70\n",
     "row 1 (line 2): object_angle_deg 70 must be between 0 and angle_deg 60"),
    ("mirrors", "angle_deg,images\n200,1\n",
     "row 1 (line 2): angle_deg 200 is outside [0.001, 180]"),
]


@pytest.mark.parametrize(("command", "text", "message"), BAD)
def test_bad_input_exit_2_with_row_and_column(tmp_path, capsys, command, text, message):
    p = csv(tmp_path, text)
    code, out, err = run(capsys, command, p, "--json-file", tmp_path / "out.json")
    assert code == 2 and out == ""
    assert message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert sorted(f.name for f in tmp_path.iterdir()) == ["DATA.csv"]  # no partial output


def test_missing_file(tmp_path, capsys):
    code, _, err = run(capsys, "snell", tmp_path / "nope.csv")
    assert code == 2 and "nope.csv: no such file" in err


def test_comments_blank_lines_and_semicolon_decimal_comma(tmp_path, capsys):
    p = csv(tmp_path, "# bench 2\nincidence_deg;refraction_deg\n\n10,0;6,7\n20;13,3\n30;abc\n")
    code, _, err = run(capsys, "snell", p, "--no-plot")
    assert code == 2 and "row 3 (line 6): refraction_deg 'abc'" in err
    p = csv(tmp_path, "Incidence_Deg ; Refraction_Deg\n10,0;6,7\n20;13,3\n30;19,6\n")
    code, out, _ = run(capsys, "snell", p, "--no-plot", "--json")
    assert code == 0 and abs(json.loads(out)["n"] - 1.49) < 0.03


@pytest.mark.slow  # real CLI processes
def test_snell_json_keys_and_plot(tmp_path, capsys):
    src = tmp_path / "snell_acrylic.csv"
    shutil.copy(DATA / "snell_acrylic.csv", src)
    code, out, _ = run(capsys, "snell", src, "--json", "--json-file", tmp_path / "r.json")
    assert code == 0
    doc = json.loads(out)
    assert {"n", "n_sigma", "chi2_reduced", "rows"} <= set(doc)
    assert json.loads((tmp_path / "r.json").read_text()) == doc
    assert doc["plot"] == str(tmp_path / "snell_acrylic.png")
    assert (tmp_path / "snell_acrylic.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(doc["rows"]) == 17 and all("flag" in r for r in doc["rows"])
    assert not [f for f in tmp_path.iterdir() if f.name.endswith(".tmp")]


def test_simulate_agrees_with_snell(capsys):
    code, out, _ = run(capsys, "snell", DATA / "snell_acrylic.csv", "--simulate", "--json",
                       "--no-plot")
    assert code == 0
    sim = json.loads(out)["simulation"]
    assert sim["worst_rad"] <= 1e-9
    traced = {r["row"]: r for r in sim["rows"]}
    assert [k for k, r in traced.items() if r["traced"] == "TIR"] == [15, 16, 17]
    assert all(r["diff_rad"] <= 1e-9 for r in sim["rows"])
    code, out, _ = run(capsys, "snell", DATA / "snell_acrylic.csv", "--simulate", "--n", "1.6",
                       "--no-plot")
    assert code == 0 and "tolerance 1e-09 rad: OK" in out


class _InvertedEta:
    """The reference tracer with its refractive ratio inverted: a wrong implementation."""

    def __init__(self):
        from optics_checks.adapters.reference import ReferenceAdapter

        self._ref = ReferenceAdapter()
        self.intersect, self.reflect = self._ref.intersect, self._ref.reflect

    def refract(self, d, n, eta):
        return self._ref.refract(d, n, 1.0 / np.asarray(eta))


def test_simulate_names_the_implementation_and_any_can_be_traced(capsys):
    code, out, _ = run(capsys, "snell", DATA / "snell_acrylic.csv", "--simulate", "--no-plot",
                       "--impl", "optics_checks.adapters.reference:ReferenceAdapter")
    assert code == 0 and "simulation: reference_tracer" in out


def test_simulate_rejects_an_inverted_refractive_ratio():
    from optics_checks.lab.simulate import SimulationMismatch, simulate
    from optics_checks.protocol import Subject

    with pytest.raises(SimulationMismatch, match="differs from Snell"):
        simulate([(1, "in", math.radians(30.0), None)], 1.5, Subject(_InvertedEta()))


def test_simulate_needs_intersect_refract_reflect(capsys):
    from optics_checks.lab.simulate import SimulationUnavailable, simulate
    from optics_checks.protocol import Subject

    class RefractOnly:
        def refract(self, d, n, eta):
            raise AssertionError("not called")

    with pytest.raises(SimulationUnavailable, match="lacks intersect, reflect"):
        simulate([(1, "in", 0.5, None)], 1.5, Subject(RefractOnly()))
    code, _, err = run(capsys, "snell", DATA / "snell_acrylic.csv", "--simulate", "--no-plot",
                       "--impl", "json")
    assert code == 2 and "bad --impl 'json'" in err and len(err.strip().splitlines()) == 1


def test_critical_json_and_simulate(tmp_path, capsys):
    code, out, _ = run(capsys, "critical", DATA / "critical_acrylic.csv", "--json",
                       "--simulate", "--plot", tmp_path / "c.png")
    doc = json.loads(out)
    assert code == 0 and {"n", "n_sigma", "chi2_reduced", "rows"} <= set(doc)
    assert doc["simulation"]["worst_rad"] <= 1e-9 and (tmp_path / "c.png").exists()


def test_mirrors_flags_only_the_miscounted_row(tmp_path, capsys):
    code, out, _ = run(capsys, "mirrors", DATA / "mirrors_hinged.csv", "--json", "--plot",
                       tmp_path / "m.png")
    assert code == 0
    rows = json.loads(out)["rows"]
    assert all({"expected", "measured", "flag"} <= set(r) for r in rows)
    assert [r["row"] for r in rows if r["flag"] != "ok"] == [6]
    by_angle = {(r["angle_deg"], r["object_angle_deg"]): r["expected"] for r in rows}
    assert by_angle[(50, 25)] == 8 and by_angle[(72, 36)] == 4 and by_angle[(72, 20)] == 5
    code, out, _ = run(capsys, "mirrors", DATA / "mirrors_hinged.csv", "--no-plot")
    assert "disagreements: row 6" in out


def test_plot_skipped_without_matplotlib(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    monkeypatch.setitem(sys.modules, "matplotlib.backends.backend_agg", None)
    code, out, err = run(capsys, "mirrors", DATA / "mirrors_hinged.csv", "--plot",
                         tmp_path / "m.png")
    assert code == 0 and "matplotlib is not installed" in err and "disagreements" in out
    assert not (tmp_path / "m.png").exists()


def test_unwritable_plot_is_a_clean_error(tmp_path, capsys):
    code, out, err = run(capsys, "mirrors", DATA / "mirrors_hinged.csv", "--plot",
                         tmp_path / "no" / "such" / "dir.png")
    assert code == 2 and out == "" and "cannot write plot" in err


def test_hook_into_a_parent_parser(capsys):
    parser = argparse.ArgumentParser(prog="optics-checks")
    sub = parser.add_subparsers(dest="command", required=True)
    add_lab_parser(sub)
    args = parser.parse_args(["lab", "mirrors", str(DATA / "mirrors_hinged.csv"), "--no-plot"])
    assert args.command == "lab" and run_lab(args) == 0
    assert "disagreements: row 6" in capsys.readouterr().out


@pytest.mark.slow  # a real process
def test_python_dash_m(tmp_path):
    p = csv(tmp_path, HEAD + "10,abc,in\n")
    r = subprocess.run([sys.executable, "-m", "optics_checks.lab", "snell", str(p)],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 2 and "row 1 (line 2): refraction_deg 'abc'" in r.stderr
    assert Path(p).with_suffix(".png").exists() is False
