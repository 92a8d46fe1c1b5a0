"""Image comparison statistics, tolerance and the compare subcommand."""

from __future__ import annotations

import numpy as np

from reference_tracer.cli import main
from reference_tracer.compare import LSB2, compare, heatmap
from reference_tracer.image import read_png, write_png16


def test_identical_images():
    a = np.random.default_rng(1).random((6, 8, 3))
    c = compare(a, a)
    assert c.max == 0 and c.passed and c.psnr == float("inf") and c.beyond == 0


def test_two_lsb_passes_three_fails_on_many_pixels():
    a = np.full((40, 40, 3), 0.5)
    b = a.copy()
    b[..., 0] += LSB2
    assert compare(a, b).passed
    b[:2, :, 0] += 1.0 / 65535.0  # 80 pixels of 1600 = 5 % at 3 LSB
    c = compare(a, b)
    assert c.beyond == 80 and not c.passed


def test_one_pixel_beyond_1e_3_fails_even_if_rare():
    a = np.zeros((100, 100, 3))
    b = a.copy()
    b[3, 4, 2] = 2e-3
    c = compare(a, b)
    assert c.fraction_within > 0.999 and c.beyond_max == 1 and not c.passed
    assert c.worst_pixel == (3, 4)


def test_mask_restricts_the_comparison():
    a = np.zeros((4, 4, 3))
    b = a.copy()
    b[0, 0] = 1.0
    mask = np.ones((4, 4), dtype=bool)
    mask[0, 0] = False
    c = compare(a, b, mask)
    assert c.compared == 15 and c.max == 0
    assert np.allclose(heatmap(a, b, mask)[0, 0], 0.2)


def test_an_empty_comparison_fails():
    """Comparing no pixel proves nothing: it must not read as a pass."""
    a = np.zeros((4, 4, 3))
    c = compare(a, a, np.zeros((4, 4), dtype=bool))
    assert c.compared == 0 and not c.passed and "FAIL" in c.report()


def test_cli_compare_writes_heatmap(tmp_path, capsys):
    a = np.zeros((3, 5, 3))
    b = a.copy()
    b[1, 2, 0] = 0.25
    write_png16(tmp_path / "a.png", a)
    write_png16(tmp_path / "b.png", b)
    # One pixel off by 0.25 > 1e-3: beyond tolerance, so exit 1 (and the report and
    # heat map are still written: a failing gate says why)
    assert main(["compare", str(tmp_path / "a.png"), str(tmp_path / "b.png"),
                 "--heatmap", str(tmp_path / "h.png")]) == 1
    out = capsys.readouterr().out
    assert "max |d|" in out and "PSNR" in out and "beyond 2/65535    1 pixels" in out
    assert "exact-subset tolerance: FAIL" in out
    h = read_png(tmp_path / "h.png")
    assert h.shape == (3, 5, 3) and h[1, 2].max() == 1.0 and h[0, 0].max() == 0.0


def test_cli_compare_exit_status_is_the_tolerance_verdict(tmp_path, capsys):
    """0 within the exact-subset tolerance, 1 just beyond it: usable as a CI gate."""
    a = np.full((40, 50, 3), 0.5)
    write_png16(tmp_path / "a.png", a)
    cases = {
        "same.png": (a, 0),
        "two_lsb.png": (a + 2.0 / 65535.0, 0),  # every pixel at the 2-LSB bound: pass
        "three_lsb.png": (a + 3.0 / 65535.0, 1),  # every pixel 1 LSB past it: fail
    }
    one = a.copy()
    one[7, 9, 1] += 66.0 / 65535.0  # a single pixel just past 1e-3 (65.5 LSB)
    cases["one_px.png"] = (one, 1)
    for name, (img, status) in cases.items():
        write_png16(tmp_path / name, img)
        assert main(["compare", str(tmp_path / "a.png"), str(tmp_path / name)]) == status, name
        out = capsys.readouterr().out
        assert ("PASS" if status == 0 else "FAIL") in out, name


def test_cli_compare_bad_input_exit_2(tmp_path, capsys):
    write_png16(tmp_path / "a.png", np.zeros((3, 5, 3)))
    write_png16(tmp_path / "b.png", np.zeros((4, 5, 3)))
    assert main(["compare", str(tmp_path / "a.png"), str(tmp_path / "b.png")]) == 2
    assert "sizes differ" in capsys.readouterr().err
    assert main(["compare", str(tmp_path / "a.png"), str(tmp_path / "nope.png")]) == 2
    assert main(["compare", str(tmp_path / "a.png"), str(tmp_path / "b.png"),
                 "--heatmap", str(tmp_path / "no" / "h.png")]) == 2
