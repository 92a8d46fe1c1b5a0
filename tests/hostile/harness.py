"""Run one hostile input and classify what happened.

Every input ends in exactly one of three outcomes:

``rejected``
    a clean rejection: the documented exception (:class:`SceneError`, one line) or, for
    a command, exit status 2 with exactly one line on standard error naming the problem,
    no traceback, and no file created or changed;
``accepted``
    accepted and done: a scene that renders (small) to finite pixels with no warning, a
    command that exits 0 (or 1 where the command documents it) and wrote what it said;
``bad``
    anything else (a traceback, another exception, NaN or infinite pixels, a
    RuntimeWarning, a message of several lines, a file left behind or clobbered). The
    fuzzer's target is zero of these.

Used by the short fuzz run of the test suite (``tests/hostile/test_fuzz.py``) and by the
long run ``benchmarks/fuzz.py``.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import traceback
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REJECTED, ACCEPTED, BAD = "rejected", "accepted", "bad"

#: A render still running at the time limit: reported on its own, with what the scene
#: holds (:func:`_cost`), so that a ray tree that explodes can be told from a scene that is
#: slow within the documented polynomial limits (light points × objects). The short run in
#: the suite counts it as a failure.
TIMEOUT = "timeout"

#: Size accepted scenes are rendered at: enough to hit every object seen by the camera
#: centre region, small enough for 10⁴ scenes in minutes.
RENDER_SIZE = (3, 2)


@dataclass
class Outcome:
    """How one input ended; ``detail`` explains a ``bad`` (or a rejection's message)."""

    kind: str
    detail: str = ""


def _tb(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
    return f"{type(exc).__name__}: {str(exc)[:200]}{where}"


def _one_clean_line(msg: str) -> bool:
    return "\n" not in msg and "\x1b" not in msg and 0 < len(msg) <= 600


class RenderTimeout(BaseException):
    """A render past the fuzzer's time limit (raised by SIGPROF or SIGALRM)."""


def _alarm(signum, frame):
    raise RenderTimeout()


#: Most CPU seconds an accepted scene may take to render at :data:`RENDER_SIZE` before it
#: counts as bad (the legal maxima — 2^18 light points — render at that size in seconds).
#: CPU time, not wall time: on a shared machine a 5 CPU-s render took 44 s of wall time.
TIME_LIMIT = 30.0
#: The wall-clock backstop, for a render that waits instead of computing.
WALL_LIMIT_FACTOR = 10.0


def scene_outcome(data: bytes | str, render_size: tuple[int, int] = RENDER_SIZE,
                  time_limit: float = TIME_LIMIT) -> Outcome:
    """Load a scene file's bytes like ``load_scene``, and render it small if accepted
    (within ``time_limit`` CPU seconds)."""
    from reference_tracer.fields import SceneError
    from reference_tracer.render import render, with_overrides
    from reference_tracer.scene import decode_scene, parse_scene, parse_toml

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            text = data if isinstance(data, str) else decode_scene(data, "fuzz.toml")
            scene = parse_scene(parse_toml(text, "fuzz.toml"), "fuzz.toml")
    except SceneError as e:
        msg = str(e)
        return Outcome(REJECTED, msg) if _one_clean_line(msg) else Outcome(BAD, f"message {msg!r}")
    except Exception as e:  # noqa: BLE001 - classifying is the point
        return Outcome(BAD, "load: " + _tb(e))
    w, h = render_size
    scene = with_overrides(scene, width=w, height=h)
    previous = signal.signal(signal.SIGPROF, _alarm), signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_PROF, time_limit)
    signal.setitimer(signal.ITIMER_REAL, WALL_LIMIT_FACTOR * time_limit)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            img, _ = render(scene, workers=1)
    except SceneError as e:  # refused at render time (the ray-tree bound)
        msg = str(e)
        return Outcome(REJECTED, msg) if _one_clean_line(msg) else Outcome(BAD, f"message {msg!r}")
    except RenderTimeout:
        return Outcome(TIMEOUT, f"render: still running after {time_limit:g} CPU-s (or "
                                f"{WALL_LIMIT_FACTOR * time_limit:g} s) at {w}x{h} "
                                f"({_cost(scene)})")
    except Exception as e:  # noqa: BLE001
        return Outcome(BAD, "render: " + _tb(e))
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, previous[0])
        signal.signal(signal.SIGALRM, previous[1])
    if img.shape != (h, w, 3) or not np.all(np.isfinite(img)):
        return Outcome(BAD, f"render: {int(np.sum(~np.isfinite(img)))} non-finite values")
    return Outcome(ACCEPTED)


