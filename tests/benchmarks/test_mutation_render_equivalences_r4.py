"""The premises of the render mutants of the 120- and 160-mutant samples argued equivalent in
docs/render-checks.md ("Rule coverage"): each mutant is written into a copy of
``reference_tracer`` (``benchmarks.mutation.mutated_source``, as the campaign does) and
the scenes that reach its line render bit for bit as the unmutated copy renders them;
the annotation mutants change only text that is never evaluated."""

from __future__ import annotations

import ast
import functools
import os
import select
import signal
import subprocess
import sys
import warnings
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

import equivalence_copies
import numpy as np
import pytest

from benchmarks import mutation, mutation_render
from optics_checks import scenes
from optics_checks.checks import render_branching_tree as bt
from optics_checks.checks import render_grid_light as gl
from optics_checks.checks import render_grid_remainder as gr
from optics_checks.checks import render_grid_tangent as gt
from optics_checks.checks import render_light_defaults as ld
from optics_checks.checks import render_media_overlap as mo
from optics_checks.checks import render_nested_nine as nn
from optics_checks.checks import render_penumbra as pe

PACKAGE = mutation_render.PACKAGE

#: Mutant key -> the scenes (names of :func:`_scenes`) that reach its line.
RENDERED = {
    # ray_cap: only how many rays go in one generation (27, 44, 52, 55)
    "integrator.py:107:31-107:32:constant:0->1#0": ("tree", "tangent"),
    "integrator.py:113:25-113:32:binop:Mult->Div#0": ("tree", "tangent"),
    "integrator.py:114:14-114:15:constant:8->9#0": ("tree", "tangent"),
    "integrator.py:114:34-114:35:constant:8->9#0": ("tree", "tangent"),
    # _power: every exponent by the per-exponent loop (182)
    "integrator.py:355:29-355:38:compare:Eq->NotEq#0": ("exponents",),
    # one_ray_each: no list of two shadow targets exists (640)
    "lights/base.py:81:58-81:59:constant:1->2#0": ("tangent", "defaults"),
    # grow: to exactly the rows asked for, not double (326)
    "media.py:35:20-35:21:constant:2->1#0": ("deep", "nine"),
    # _hit_of: the tile of a record's hits kept when k changes (237): records of 16, 4
    "shadows.py:94:34-94:72:compare:NotEq->Eq#0": ("sphere20",),
    # a wider _light_side margin and light bounds: more hits straddle, per-ray rule (305, 496)
    "shadows.py:210:26-210:30:constant:1e-09->1.000000001#0": ("tangent", "grid", "remainder",
                                                               "penumbra"),
    "lights/area.py:47:78-47:82:constant:1e-09->1.000000001#0": ("tangent", "grid",
                                                                 "remainder", "defaults"),
}

#: Annotation mutants (``|`` → ``&`` inside an annotation: 201, 219, 285, 286, 471).
ANNOTATIONS = ("shadows.py:38:22-38:52:binop:BitOr->BitAnd#0",
               "shadows.py:61:20-61:37:binop:BitOr->BitAnd#0",
               "shadows.py:164:62-164:73:binop:BitOr->BitAnd#0",
               "shadows.py:172:25-172:42:binop:BitOr->BitAnd#0",
               "image.py:71:41-71:82:binop:BitOr->BitAnd#0")


@functools.cache  # the tracer's sources do not change in a run: ~0.09 CPU-s a call, ~170 calls
def _by_key() -> Mapping[str, mutation.Mutant]:
    return MappingProxyType({m.key(): m for m in mutation_render.enumerate_mutants()})


def _scenes() -> dict[str, dict]:
    sphere20 = scenes.scene(
        gt.VIEW.table(), scenes.image(12, 12, max_depth=2),
        {"floor": scenes.material([1.0, 0.9, 0.8], kd=0.8),
         "ball": scenes.material([0.5, 0.5, 0.5], kd=0.5)},
        [scenes.plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "floor"),
         scenes.shape("sphere", [0.2, 0.1, 0.6], 0.3, mat="ball")],
        [{"type": "sphere", "center": [0.5, 0.3, 3.0], "radius": 0.8, "samples": 20,
          "color": [1.0, 1.0, 1.0]}])
    exponents = scenes.scene(
        gt.VIEW.table(), scenes.image(12, 12, max_depth=1),
        {"a": scenes.material([1.0, 1.0, 1.0], kd=0.3, ks=0.6, n=7.0),
         "b": scenes.material([1.0, 1.0, 1.0], kd=0.3, ks=0.6, n=33.0),
         "c": scenes.material([1.0, 1.0, 1.0], kd=0.3, ks=0.6, n=2.5)},
        [scenes.shape("sphere", [-0.3, 0.0, 0.0], 0.3, mat="a"),
         scenes.shape("sphere", [0.3, 0.0, 0.0], 0.3, mat="b"),
         scenes.plane([0.0, 0.0, -0.3], [0.0, 0.0, 1.0], "c")],
        [scenes.point_light([1.0, 1.0, 3.0], [1.0, 1.0, 1.0])])
    return {"tree": bt.scene(), "tangent": gt.scene(), "defaults": ld.scene(),
            "deep": mo.scene("deep"), "nine": nn.scene(), "grid": gl.scene(),
            "remainder": gr.scene(), "penumbra": pe.scene((4, 4)), "sphere20": sphere20,
            "exponents": exponents}


