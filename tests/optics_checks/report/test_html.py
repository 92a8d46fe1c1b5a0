"""The HTML report opened in a real headless Chromium: rendered, non-blank, one row per check."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import png
import pytest

pytestmark = pytest.mark.slow


class _Rows(HTMLParser):
    """Collects ``<tr data-check data-status>`` rows, image sources and every URL."""

    def __init__(self):
        super().__init__()
        self.rows: dict[str, str] = {}
        self.urls: list[str] = []
        self.images: list[str] = []
        self.verdict = None
        self._in_verdict = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr" and "data-check" in a:
            self.rows[a["data-check"]] = a["data-status"]
        for key in ("src", "href"):
            if a.get(key):
                self.urls.append(a[key])
        if tag == "img":
            self.images.append(a["src"])
        self._in_verdict = a.get("id") == "verdict"

    def handle_data(self, data):
        if self._in_verdict and data.strip():
            self.verdict = data.strip()
            self._in_verdict = False


def _dom(chromium, page: Path) -> _Rows:
    parser = _Rows()
    parser.feed(chromium("--dump-dom", page.as_uri()).stdout)
    return parser


def _screenshot(chromium, page: Path, tmp: Path) -> np.ndarray:
    shot = tmp / "shot.png"
    chromium(f"--screenshot={shot}", "--window-size=1280,1600", page.as_uri())
    with open(shot, "rb") as f:
        w, h, rows, _ = png.Reader(file=f).asRGB8()
        return np.vstack([np.frombuffer(r, np.uint8) for r in rows]).reshape(h, w, 3)


@pytest.mark.parametrize("which", ["passing_run", "failing_run"])
def test_report_in_chromium_has_one_row_per_check_with_its_status(which, chromium, request):
    run = request.getfixturevalue(which)
    page = run["dir"] / "index.html"
    dom = _dom(chromium, page)
    expected = {r["name"]: r["status"] for r in run["record"]["results"]}
    assert dom.rows == expected
    assert dom.verdict == ("passed" if run["record"]["ok"] else "failed")
    if which == "failing_run":
        assert dom.rows["render_shadow_filter_product"] == "failed"
        assert dom.rows["reflection_angle"] == "passed"
        assert run["status"] == 1
    else:
        assert set(dom.rows.values()) == {"passed"} and run["status"] == 0


@pytest.mark.parametrize("which", ["passing_run", "failing_run"])
def test_report_screenshot_is_not_blank(which, chromium, request, tmp_path):
    img = _screenshot(chromium, request.getfixturevalue(which)["dir"] / "index.html", tmp_path)
    # not one flat colour: the dark header, the table and green/red status badges are drawn
    assert img.std() > 20
    dark = np.all(img < 60, axis=2).mean()
    assert 0.01 < dark < 0.9
    green = (img[..., 1] > 100) & (img[..., 0] < 60) & (img[..., 2] < 80)
    assert green.sum() > 50  # the "passed" badges


@pytest.mark.parametrize("which", ["passing_run", "failing_run"])
def test_report_references_no_external_url_and_its_images_exist(which, request):
    run = request.getfixturevalue(which)
    text = (run["dir"] / "index.html").read_text(encoding="utf-8")
    assert not re.search(r"(https?:|ftp:|file:|//[a-z])", text, re.IGNORECASE)
    dom = _Rows()
    dom.feed(text)
    assert dom.images, "a render check's pictures are missing"
    for url in dom.urls:
        if url.startswith("#"):
            assert f'id="{url[1:]}"' in text
        else:
            assert (run["dir"] / url).is_file(), url


def test_failing_report_shows_render_differences_flip_and_the_diagnostic(failing_run,
                                                                         passing_run):
    text = (failing_run["dir"] / "index.html").read_text(encoding="utf-8")
    section = text[text.index('id="check-render_shadow_filter_product"'):]
    section = section[:section.index("</section>")]
    means = [float(m) for m in re.findall(r"FLIP \(HDR\), mean ([0-9.e-]+)", section)]
    assert means and min(means) > 0.01  # a mirrored image is far from the reference's
    assert "-diagnostic.png" in section and "counterexample" in section
    ok = (passing_run["dir"] / "index.html").read_text(encoding="utf-8")
    # FLIP is for failing scenes only: none on a passing run, none on the failing run's
    # passing check
    assert "FLIP (HDR)" not in ok
    light = text[text.index('id="check-render_light_total"'):]
    assert "FLIP (HDR)" not in light[:light.index("</section>")]
    assert "img/sampling.png" in ok and "img/sampling-residual.png" in ok