def _cost(scene) -> str:
    """What makes a render long: depth, branching materials, light points, objects."""
    from reference_tracer.ray_tree import light_points

    branching = any(o.material.kr > 0 and o.material.kt > 0 for o in scene.objects)
    points = light_points(scene)
    return (f"max_depth {scene.image.max_depth}, branching {branching}, min_weight "
            f"{scene.image.min_weight:g}, {points} light points, {len(scene.objects)} objects")


def _snapshot(d: Path) -> dict[str, tuple[int, int, int]]:
    out = {}
    for root, dirs, files in os.walk(d):
        for name in files + dirs:
            p = Path(root) / name
            st = os.lstat(p)
            out[str(p.relative_to(d))] = (st.st_mode, st.st_size, st.st_mtime_ns)
    return out


def command_outcome(main, argv: list[str], workdir: Path, prog: str,
                    ok_codes: tuple[int, ...] = (0,), expect_written: tuple[str, ...] = ()
                    ) -> Outcome:
    """Run ``main(argv)`` in-process with ``workdir`` as the current directory.

    A rejection must exit 2 with one clean line starting with ``prog`` on stderr and
    leave ``workdir`` exactly as it was; success must exit with one of ``ok_codes`` and
    leave no temporary file (and have written ``expect_written``, relative to workdir).
    """
    before = _snapshot(workdir)
    err, out = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(workdir)
    try:
        with (contextlib.redirect_stderr(err), contextlib.redirect_stdout(out),
              warnings.catch_warnings()):
            warnings.simplefilter("error")
            try:
                code = main(argv)
            except SystemExit as e:  # argparse
                code = e.code if isinstance(e.code, int) else 2
    except Exception as e:  # noqa: BLE001
        return Outcome(BAD, f"{argv!r}: " + _tb(e))
    finally:
        os.chdir(cwd)
    after = _snapshot(workdir)
    stderr = err.getvalue()
    temps = [k for k in after if k.endswith(".tmp") and k not in before]
    if temps:
        return Outcome(BAD, f"{argv!r}: temporary files left: {temps}")
    if code == 2:
        lines = stderr.splitlines()
        if len(lines) != 1 or not lines[0].startswith(prog) or "Traceback" in stderr:
            return Outcome(BAD, f"{argv!r}: exit 2 with stderr {stderr[:300]!r}")
        if after != before:
            changed = sorted(set(after.items()) ^ set(before.items()))
            return Outcome(BAD, f"{argv!r}: rejected but files changed: {changed[:3]}")
        return Outcome(REJECTED, lines[0])
    if code in ok_codes:
        if "Traceback" in stderr:
            return Outcome(BAD, f"{argv!r}: traceback on stderr")
        missing = [p for p in expect_written if not (workdir / p).is_file()]
        if missing:
            return Outcome(BAD, f"{argv!r}: exit {code} but {missing} not written")
        return Outcome(ACCEPTED)
    return Outcome(BAD, f"{argv!r}: exit {code}, stderr {stderr[:300]!r}")


TINY_SCENE = """[camera]
position = [0, -5, 2]
look_at = [0, 0, 0]
[image]
width = 4
height = 3
[materials.m]
color = [1, 0, 0]
[[objects]]
shape = "sphere"
center = [0, 0, 0]
radius = 1
material = "m"
[[lights]]
type = "point"
position = [0, -5, 5]
"""


def prepare_workdir(d: Path) -> tuple[str, ...]:
    """A scratch directory with the special files a hostile command line may name."""
    (d / "tiny.toml").write_text(TINY_SCENE)
    (d / "bad.toml").write_bytes(b"[camera\n\xff")
    (d / "dir").mkdir(exist_ok=True)
    (d / "sub").mkdir(exist_ok=True)
    (d / "existing.png").write_bytes(b"not a png, must survive a rejected run")
    if not (d / "fifo").exists():
        os.mkfifo(d / "fifo")
    if not (d / "link.png").is_symlink():
        os.symlink(d / "existing.png", d / "link.png")
    return ("existing.png", "fifo", "link.png", "dir", "tiny.toml")