_RENDER = """
import hashlib, sys
from reference_tracer import load_scene, render
for p in sys.argv[1:]:
    print(hashlib.sha256(render(load_scene(p))[0].tobytes()).hexdigest())
"""



def with_scenes(written, tmp: Path, more_scenes: dict
                ) -> tuple[Path, dict[str, Path], dict[str, str]]:
    """``written`` (the tracer copy, the scene paths, their digests) plus ``more_scenes``,
    written into ``tmp`` and digested by the same tracer: the later rounds' module fixture."""
    root, paths, digests = written
    more = {n: scenes.write_scene(tmp / f"{n}.toml", sc) for n, sc in more_scenes.items()}
    names = sorted(more)
    got = dict(zip(names, _unmutated_digests(root, [more[n] for n in names]), strict=True))
    return root, {**paths, **more}, {**digests, **got}


def _unmutated_digests(root: Path, paths: list[Path]) -> list[str]:
    """:func:`_digests` of the copy as it is, each scene rendered once per test process by
    a copy of the same sources (tests/equivalence_copies.py: the later rounds' files render
    the same scenes in their own module fixtures)."""
    return equivalence_copies.digests(root, PACKAGE.name, paths, _digests)


def _digests(root: Path, paths: list[Path]) -> list[str]:
    """The digest of each scene's image, rendered by the tracer copy under ``root``."""
    return _fresh(root, _RENDER, [str(p) for p in paths]).split()


def _interpreter(root: Path | None, script: str, args: list[str], timeout: float = 600) -> str:
    """The standard output of a fresh ``python -c script *args`` in ``root`` with
    ``PYTHONPATH=root`` (``root`` None: the working directory and the project's tracer)."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    if root is not None:
        env["PYTHONPATH"] = str(root)
    return subprocess.run([sys.executable, "-c", script, *args], env=env,
                          cwd=root or Path.cwd(), capture_output=True, text=True, check=True,
                          timeout=timeout).stdout


def _fresh(root: Path | None, script: str, args: list[str], timeout: float = 600) -> str:
    """What :func:`_interpreter` prints, run in a fork of this process instead.

    The child drops this process's ``reference_tracer`` modules, puts ``root`` first on the
    path and runs ``script`` as ``__main__`` with ``sys.argv`` set, with a fresh
    interpreter's warning filters and numpy error state: the same as a fresh interpreter,
    without the ~0.2 CPU-s of interpreter start and numpy import each test paid for that."""
    if not hasattr(os, "fork"):
        return _interpreter(root, script, args, timeout)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        status = 1
        try:
            os.close(r)
            name = PACKAGE.name
            for mod in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
                del sys.modules[mod]
            if root is not None:
                sys.path.insert(0, str(root))
            sys.dont_write_bytecode = True
            os.chdir(root or Path.cwd())
            # a fresh interpreter's warning filters and numpy error state, not pytest's
            # (whose filterwarnings = error would turn a mutant's RuntimeWarning into a raise)
            warnings.resetwarnings()
            for cat in (ResourceWarning, ImportWarning, PendingDeprecationWarning,
                        DeprecationWarning):
                warnings.filterwarnings("ignore", category=cat)
            warnings.filterwarnings("default", category=DeprecationWarning, module="__main__")
            np.seterr(divide="warn", over="warn", under="ignore", invalid="warn")
            import contextlib
            import io

            sys.argv = ["-c", *args]
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(script, "<string>", "exec"), {"__name__": "__main__"})
            where = Path(sys.modules[name].__file__)
            assert where.is_relative_to(root or PACKAGE.parent), where
            text = out.getvalue()
            status = 0
        except BaseException:  # noqa: BLE001 - reported to the parent as the child's stderr
            import traceback

            text = "ERROR\n" + traceback.format_exc()
        try:
            data = text.encode()
            while data:
                data = data[os.write(w, data):]
        finally:
            os._exit(status)
    os.close(w)
    with os.fdopen(r, "rb") as f:
        ready, _, _ = select.select([f], [], [], timeout)
        if not ready:
            os.kill(pid, signal.SIGKILL)
        data = f.read()
    _, status = os.waitpid(pid, 0)
    text = data.decode()
    if status != 0:
        raise RuntimeError(f"the script in a fork ended with status {status}:\n{text}")
    return text


@pytest.fixture(scope="module")
def written(tmp_path_factory) -> tuple[Path, dict[str, Path], dict[str, str]]:
    """A copy of the tracer, the scenes written out, and the unmutated copy's digests."""
    tmp = tmp_path_factory.mktemp("equiv")
    # one copy per test process, handed out again while its files are the package's
    # (every test writes its mutant's file back): tests/equivalence_copies.py
    root = equivalence_copies.pristine_copy(PACKAGE, lambda: tmp)
    paths = {n: scenes.write_scene(tmp / f"{n}.toml", sc) for n, sc in _scenes().items()}
    names = sorted(paths)
    return root, paths, dict(zip(names, _unmutated_digests(root, [paths[n] for n in names]),
                                 strict=True))


