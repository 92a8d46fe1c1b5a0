"""Citations of the reference documents: what counts as one, and a rewriter for old forms.

Code cites the repository's reference pages by path and section, for example
``docs/chapter-formulas.md §11`` or ``docs/povray-semantics.md §4``. A bare ``§N`` is
attributed to the nearest source named before it on its line or the two lines above (a
``docs/*.md`` page, or a book such as Hecht's *Optics*), else to the page a module names
once with the sentence ``Bare § numbers in this module refer to docs/X.md.``
:func:`problems` lists every citation whose page or section does not exist, every old
form that names a document outside the repository ("formula sheet §11", "semantics §5",
``verification-methods.md``), and every bare ``§`` that cannot be attributed;
``tests/test_docs.py`` requires it to be empty.

``python scripts/fix_citations.py [--check] [PATH ...]`` rewrites the old forms in place
(default: the whole repository) and prints what it could not resolve; ``--check`` only
prints and exits 1 if anything is wrong. It is idempotent.
"""

from __future__ import annotations

import re
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: Reference pages: old names (as cited before they were in the repository) -> repo path.
PAGES = {
    "chapter": "docs/chapter-formulas.md",
    "semantics": "docs/povray-semantics.md",
    "verification": "docs/verification-methods.md",
    "performance": "docs/performance-anchors.md",
}

#: Old forms, in the order they are rewritten: (pattern, page key, needs). Each pattern
#: matches the source name only; the ``§`` after it is kept. ``needs`` are strings every
#: match contains (its "§" is a lookahead or part of it): a text without one of them cannot
#: match, so :func:`problems_in` skips the pattern. These patterns start with a look-behind
#: or an optional group, which keeps ``re`` from searching for a literal first, and running
#: all of them over every scanned file cost ~2 CPU-s of ``tests/test_docs.py``; the results
#: are the same (``tests/test_docs.py`` checks every match holds its needs).
OLD_FORMS: list[tuple[re.Pattern, str, tuple[str, ...]]] = [
    (re.compile(r"(?:[Tt]he )?(?:seed )?[Ff]ormula(?P<ws>\s*(?:#\s*)?)sheet(?:'s)?"
                r"(?=\s*(?:#\s*)?§)"), "chapter", ("sheet", "§")),
    (re.compile(r"(?<![\w/-])seed-formulas(?:\.md)?"), "chapter", ("seed-formulas",)),
    (re.compile(r"(?<![\w/-])(?:the )?sheet(?=\s*(?:#\s*)?§)"), "chapter", ("sheet", "§")),
    (re.compile(r"(?<![\w/-])povray-3\.7-semantics(?:\.md)?"), "semantics",
     ("povray-3.7-semantics",)),
    (re.compile(r"(?:the )?(?:POV-Ray )?(?<![\w/-])semantics(?: document(?:'s)?)?(?:\.md)?"
                r"(?=\s*(?:test )?\(?§)"), "semantics", ("semantics", "§")),
    (re.compile(r"(?<![\w/-])semantics\.md"), "semantics", ("semantics.md",)),
    (re.compile(r"(?<![\w/-])verification-methods(?:\.md)?(?P<sec> section (?=\d))?"),
     "verification", ("verification-methods",)),
    (re.compile(r"(?<![\w/-])performance-anchors(?:\.md)?"), "performance",
     ("performance-anchors",)),
]

#: A citation of a repository page: ``docs/name.md`` with an optional section.
CITATION = re.compile(r"(?<![\w/-])(?P<page>docs/[\w.-]+\.md)"
                      r"(?P<tail>[^\n§]{0,3}§\s?(?P<sec>\d+(?:\.\d+)*))?")

#: Names of documents outside the repository that may precede a bare ``§`` (books, papers).
EXTERNAL = re.compile(r"Hecht|Optics\*|Numerical Recipes|pbrt|PBR|Physically Based|Ray Tracing "
                      r"Gems|RTG|Graphics Gems|Higham|IEC|ISO|RFC|book|Veach|Pharr")

#: The module-level declaration for bare ``§`` numbers.
DECLARATION = re.compile(r"Bare § numbers in this (?:module|file) refer to "
                         r"(?P<page>docs/[\w.-]+\.md)")

SECTION = re.compile(r"§\s?(?P<sec>\d+(?:\.\d+)*)")

#: Files scanned: source, scenes, and Markdown outside the reference pages themselves
#: (whose own bare § numbers are references to their own sections).
SUFFIXES = {".py", ".toml", ".md", ".pov", ".sh"}
SKIP_DIRS = {".git", ".venv", ".venv-peers", "node_modules", "__pycache__", ".hypothesis",
             ".pytest_cache", ".ruff_cache"}
