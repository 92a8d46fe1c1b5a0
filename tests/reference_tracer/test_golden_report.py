"""``reference-tracer golden check --report DIR``: one section per case, four pictures each."""

from __future__ import annotations

import re

import numpy as np
import png
import pytest

from reference_tracer.cli import main


@pytest.mark.slow
def test_golden_report_shows_each_case_with_excluded_pixels_marked(tmp_path, capsys):
    pytest.importorskip("flip_evaluator", reason="pip install 'reference-tracer[report]'")
    out = tmp_path / "golden"
    # tracer side only (--no-povray): an exact-contact case (pixels excluded) and an exact one
    assert main(["golden", "check", "shadow_two", "spot_hard", "--no-povray",
                 "--report", str(out)]) == 0
    text = (out / "index.html").read_text(encoding="utf-8")
    assert sorted(re.findall(r'data-case="([^"]+)" data-status="([^"]+)"', text)) == [
        ("shadow_two", "pass"), ("spot_hard", "pass")]
    assert not re.search(r"(https?:|//[a-z])", text)
    for case in ("shadow_two", "spot_hard"):
        for kind in ("tracer", "povray", "diff", "flip"):
            assert (out / "img" / f"{case}-{kind}.png").is_file()
    # FLIP of a case that agrees to 1 LSB16 is tiny; the excluded pixels are drawn in cyan
    means = [float(m) for m in re.findall(r"FLIP mean</th><td>([0-9.e-]+)", text)]
    assert len(means) == 2 and max(means) < 1e-3
    section = text[text.index('data-case="shadow_two"'):]
    n = int(re.search(r"cyan: (\d+) px not compared", section).group(1))
    with open(out / "img" / "shadow_two-diff.png", "rb") as f:
        w, h, rows, _ = png.Reader(file=f).asRGB8()
        img = np.vstack([np.frombuffer(r, np.uint8) for r in rows]).reshape(h, w, 3)
    cyan = np.all(img == (0, 255, 255), axis=2).sum()
    assert n >= 1 and cyan == n


def test_golden_report_flag_needs_check_or_report(tmp_path, capsys):
    assert main(["golden", "list", "--report", str(tmp_path / "r")]) == 2
    assert "--report goes with golden check" in capsys.readouterr().err
