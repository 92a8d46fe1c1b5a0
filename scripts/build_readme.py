"""Refresh the generated sections of README.md from the files that own them.

A section of README.md between ``<!-- BEGIN include PATH -->`` and
``<!-- END include PATH -->`` is replaced by the contents of PATH (relative to the
repository root). Sections are written by the tools that measure them (``golden
report``, ``benchmarks/speed_error.py --docs``, the stability and lab notes), so the
README never drifts from them; ``tests/test_readme.py`` fails when it has.

Usage: ``python scripts/build_readme.py [--check]``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PATTERN = re.compile(
    r"(<!-- BEGIN include (?P<path>\S+) -->\n)(?P<body>.*?)(<!-- END include (?P=path) -->)",
    re.S)


def build(text: str) -> str:
    """README text with every include section refreshed."""
    def sub(m: re.Match) -> str:
        body = (ROOT / m["path"]).read_text(encoding="utf-8").rstrip("\n") + "\n"
        return m.group(1) + body + m.group(4)

    return PATTERN.sub(sub, text)


def main(argv: list[str]) -> int:
    readme = ROOT / "README.md"
    text = readme.read_text(encoding="utf-8")
    new = build(text)
    if "--check" in argv:
        if new != text:
            print("README.md is out of date: run python scripts/build_readme.py", file=sys.stderr)
            return 1
        return 0
    readme.write_text(new, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