def _tracer_main(argv):
    from reference_tracer.cli import main

    return main(argv)


def _checks_main(argv):
    from optics_checks.cli import main

    return main(argv)


MAINS = {"reference-tracer": _tracer_main, "optics-checks": _checks_main}


def prepare_clash_workdir(d: Path) -> None:
    """The inputs a clashing command line names, each with a hard link and reachable
    through ``sub/..`` and the symbolic link ``alias`` to the directory itself."""
    import shutil

    import numpy as np

    root = Path(__file__).resolve().parents[2]
    (d / "s.toml").write_text(TINY_SCENE)
    (d / "scene.png").write_text(TINY_SCENE)  # a TOML scene named .png
    shutil.copy(root / "optics_checks" / "lab" / "data" / "snell_acrylic.csv", d / "d.csv")
    shutil.copy(d / "d.csv", d / "d.png")  # a CSV whose default plot is itself
    shutil.copy(d / "d.csv", d / "summary.csv")
    if not (d / "a.png").exists():
        from reference_tracer.image import write_png16

        write_png16(d / "a.png", np.full((3, 4, 3), 0.25))
        write_png16(d / "b.png", np.full((3, 4, 3), 0.5))
    for name in ("p.png", "j.json", "o.png"):
        (d / name).write_text("an earlier output")
    (d / "sub").mkdir(exist_ok=True)
    if not (d / "alias").is_symlink():
        os.symlink(d, d / "alias")
    for name in ("s.toml", "scene.png", "d.csv", "d.png", "summary.csv", "a.png", "b.png",
                 "p.png", "j.json", "o.png"):
        link = d / f"hard-{name}"
        if link.exists():
            link.unlink()
        os.link(d / name, link)


def clash_outcome(tool: str, argv: list[str], target: str, workdir: Path) -> Outcome:
    """A command line whose output is an input or another output: it must be rejected
    (exit 2, one line, nothing changed); anything else is ``bad``."""
    prepare_clash_workdir(workdir)
    argv = [a.replace("{abs}", str(workdir)) for a in argv]
    before = (workdir / target).read_bytes()
    out = command_outcome(MAINS[tool], argv, workdir, tool, ok_codes=())
    if out.kind == REJECTED and (workdir / target).read_bytes() != before:
        return Outcome(BAD, f"{argv!r}: {target} changed")
    return out  # exit 0 or 1 (it ran with an output onto an input) is already bad


def campaign_outcome(data: bytes, workdir: Path) -> Outcome:
    """``optics-checks campaign c.toml --out out`` on a hostile campaign file.

    A file that loads and expands into tasks is ``accepted`` without starting Dask (the
    command would run it) — unless it selects no check, which must have been refused. A
    refused file must leave no ``out`` directory: everything is checked before it is
    created.
    """
    path = workdir / "c.toml"
    path.write_bytes(data)
    out_dir = workdir / "out"
    if out_dir.exists():
        import shutil

        shutil.rmtree(out_dir)
    try:
        from optics_checks.campaign.config import CampaignError, load_campaign
        from optics_checks.campaign.task import build_tasks

        tasks = build_tasks(load_campaign(path))
    except CampaignError:
        pass  # the command must refuse it cleanly: run it
    except Exception as e:  # noqa: BLE001
        return Outcome(BAD, "load: " + _tb(e))
    else:
        if not tasks or any(not t["checks"] for t in tasks):
            return Outcome(BAD, f"campaign selecting no check accepted: {data[:200]!r}")
        return Outcome(ACCEPTED)
    return command_outcome(_checks_main, ["campaign", "c.toml", "--out", "out"], workdir,
                           "optics-checks", ok_codes=())


def compare_outcome(a: bytes, b: bytes, heatmap: bool, workdir: Path) -> Outcome:
    """``reference-tracer compare a.png b.png [--heatmap h.png]`` on hostile PNGs."""
    (workdir / "a.png").write_bytes(a)
    (workdir / "b.png").write_bytes(b)
    (workdir / "h.png").unlink(missing_ok=True)
    argv = ["compare", "a.png", "b.png"] + (["--heatmap", "h.png"] if heatmap else [])
    return command_outcome(_tracer_main, argv, workdir, "reference-tracer", ok_codes=(0, 1),
                           expect_written=("h.png",) if heatmap else ())
