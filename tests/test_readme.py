"""The README is a short front door: CI's test command, links that resolve, ≤ 300 lines."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"

#: Markdown links and images: ``[text](target)``; external and in-page targets are skipped.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def local_links(page: Path) -> list[str]:
    """Targets of ``page``'s links to files of the repository (anchors stripped)."""
    out = []
    for target in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        out.append(target.split("#", 1)[0])
    return out


def test_readme_test_command_is_what_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    runs = [ln.strip() for ln in ci.splitlines() if ln.strip() and not ln.startswith("#")]
    assert runs[-1] == "bash scripts/test.sh", runs
    assert "\nbash scripts/test.sh\n" in README.read_text(encoding="utf-8")


def test_readme_is_a_front_door():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 300, len(lines)
    headings = [ln for ln in lines if ln.startswith("## ")]
    for needed in ("## Set-up: two commands", "## How the data flows", "## Usage", "## Layout",
                   "## Documentation"):
        assert needed in headings, needed


def test_readme_links_resolve():
    links = local_links(README)
    assert links, "the README links no page"
    missing = [t for t in links if not (README.parent / t).exists()]
    assert missing == []


def test_docs_links_resolve():
    pages = sorted((ROOT / "docs").glob("*.md"))
    missing = [f"{p.relative_to(ROOT)} -> {t}" for p in pages for t in local_links(p)
               if not (p.parent / t).exists()]
    assert missing == []


def test_the_link_scan_sees_links(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("[a](pages/x.md) ![b](img/y.png#z) [c](https://e.org) [d](#top)\n",
                    encoding="utf-8")
    assert local_links(page) == ["pages/x.md", "img/y.png"]
