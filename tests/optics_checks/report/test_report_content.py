"""What a report says and shows: failures first, a verdict per scene, short messages with
links, the |Δ| colour bar, the A/B toggle, and 2-D maps that show a broken sampler."""

from __future__ import annotations

import re
import tempfile
from html.parser import HTMLParser

import numpy as np
import pytest

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.report import figures, html, images

#: Where the checks' artefact folders live (a message names them there).
TMP = tempfile.gettempdir()


class _Dom(HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows: list[tuple[str, str]] = []
        self.scenes: dict[str, str] = {}
        self.images: list[str] = []
        self.toggles = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr" and "data-check" in a:
            self.rows.append((a["data-check"], a["data-status"]))
        if tag == "tr" and "data-scene" in a:
            self.scenes[a["data-scene"]] = a["data-scene-status"]
        if tag == "img":
            self.images.append(a["src"])
        if tag == "input" and (a.get("id") or "").startswith("ab-"):
            self.toggles += 1


def _dom(text: str) -> _Dom:
    d = _Dom()
    d.feed(text)
    return d


@pytest.mark.slow
def test_failing_render_control_in_chromium_failures_first_scenes_and_sampler_maps(
        failing_run, chromium):
    """The acceptance check: the DOM Chromium builds from the failing control's report."""
    dom = _dom(chromium("--dump-dom", (failing_run["dir"] / "index.html").as_uri()).stdout)
    statuses = [s for _, s in dom.rows]
    bad = [s for s in statuses if s in ("failed", "error")]
    assert bad and statuses[: len(bad)] == bad  # failures first
    assert dom.rows[0][0] == "render_shadow_filter_product"
    # a verdict per scene: the mirrored image fails the one-filter scene (the check saved
    # its diagnostic); the scenes of the passing render check passed
    assert dom.scenes["shadow_1filter"] == "failed"
    assert set(dom.scenes.values()) == {"passed", "failed"}
    for name in ("observed", "expected", "residual"):
        assert f"img/sampling-{name}.png" in dom.images
    assert dom.toggles >= 2 and "img/diff-colour-bar.png" in dom.images


def test_scene_statuses_come_from_the_result_else_from_the_diagnostics(tmp_path):
    given = {"status": "failed", "scenes": [{"scene": "a", "status": "passed"},
                                            {"scene": "b", "status": "failed",
                                             "message": "edge 0.8 px off"}]}
    assert figures.scene_statuses(given, ["a", "b"], []) == {
        "a": ("passed", ""), "b": ("failed", "edge 0.8 px off")}
    diag = [tmp_path / "impl-check_b-diagnostic.png"]
    failed = {"status": "failed"}
    assert figures.scene_statuses(failed, ["a", "b"], diag) == {
        "a": ("passed", "no diagnostic saved"), "b": ("failed", "diagnostic saved")}
    # failed, but nothing per scene to go by: not judged one by one
    assert figures.scene_statuses(failed, ["a", "b"], []) == {"a": ("", ""), "b": ("", "")}
    assert figures.scene_statuses({"status": "passed"}, ["a"], []) == {"a": ("passed", "")}


def test_a_long_message_of_paths_becomes_a_short_one_with_links():
    # mirrors_image_count's message on a bad renderer: ~2000 characters, mostly paths
    saved = [f"mirrors_image_count_mirrors_{k}" for k in range(12)]
    msg = ("12 of 30 cases exceed the bound; worst |blobs − expected| 2 = 4 x bound; images "
           "covered by the rendered eyes (θ/α): 90/45: 3 of 3; " + "; ".join(
               f"image and diagnostic saved as {TMP}/optics_checks_artifacts_x1y2/impl-{n}.png, "
               f"impl-{n}-diagnostic.png" for n in saved))
    assert len(msg) > 1500
    files = {f"impl-{saved[0]}.png", f"impl-{saved[0]}-diagnostic.png"}
    out = html._message(msg, files)
    assert TMP not in out and out.count("<li>") == 24
    assert f'<a href="artifacts/impl-{saved[0]}-diagnostic.png">' in out
    assert f"<code>impl-{saved[1]}.png</code>" in out  # not in the folder: named, not linked
    text = re.sub(r"<[^>]+>", "", out.split("files saved")[0])
    assert len(text) < 200
    assert html._headline("saved as /a/b/c/x.png, y") == "saved as x.png, y"


def test_failures_first_and_reproduce_lines_in_the_page():
    rec = {"schema": "optics-checks/run", "schema_version": 1, "implementation": "x",
           "spec": "mypkg:X", "dtype": "float64", "capabilities": [], "conventions": {},
           "versions": {}, "command": ["optics-checks"], "started": "", "seconds": 1.0,
           "counts": {"passed": 1, "failed": 1, "skipped": 1, "error": 1}, "ok": False,
           "results": [dict(name=n, group="g", groups=["g"], status=s, worst_error=None,
                            bound=None, bound_kind="forward", counterexample=None, cases=1,
                            seconds=0.1, message="m", details=None, **extra)
                       for n, s, extra in [("a", "passed", {}), ("b", "skipped", {}),
                                           ("c", "error", {}),
                                           ("d", "failed", {"reproduce": "optics-checks run "
                                                            "--impl mypkg:X --only d "
                                                            "--seeds 5,6,7,8"})]]}
    page = html.render_page(rec, {}, [], [])
    assert [n for n, _ in _dom(page).rows] == ["d", "c", "a", "b"]
    assert "reproduce: <code>optics-checks run --impl mypkg:X --only d --seeds 5,6,7,8" in page
    assert "reproduce: <code>optics-checks run --impl mypkg:X --only c</code>" in page


def test_diff_colour_bar_ticks_span_the_map():
    ticks = images.diff_ticks(0.5)
    assert ticks[0] == (0.0, "1e-07") and ticks[-1] == (1.0, "0.5")
    pos = [p for p, _ in ticks]
    assert pos == sorted(pos) and len(ticks) >= 4  # decades between the ends
    # the bar is the ramp diff_map uses: its ends are the map's black and white
    a = np.zeros((1, 2, 3))
    b = np.array([[[0, 0, 0], [0.5, 0.5, 0.5]]], dtype=float)
    rgb, top = images.diff_map(a, b)
    assert top == 0.5 and rgb[0, 0].tolist() == [0, 0, 0] and rgb[0, 1].tolist() == [1, 1, 1]


def _png(path) -> np.ndarray:
    import png

    with open(path, "rb") as f:
        _, _, rows, _ = png.Reader(file=f).asRGB8()
        return np.vstack([np.frombuffer(r, np.uint8) for r in rows]).astype(float)


class PhiFromU0(ReferenceAdapter):
    """Takes φ from u₀, like cos θ: both marginals uniform, the pair on one curve."""

    def sample_sphere(self, u):
        u = np.asarray(u, dtype=np.float64)
        z, phi = 1.0 - 2.0 * u[:, 0], 2.0 * np.pi * u[:, 0]
        r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def test_the_2d_maps_show_a_sampler_that_takes_phi_from_u0(tmp_path):
    u = np.random.default_rng(1).random((figures.PLOT_SAMPLES, 2))
    good = images.write_sampling_maps(tmp_path, ReferenceAdapter().sample_sphere(u))
    bad_dir = tmp_path / "bad"
    bad_dir.mkdir()
    bad = images.write_sampling_maps(bad_dir, PhiFromU0().sample_sphere(u))
    assert good["beyond_4_sigma"] < 0.002  # white noise: ~6e-5 of 5050 cells
    assert bad["beyond_4_sigma"] > 0.9  # empty cells everywhere, a bright diagonal
    # and the 1-D marginals that the histograms show are uniform for both
    v = PhiFromU0().sample_sphere(u)
    counts, _ = np.histogram(v[:, 2], bins=50, range=(-1, 1))
    assert np.abs(counts - len(u) / 50).max() < 5 * np.sqrt(len(u) / 50)
    residual, white_noise = _png(bad_dir / "sampling-residual.png"), _png(
        tmp_path / "sampling-residual.png")
    # the uniform sampler's residual map is near white; the broken one's is not
    assert white_noise.mean() > 200 and residual.mean() < white_noise.mean() - 40