SELF_REFERENCING = {ROOT / p for p in PAGES.values()}
#: The rules themselves quote the old forms.
RULES = {ROOT / "scripts" / "fix_citations.py", ROOT / "tests" / "test_docs.py"}


def scanned_files(root: Path = ROOT) -> list[Path]:
    """Every file whose citations are checked."""
    out = []
    for p in sorted(root.rglob("*")):
        if p.suffix not in SUFFIXES or not p.is_file():
            continue
        rel = p.relative_to(root)
        if set(rel.parts[:-1]) & SKIP_DIRS or p in SELF_REFERENCING or p in RULES:
            continue
        out.append(p)
    return out


def sections(page: Path) -> set[str]:
    """Section numbers of a Markdown page: ``3``, ``10.1``, … from its headings."""
    found = set()
    for line in page.read_text(encoding="utf-8").splitlines():
        m = re.match(r"#{1,6}\s+(\d+(?:\.\d+)*)[.\s]", line)
        if m:
            found.add(m.group(1))
    return found


_SECTIONS: dict[Path, set[str]] = {}


def _has_section(page: str, sec: str, root: Path) -> bool:
    path = root / page
    if path not in _SECTIONS:
        _SECTIONS[path] = sections(path)
    return sec in _SECTIONS[path]


def problems(path: Path, root: Path = ROOT) -> list[str]:
    """``line: message`` for every bad citation in ``path`` (empty when all resolve)."""
    return problems_in(path.read_text(encoding="utf-8", errors="replace"), root)


def problems_in(text: str, root: Path = ROOT) -> list[str]:
    """``line: message`` for every bad citation in ``text``."""
    lines = text.splitlines()
    declared = DECLARATION.search(text)
    out: list[str] = []
    seen: list[tuple[int, int]] = []
    for pat, key, needs in OLD_FORMS:
        if not all(s in text for s in needs):
            continue  # no match is possible
        for m in pat.finditer(text):
            if any(a < m.end() and m.start() < b for a, b in seen):
                continue  # part of an old form already reported
            seen.append(m.span())
            n = text.count("\n", 0, m.start()) + 1
            out.append(f"{n}: old citation {m.group(0).strip()!r}: use {PAGES[key]}")
    for i, line in enumerate(lines):
        for m in CITATION.finditer(line):
            page = m["page"]
            if not (root / page).is_file():
                out.append(f"{i + 1}: {page} does not exist")
            elif m["sec"] and not _has_section(page, m["sec"], root):
                out.append(f"{i + 1}: {page} has no §{m['sec']}")
        for m in SECTION.finditer(line):
            window = "\n".join(lines[max(0, i - 2):i] + [line[:m.start()]])
            cites = list(CITATION.finditer(window))
            ext = list(EXTERNAL.finditer(window))
            last_cite = cites[-1].end() if cites else -1
            last_ext = ext[-1].end() if ext else -1
            if last_ext > last_cite:
                continue  # a book or paper's section
            page = cites[-1]["page"] if cites else (declared["page"] if declared else None)
            if page is None:
                out.append(f"{i + 1}: bare §{m['sec']} names no document (write "
                           f"docs/<page>.md §{m['sec']}, or declare the module's page)")
            elif (root / page).is_file() and not _has_section(page, m["sec"], root):
                out.append(f"{i + 1}: {page} has no §{m['sec']}")
    return list(dict.fromkeys(out))  # a section cited after its page is checked twice


def _default_page(text: str) -> str | None:
    """The page a file's old citations name most often (its bare § numbers' page)."""
    counts: Counter[str] = Counter()
    for pat, key, _ in OLD_FORMS:
        counts[key] += len(pat.findall(text))
    for m in CITATION.finditer(text):
        for key, page in PAGES.items():
            if m["page"] == page:
                counts[key] += 1
    key, n = counts.most_common(1)[0] if counts else (None, 0)
    return PAGES[key] if n else None


#: Files whose bare § numbers name no document at all: the page they mean.
DEFAULTS = {
    "reference_tracer/povray/export.py": "semantics",
    "reference_tracer/povray/run.py": "semantics",
    "reference_tracer/povray/golden.py": "semantics",
    "reference_tracer/camera.py": "semantics",
    "reference_tracer/image.py": "semantics",
    "reference_tracer/integrator.py": "chapter",
    "reference_tracer/scene.py": "chapter",
    "optics_checks/analytic.py": "chapter",
    "optics_checks/checks/sampling.py": "verification",
    "optics_checks/checks/render.py": "semantics",
    "optics_checks/lab/synthetic.py": "chapter",
    "optics_checks/lab/plots.py": "verification",
    "optics_checks/lab/mirrors_lab.py": "verification",
}