@pytest.mark.slow  # the module fixture renders every scene
def test_the_copys_byte_code_is_checked_against_its_source(written):
    # a mutant written into the copy must be what runs: every .pyc is hash-based and
    # checked (PEP 552 flags 0b11), never trusted by a modification time a same-size
    # edit in the same second would leave unchanged
    pycs = sorted((written[0] / PACKAGE.name).rglob("*.pyc"))
    assert len(pycs) >= len(list((written[0] / PACKAGE.name).rglob("*.py")))
    assert {int.from_bytes(p.read_bytes()[4:8], "little") for p in pycs} == {0b11}


@pytest.mark.slow  # the module fixture renders every scene
def test_a_fork_renders_with_the_copy_as_a_fresh_process_does(written):
    # the harness itself: a mutant that changes an image changes its digest, and the fork
    # gives the digests a fresh ``python -c _RENDER`` with ``PYTHONPATH=copy`` gives
    root, paths, original = written
    m = _by_key()["camera.py:24:21-24:24:constant:2.0->3.0#0"]  # the field of view
    target = root / PACKAGE.name / m.file
    source = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        forked = _digests(root, [paths["exponents"]])
        fresh = _interpreter(root, _RENDER, [str(paths["exponents"])]).split()
    finally:
        target.write_text(source, encoding="utf-8")
    assert forked == fresh != [original["exponents"]]


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(RENDERED))
def test_mutant_renders_its_scenes_bit_identically(key, written):
    root, paths, original = written
    m = _by_key()[key]
    target = root / PACKAGE.name / m.file
    source = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        names = RENDERED[key]
        got = _digests(root, [paths[n] for n in names])
    finally:
        target.write_text(source, encoding="utf-8")
    assert got == [original[n] for n in names], (m.id, key)


class _StripAnnotations(ast.NodeTransformer):
    def visit_arg(self, node: ast.arg) -> ast.arg:
        node.annotation = None
        return node

    def visit_FunctionDef(self, node: ast.FunctionDef) -> ast.FunctionDef:
        node.returns = None
        self.generic_visit(node)
        return node

    def visit_AnnAssign(self, node: ast.AnnAssign) -> ast.AnnAssign:
        node.annotation = ast.Constant(None)
        return node


def _stripped(text: str) -> str:
    return ast.unparse(_StripAnnotations().visit(ast.parse(text)))


@pytest.mark.parametrize("key", ANNOTATIONS)
def test_annotation_mutant_changes_only_an_unevaluated_annotation(key):
    m = _by_key()[key]
    original = (PACKAGE / m.file).read_text(encoding="utf-8")
    mutated = mutation.mutated_source(m, PACKAGE)
    assert mutated != ast.unparse(ast.parse(original))
    assert _stripped(mutated) == _stripped(original)
    # PEP 563: annotations stay strings; nothing in the tracer evaluates them
    assert "from __future__ import annotations" in original
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "get_type_hints" not in text and "__annotations__" not in text, path


def test_png_row_block_changes_no_byte(monkeypatch):
    """431: ``ROW_BLOCK`` 64 → 65 only regroups the rows encoded at a time."""
    import io

    from reference_tracer import image

    rng = np.random.default_rng(5)
    img = rng.uniform(-0.1, 1.1, (131, 7, 3))

    def files() -> list[bytes]:
        out = []
        for writer in (image.png16_writer(img), image.png8_writer(img, image.srgb_encode)):
            buf = io.BytesIO()
            writer(buf)
            out.append(buf.getvalue())
        return out

    before = files()
    monkeypatch.setattr(image, "ROW_BLOCK", 65)
    assert files() == before


def test_quantize_is_only_asked_for_8_or_16_bits():
    """443: ``bits > 8`` → ``bits > 9`` picks the same dtype for 8 and 16 bits, the only
    widths the tracer asks for."""
    from reference_tracer import image

    calls = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name | ast.Attribute)
                    and getattr(node.func, "id", getattr(node.func, "attr", "")) == "quantize"):
                bits = node.args[1] if len(node.args) > 1 else None
                calls.append(None if bits is None else ast.literal_eval(bits))
    assert calls and set(calls) <= {None, 8, 16}, calls
    x = np.linspace(-0.1, 1.1, 300).reshape(-1, 1, 3)
    for bits, dtype in ((8, np.uint8), (16, np.uint16)):
            assert image.quantize(x, bits).dtype == dtype
