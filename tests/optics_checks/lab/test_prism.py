"""``optics-checks lab prism``: the minimum-deviation fit, its σ, bad input, JSON, --simulate."""

from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest

from optics_checks.cli import main
from optics_checks.lab.prism import (
    PrismRow,
    deviation,
    fit_prism,
    index_of,
    simulate_prism,
)
from optics_checks.lab.simulate import SimulationMismatch

#: One worker for the tests here (and in the other lab test file): the quick loop's only
#: matplotlib plots are in these two files, and a worker's first plot imports matplotlib and
#: loads its fonts (~0.5-0.9 CPU-s); under `pytest -n 2` each worker used to pay it.
pytestmark = pytest.mark.xdist_group("lab_plots")

DATA = resources.files("optics_checks.lab") / "data"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_minimum_deviation_formula_round_trips():
    a = math.radians(60.0)
    d = float(deviation(1.5, np.array(a)))
    assert math.degrees(d) == pytest.approx(37.180756, abs=1e-6)  # textbook value
    assert index_of(a, d) == pytest.approx(1.5, abs=1e-14)


def _rows(n, apexes, noise=0.0, rng=None, sigma_deg=1 / 60):
    out = []
    for k, a in enumerate(apexes):
        ar = math.radians(a)
        d = float(deviation(n, np.array(ar)))
        if noise:
            ar += rng.normal(0, math.radians(sigma_deg))
            d += rng.normal(0, math.radians(sigma_deg))
        s = math.radians(sigma_deg)
        out.append(PrismRow(k + 1, k + 2, ar, d, s, s, None))
    return out


def test_exact_data_give_the_index():
    res = fit_prism(_rows(1.6, [45.0, 60.0, 30.0]), True)
    assert res.n == pytest.approx(1.6, abs=1e-10)
    assert res.chi2 == pytest.approx(0.0, abs=1e-12)


@pytest.mark.slow  # 200 synthetic fits
def test_sigma_is_honest_over_synthetic_sets():
    rng = np.random.default_rng(7)
    pulls = []
    for _ in range(200):
        res = fit_prism(_rows(1.52, [60.0] * 5, noise=1, rng=rng), True)
        pulls.append((res.n - 1.52) / res.n_sigma)
    assert abs(np.mean(pulls)) < 0.25 and 0.8 < np.std(pulls) < 1.2


def test_example_data_fit_per_wavelength_and_cauchy(capsys, tmp_path):
    code, out, _ = run(capsys, "lab", "prism", DATA / "prism_bk7.csv", "--json", "--no-plot")
    assert code == 0
    rep = json.loads(out)
    assert rep["n"] is None and len(rep["wavelengths"]) == 3  # several: per wavelength
    by = {w["wavelength_nm"]: w for w in rep["wavelengths"]}
    for wl, n_true in ((486.1, 1.52238), (587.6, 1.51680), (656.3, 1.51432)):
        assert abs(by[wl]["n"] - n_true) < 4 * by[wl]["n_sigma"]
    assert 0.003 < rep["cauchy"]["C_um2"] < 0.006  # BK7: C ≈ 0.0042 µm²


def test_json_keys_match_the_other_fits(capsys, tmp_path):
    p = tmp_path / "d.csv"
    p.write_text("apex_deg,min_deviation_deg\n60,37.2\n60,37.25\n60,37.1\n")
    code, out, _ = run(capsys, "lab", "prism", p, "--json", "--no-plot")
    rep = json.loads(out)
    assert code == 0
    for key in ("command", "file", "n", "n_sigma", "fitted", "chi2", "dof", "chi2_reduced",
                "sigma_scaled", "reading_sigma_deg", "flagged", "rows", "plot"):
        assert key in rep
    assert rep["sigma_scaled"] is True and rep["chi2_reduced"] is None  # scatter-estimated
    assert rep["rows"][0]["n_row"] == pytest.approx(index_of(math.radians(60),
                                                             math.radians(37.2)))


@pytest.mark.parametrize(("text", "fragment"), [
    ("apex_deg,min_deviation_deg\n60,abc\n", "row 1 (line 2): min_deviation_deg 'abc'"),
    ("apex_deg,min_deviation_deg\n100,90\n", "row 1 (line 2): apex_deg + min_deviation_deg"),
    ("apex_deg\n60\n", "missing column 'min_deviation_deg'"),
    ("apex_deg,min_deviation_deg,colour\n60,37,red\n", "unknown column 'colour'"),
    ("apex_deg,min_deviation_deg\n60,37\n", "need at least 2"),
    ("apex_deg,min_deviation_deg,deviation_err_deg,wavelength_nm\n60,37,0.1,500\n60,37,0.1,\n",
     "wavelength_nm is empty"),
    ("apex_deg,min_deviation_deg,deviation_err_deg\n60,37,-1\n", "deviation_err_deg '-1'"),
])
def test_bad_files_exit_2_naming_row_and_column(capsys, tmp_path, text, fragment):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    code, out, err = run(capsys, "lab", "prism", p, "--no-plot")
    assert code == 2 and out == ""
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err


def test_simulate_traces_the_prism_and_catches_a_wrong_refraction(capsys):
    code, out, _ = run(capsys, "lab", "prism", DATA / "prism_bk7.csv", "--simulate",
                       "--no-plot")
    assert code == 0 and "tolerance 1e-09 rad: OK" in out
    res = fit_prism(_rows(1.5, [60.0, 45.0]), True)
    assert simulate_prism(res).worst_rad < 1e-12
    with pytest.raises(SimulationMismatch):
        simulate_prism(res, "optics_checks.controls:EtaInverted")


def test_plot_is_written(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    plot = tmp_path / "p.png"
    code, out, _ = run(capsys, "lab", "prism", DATA / "prism_bk7.csv", "--plot", plot)
    assert code == 0 and plot.stat().st_size > 1000
