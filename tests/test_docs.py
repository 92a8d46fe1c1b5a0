"""Every citation of a reference document names a page and a section that exist.

Comments and docstrings cite the repository's reference pages as
``docs/chapter-formulas.md §11``; the rules (what counts as a citation, the old forms that
named documents outside the repository, how a bare ``§`` is attributed) are in
``scripts/fix_citations.py``, which also rewrites the old forms.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _rules():
    spec = importlib.util.spec_from_file_location("fix_citations",
                                                  ROOT / "scripts" / "fix_citations.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


RULES = _rules()


def test_the_reference_pages_keep_their_section_numbers():
    expect = {
        "docs/chapter-formulas.md": {str(k) for k in range(18)} | {"10.1"},
        "docs/povray-semantics.md": {str(k) for k in range(1, 11)}
        | {f"10.{k}" for k in range(1, 9)},
        "docs/verification-methods.md": {str(k) for k in range(9)}
        | {f"1.{k}" for k in range(1, 8)} | {f"2.{k}" for k in range(1, 7)}
        | {f"3.{k}" for k in range(1, 5)},
        "docs/performance-anchors.md": {"1", "2", "3", "4"},
    }
    for page, secs in expect.items():
        assert RULES.sections(ROOT / page) == secs, page


def test_every_citation_resolves():
    bad = [f"{p.relative_to(ROOT)}:{msg}" for p in RULES.scanned_files()
           for msg in RULES.problems(p)]
    assert bad == [], "run python scripts/fix_citations.py\n" + "\n".join(bad[:40])


@pytest.mark.parametrize("text, expected", [
    ("# Snell, docs/chapter-formulas.md §11\n", []),
    ("# docs/chapter-formulas.md §10.1 and §3\n", []),
    ("# docs/chapter-formulas.md §99\n", ["1: docs/chapter-formulas.md has no §99"]),
    ("# docs/nowhere.md §1\n", ["1: docs/nowhere.md does not exist"]),
    ("# formula sheet §11\n", ["1: old citation 'formula sheet': use docs/chapter-formulas.md",
                               "1: bare §11 names no document (write docs/<page>.md §11, "
                               "or declare the module's page)"]),
    ("# Hecht, *Optics*, §4.6\n", []),
    ('"""Bare § numbers in this module refer to docs/povray-semantics.md."""\n# (§8)\n', []),
    ('"""Bare § numbers in this module refer to docs/povray-semantics.md."""\n# (§11)\n',
     ["2: docs/povray-semantics.md has no §11"]),
])
def test_the_rules_accept_and_reject(text, expected):
    assert RULES.problems_in(text) == expected


def test_every_match_of_an_old_form_contains_what_its_shortcut_needs():
    """``problems_in`` skips an old form's pattern on a text without its needed strings."""
    text = ("# formula sheet §11; The seed formula\n# sheet's §2; the sheet §3; seed-formulas.md\n"
            "# povray-3.7-semantics.md; POV-Ray semantics document's (§4); semantics test §5;\n"
            "# semantics.md; verification-methods.md section 7; performance-anchors.md §3\n")
    for pat, _, needs in RULES.OLD_FORMS:
        found = list(pat.finditer(text))
        assert found, pat.pattern
        for m in found:
            window = text[m.start():m.end() + 12]  # "§" may be in the look-ahead
            assert all(s in window for s in needs), (pat.pattern, m.group(0))


def test_the_rewrite_names_the_repository_pages():
    old = ("# formula sheet §11; semantics §4, §8; verification-methods.md §7\n"
           "# (formula\n# sheet §12) and performance-anchors.md §3\n")
    new = RULES.rewrite(old)
    assert new == ("# docs/chapter-formulas.md §11; docs/povray-semantics.md §4, §8; "
                   "docs/verification-methods.md §7\n# (docs/chapter-formulas.md\n# §12) and "
                   "docs/performance-anchors.md §3\n")
    assert RULES.problems_in(new) == [] and RULES.rewrite(new) == new


def test_the_rewrite_keeps_lines_short():
    src = ('def f():\n    """Summary.\n\n    ' + "word " * 12 + 'docs/chapter-formulas.md §11 '
           + "and more " * 4 + '\n    """\n'
           '    x = 1.0 / (a + b * d)  # attenuation, docs/chapter-formulas.md §6, ' + "long " * 9
           + '\n    return x\n')
    new = RULES.shorten(src)
    assert max(len(ln) for ln in new.splitlines()) <= 100
    assert new.split() == RULES.shorten(new).split()  # idempotent
    compile(new, "<rewritten>", "exec")
    assert "    # attenuation, docs/chapter-formulas.md §6," in new


def test_no_tracked_text_names_a_machine_path():
    # a path on the builder's machine means nothing in a clone: docs and code name repo paths
    import subprocess

    files = subprocess.run(["git", "ls-files", "*.md", "*.py", "*.toml", "*.sh"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    pattern = re.compile(r"(?<![\w.])/(work|root|home)/\w")
    hits = [f"{name}:{i}" for name in files
            for i, line in enumerate((ROOT / name).read_text(encoding="utf-8").splitlines(), 1)
            if pattern.search(line)]
    assert not hits, hits
