"""One unmutated, byte-compiled copy of ``reference_tracer`` per test process, and the digests
of its renders, shared by the mutation-equivalence files
(``tests/benchmarks/test_mutation_render_equivalences_r*.py``).

Each of those files loads r4's helpers as a module object of its own, so each module fixture
made its own copy, compiled it and rendered the same scenes again (~1 CPU-s a file on CI).
Both are keyed by content here: a copy is handed out again only while its package's files
are byte for byte the project's (every test writes its mutant's file back), and a digest is
kept under the copy's sources and the scene file's bytes (a scene file is self-contained:
the render reads no other file)."""

from __future__ import annotations

import compileall
import hashlib
import py_compile
import shutil
from collections.abc import Callable
from pathlib import Path

#: Sources key -> the root of a copy made from those sources (the package is under it).
_COPIES: dict[str, Path] = {}
#: (sources key, scene file's SHA-256) -> the digest of its image rendered by that copy.
_DIGESTS: dict[tuple[str, str], str] = {}


def sources_key(package: Path) -> str:
    """SHA-256 over the names and bytes of every file of ``package`` (``__pycache__`` aside:
    the copy's byte code is hash-checked against its sources)."""
    h = hashlib.sha256()
    for p in sorted(package.rglob("*")):
        rel = p.relative_to(package)
        if "__pycache__" in rel.parts or not p.is_file():
            continue
        data = p.read_bytes()
        h.update(f"{rel.as_posix()}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()


def pristine_copy(package: Path, new_dir: Callable[[], Path]) -> Path:
    """The root of a copy of ``package`` whose files are the package's now, byte-compiled
    with hash-checked ``.pyc`` files (one made under ``new_dir()`` if none is)."""
    key = sources_key(package)
    root = _COPIES.get(key)
    if root is not None and (root / package.name).is_dir() \
            and sources_key(root / package.name) == key:
        return root
    root = new_dir() / "tree"
    shutil.copytree(package, root / package.name, ignore=shutil.ignore_patterns("__pycache__"))
    # byte-code checked by source hash: each render process (PYTHONDONTWRITEBYTECODE) compiled
    # the whole copy again, ~0.13 CPU-s; a mutated file's hash differs, so only it is compiled
    compileall.compile_dir(root, quiet=1,
                           invalidation_mode=py_compile.PycInvalidationMode.CHECKED_HASH)
    _COPIES[key] = root
    return root


def digests(root: Path, package_name: str, paths: list[Path],
            render: Callable[[Path, list[Path]], list[str]]) -> list[str]:
    """The digest of each scene's image rendered by the copy under ``root`` as it is now:
    ``render(root, missing)`` for the scenes (by content) not rendered by such a copy yet."""
    key = sources_key(root / package_name)
    want = [(key, hashlib.sha256(Path(p).read_bytes()).hexdigest()) for p in paths]
    missing: dict[tuple[str, str], Path] = {}
    for k, p in zip(want, paths, strict=True):
        if k not in _DIGESTS:
            missing.setdefault(k, Path(p))
    if missing:
        got = render(root, list(missing.values()))
        _DIGESTS.update(zip(missing, got, strict=True))
    return [_DIGESTS[k] for k in want]
