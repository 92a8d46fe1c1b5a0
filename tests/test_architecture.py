"""Architecture rules that a scan of the source can enforce.

``optics_checks`` judges implementations through the protocol, so it may reach the
reference tracer only through its adapter modules ``optics_checks/adapters/reference*.py``
(issue 15, item 4). Any other import of ``reference_tracer`` — at module level or inside
a function, absolute or via ``importlib`` with a literal name — fails this test.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "optics_checks"
DOORS = sorted(PACKAGE.glob("adapters/reference*.py"))


def tracer_imports(path: Path) -> list[str]:
    """``line: statement`` for every import of ``reference_tracer`` in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []

    def hit(name: str | None) -> bool:
        return name is not None and (name == "reference_tracer"
                                     or name.startswith("reference_tracer."))

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names if hit(a.name)]
        elif isinstance(node, ast.ImportFrom):
            names = [node.module] if node.level == 0 and hit(node.module) else []
        elif (isinstance(node, ast.Call) and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
              and (getattr(node.func, "attr", None) == "import_module"
                   or getattr(node.func, "id", None) in {"import_module", "__import__"})):
            names = [node.args[0].value] if hit(node.args[0].value) else []
        else:
            continue
        found += [f"{node.lineno}: {n}" for n in names]
    return found


def test_the_doors_exist():
    assert [p.name for p in DOORS] == ["reference.py", "reference32.py", "reference_perturbed.py",
                                       "reference_povray.py"]


@pytest.mark.parametrize("path", sorted(p for p in PACKAGE.rglob("*.py") if p not in DOORS),
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_optics_checks_reaches_the_tracer_only_through_its_adapters(path):
    assert tracer_imports(path) == [], (
        f"{path.relative_to(ROOT)} imports reference_tracer; go through the protocol "
        f"(optics_checks/adapters/reference*.py) instead")


def test_the_scan_sees_every_import_form(tmp_path):
    src = tmp_path / "m.py"
    src.write_text("import reference_tracer.scene\n"
                   "def f():\n"
                   "    from reference_tracer.image import read_png\n"
                   "    import importlib\n"
                   "    importlib.import_module('reference_tracer.povray')\n"
                   "    from . import reference_tracer_like\n"
                   "    import reference_tracerish\n", encoding="utf-8")
    assert tracer_imports(src) == ["1: reference_tracer.scene", "3: reference_tracer.image",
                                   "5: reference_tracer.povray"]