def rewrite(text: str) -> str:
    """``text`` with every old citation form turned into the repository page's path."""
    for pat, key, _ in OLD_FORMS:
        def sub(m: re.Match, page=PAGES[key]) -> str:
            ws = m.groupdict().get("ws") or ""
            sec = " §" if m.groupdict().get("sec") else ""
            return page + (ws.rstrip(" ") if "\n" in ws else "") + sec
        text = pat.sub(sub, text)
    return text


def declare(path: Path, text: str, page: str) -> str:
    """Add the bare-§ declaration to ``text`` (module docstring, else a first comment)."""
    sentence = f"Bare § numbers in this module refer to {page}."
    if path.suffix == ".py":
        m = re.match(r'(\s*(?:#[^\n]*\n)*\s*[rb]?"""(?:.|\n)*?)(\n?)"""', text)
        if m:
            body = m.group(1).rstrip()
            closing = '\n"""' if m.group(2) or "\n" in body else '"""'
            return body + "\n\n" + sentence + closing + text[m.end():]
        return f"# {sentence}\n" + text
    if path.suffix in (".toml", ".sh", ".pov"):
        return f"# {sentence.replace('module', 'file')}\n" + text
    return text


def fix(path: Path, root: Path = ROOT) -> bool:
    """Rewrite ``path`` in place; whether it changed."""
    text = path.read_text(encoding="utf-8")
    new = rewrite(text)
    bare = [int(p.split(":")[0]) for p in problems_in(new, root) if "bare §" in p]
    if not DECLARATION.search(new) and bare:
        rel = str(path.relative_to(root))
        before = "\n".join(new.splitlines()[:bare[0] - 1])
        cited = [m["page"] for m in CITATION.finditer(before)]
        page = (PAGES.get(DEFAULTS.get(rel, ""), None) or (cited[-1] if cited else None)
                or _default_page(text))
        if page is not None:
            new = declare(path, new, page)
    if path.suffix == ".py" and new != text:
        new = shorten(new)
    if new != text:
        path.write_text(new, encoding="utf-8")
        return True
    return False


def _docstring_lines(tree) -> set[int]:
    """Line numbers strictly inside multi-line docstrings (not their quote lines)."""
    import ast

    inside: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        first = body[0] if isinstance(body, list) and body else None
        if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                and isinstance(first.value.value, str):
            inside.update(range(first.lineno + 1, first.end_lineno))
    return inside


def shorten(text: str, width: int = 100) -> str:
    """Python source with over-long citation lines split: a trailing comment moves above its
    code, a comment line or a docstring line breaks at the last space before ``width``.
    Lines it cannot split safely are left as they are (the caller reports them)."""
    import ast

    try:
        tree = ast.parse(text)
    except SyntaxError:
        return text
    doc = _docstring_lines(tree)
    out = []
    for n, line in enumerate(text.split("\n"), start=1):
        if len(line) <= width or "docs/" not in line:
            out.append(line)
            continue
        indent = line[: len(line) - len(line.lstrip())]
        code, hash_, comment = line.partition("  # ")
        if hash_ and code.strip() and '"' not in comment and "'" not in comment \
                and len(indent + "# " + comment) <= width:
            out += [indent + "# " + comment, code.rstrip()]
            continue
        prefix = indent + "# " if line.lstrip().startswith("# ") else indent
        if line.lstrip().startswith("# ") or (n in doc and '"""' not in line):
            cut = line.rfind(" ", len(prefix) + 1, width + 1)
            if cut > len(prefix):
                out += [line[:cut].rstrip(), prefix + line[cut + 1:].lstrip()]
                continue
        out.append(line)
    new = "\n".join(out)
    try:
        ast.parse(new)
    except SyntaxError:
        return text
    return new


def main(argv: list[str]) -> int:
    """Rewrite (or with ``--check`` only report) the citations; exit 1 if any remain bad."""
    check = "--check" in argv
    paths = [Path(a).resolve() for a in argv if a != "--check"] or scanned_files()
    bad = 0
    for p in paths:
        if not check and fix(p):
            print(f"rewrote {p.relative_to(ROOT)}")
        for msg in problems(p):
            print(f"{p.relative_to(ROOT)}:{msg}")
            bad += 1
    long_lines = [(p, i + 1) for p in paths if p.suffix == ".py"
                  for i, line in enumerate(p.read_text(encoding="utf-8").splitlines())
                  if len(line) > 100 and "docs/" in line]
    for p, n in long_lines:
        print(f"{p.relative_to(ROOT)}:{n}: line longer than 100 characters after the rewrite")
    return 1 if bad or long_lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
