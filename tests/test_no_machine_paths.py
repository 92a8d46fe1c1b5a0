"""No tracked file names a path of the machine it was written on: a reproduce command or a
verdict that points outside the repository cannot be followed from a fresh clone."""

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: Absolute paths of the build machines' work trees and home directories.
MACHINE_PATH = re.compile(r"(?<![\w.])/(?:work|home|root)/[\w.-]+/")


def test_no_tracked_file_names_a_machine_path():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split()
    found = []
    for name in files:
        path = ROOT / name
        if path.suffix in (".png", ".npy", ".npz", ".exr") or not path.is_file():
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        found += [f"{name}: {m.group(0)}" for m in MACHINE_PATH.finditer(text)]
    assert found == []
