"""Run POV-Ray 3.7 headless and reproducibly, and parse its render statistics.

The command line is the one of docs/povray-semantics.md §2 and §10:
``povray -D -A +WT1 +FN16 File_Gamma=1.0 +W… +H… +I… +O…`` — no display, no
antialiasing, one thread (the shadow cache makes multi-threaded renders order
dependent, §10), 16-bit PNG with linear encoding (§2).

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from ..image import atomic_write

#: How to get POV-Ray where it is missing (Debian package ``povray``, 3.7.0.10).
INSTALL_HINT = "POV-Ray not installed: run `sudo apt-get install -y povray`"


class PovrayError(RuntimeError):
    """POV-Ray is missing, failed, or produced no image."""


@dataclass
class PovrayResult:
    """What a POV-Ray run reported."""

    command: list[str]
    version: str
    rays: int | None = None
    shadow_rays: int | None = None
    shadow_rays_blocked: int | None = None
    reflected_rays: int | None = None
    refracted_rays: int | None = None
    tir_rays: int | None = None
    trace_seconds: float | None = None
    wall_seconds: float = 0.0
    log: str = field(default="", repr=False)


def povray_available() -> bool:
    """Whether a ``povray`` executable is on the PATH."""
    return shutil.which("povray") is not None


def povray_version() -> str:
    """POV-Ray's version string, e.g. ``3.7.0.10.unofficial``."""
    exe = shutil.which("povray")
    if exe is None:
        raise PovrayError(INSTALL_HINT)
    out = subprocess.run([exe, "--version"], capture_output=True, text=True, check=False)
    m = re.search(r"POV-Ray\s+(\S+)", out.stdout + out.stderr)
    return m.group(1) if m else "unknown"


def povray_command(pov: str, png: str, width: int, height: int, threads: int = 1) -> list[str]:
    """The headless command line (§2 output); ``+WT1`` by default, reproducible (§10).

    ``threads`` > 1 is for timing only: POV-Ray's shadow cache makes such renders depend
    on the order of the render blocks.
    """
    return ["povray", "-D", "-A", f"+WT{threads}", "+FN16", "File_Gamma=1.0", f"+W{width}",
            f"+H{height}", f"+I{pov}", f"+O{png}"]


_INT = r"\s+(\d+)"


def parse_statistics(log: str, result: PovrayResult) -> PovrayResult:
    """Fill ``result``'s counters from POV-Ray's render statistics text."""

    def grab(pattern: str) -> int | None:
        m = re.search(pattern, log)
        return int(m.group(1)) if m else None

    result.rays = grab(r"(?m)^Rays:" + _INT)
    m = re.search(r"Shadow Ray Tests:\s+(\d+)\s+Succeeded:\s+(\d+)", log)
    if m:
        result.shadow_rays, result.shadow_rays_blocked = int(m.group(1)), int(m.group(2))
    result.reflected_rays = grab(r"Reflected Rays:" + _INT)
    result.refracted_rays = grab(r"Refracted Rays:" + _INT)
    result.tir_rays = grab(r"Total Internal:" + _INT) or 0
    m = re.search(r"Trace Time:.*?\(([\d.]+) seconds\)", log)
    result.trace_seconds = float(m.group(1)) if m else None
    return result


def render_sdl(sdl: str, out_png: str | Path, width: int, height: int, *,
               pov_path: str | Path | None = None, timeout: float = 600.0) -> PovrayResult:
    """Render SDL text to a 16-bit linear PNG with POV-Ray.

    Parameters
    ----------
    sdl : str
        The scene text.
    out_png : path
        Where the image goes; written only if POV-Ray succeeds (rendered to a temporary
        file in the same directory first).
    pov_path : path, optional
        Keep the SDL here; otherwise it lives in a temporary directory.

    Raises
    ------
    PovrayError
        If POV-Ray is not installed or fails.
    """
    import time

    exe = shutil.which("povray")
    if exe is None:
        raise PovrayError(INSTALL_HINT)
    out_png = Path(out_png)
    version = povray_version()
    with tempfile.TemporaryDirectory(prefix="povray-") as tmp:
        pov = Path(pov_path) if pov_path is not None else Path(tmp) / "scene.pov"
        pov.write_text(sdl, encoding="utf-8")
        tmp_png = Path(tmp) / "out.png"
        cmd = povray_command(str(pov), str(tmp_png), width, height)
        t0 = time.perf_counter()
        proc = subprocess.run([exe, *cmd[1:]], capture_output=True, text=True,
                              timeout=timeout, check=False, cwd=tmp)
        wall = time.perf_counter() - t0
        log = proc.stdout + proc.stderr
        if proc.returncode != 0 or not tmp_png.exists():
            tail = [ln for ln in log.strip().splitlines() if ln.strip()][-3:]
            raise PovrayError(f"POV-Ray failed (exit {proc.returncode}): " + " | ".join(tail))
        from safe_io.images import MAX_PNG_BYTES
        from safe_io.read import read_bytes

        data = read_bytes(tmp_png, "POV-Ray's image", max_bytes=MAX_PNG_BYTES, error=PovrayError)
        atomic_write(out_png, lambda f: f.write(data))
    res = PovrayResult(povray_command(str(pov_path or "scene.pov"), str(out_png), width, height),
                       version, wall_seconds=wall, log=log)
    return parse_statistics(log, res)
