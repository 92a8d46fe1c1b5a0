"""Command line: ``reference-tracer render | scenes | povray | compare | golden``.

Exit status 0 on success, 2 on bad input (a scene error, a bad option, an unwritable
output path), with a one-line message naming the problem and never a traceback; 130
after Ctrl-C and 143 after SIGTERM, one line and no output file left behind. Options
are checked against the same documented limits as scene files
(:mod:`reference_tracer.limits`), and every output path is checked before rendering
starts; outputs are written together (all or none, see :mod:`reference_tracer.image`).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

# The tracer does no linear algebra worth threads; without this, importing numpy
# starts OpenBLAS's thread pool, whose spinning costs ~50 ms of CPU per process
# (docs/speed.md). Set before numpy loads; a value the user set is kept.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from safe_io.signals import Terminated, sigterm_raises  # noqa: E402

from . import limits  # noqa: E402
from .fields import SceneError, one_line, show  # noqa: E402
from .image import OutputError  # noqa: E402


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, with errors on one line (no usage block): ``PROG: error: ... (see
    PROG --help)``, exit status 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def _int_in(lo: int, hi: int):
    """An argparse type: an integer in ``[lo, hi]``."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer from {lo} to {hi}, got {show(text)}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(
                f"expected an integer from {lo} to {hi}, got {show(v)}")
        return v

    parse.__name__ = "integer"
    return parse


def _threshold(text: str) -> float:
    """An argparse type: a finite number >= 0, or N/65535 written as ``NLSB``."""
    t = text.strip().lower()
    try:
        v = float(t[:-3]) / 65535.0 if t.endswith("lsb") else float(t)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and v >= 0.0):
        raise argparse.ArgumentTypeError(f"expected a number >= 0 (or N LSB, e.g. 2lsb), "
                                         f"got {show(text)}")
    return v


def _percent(text: str) -> float:
    """An argparse type: a percentage in [0, 100]."""
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not 0.0 <= v <= 100.0:
        raise argparse.ArgumentTypeError(f"expected a percentage from 0 to 100, "
                                         f"got {show(text)}")
    return v


_positive_int = _int_in(1, 1 << 31)
_side = _int_in(1, limits.MAX_IMAGE_SIDE)
_depth = _int_in(1, limits.MAX_DEPTH)
_workers = _int_in(1, limits.MAX_WORKERS)


def _output_path(text: str, option: str) -> Path:
    from .image import check_output

    return check_output(text, option)


def _no_clash(inputs: list[tuple[str, str | Path | None]],
              outputs: list[tuple[str, str | Path | None]]) -> None:
    """Refuse, before any work, an output that is an input or another output (the same
    file however it is spelt: symbolic links followed, hard links compared by inode)."""
    from safe_io import refuse_clashes

    refuse_clashes(inputs, outputs, error=UsageError)


def _scene_input(spec: str) -> tuple[str, str | None]:
    """The scene argument as an input for :func:`_no_clash` (None for a built-in name)."""
    return ("SCENE", spec if os.path.exists(spec) else None)


def build_parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="reference-tracer",
                      description="Minimal exact reference ray tracer (numpy).")
    from . import __version__

    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("render", help="render a scene file or built-in scene to a 16-bit PNG")
    r.add_argument("scene", nargs="?", default="reference",
                   help="a TOML scene file or a built-in scene name (default: reference)")
    r.add_argument("-o", "--output", help="16-bit linear PNG to write (default: SCENE.png)")
    r.add_argument("--width", type=_side, help="image width in pixels")
    r.add_argument("--height", type=_side, help="image height in pixels")
    r.add_argument("--depth", type=_depth,
                   help=f"maximum recursion level (1 = direct light only; at most "
                        f"{limits.MAX_DEPTH})")
    r.add_argument("--precision", choices=("float64", "float32"),
                   help="floating-point format of the render (default: the scene's, float64)")
    r.add_argument("--preview", help="also write an 8-bit sRGB preview PNG here")
    r.add_argument("--workers", type=_workers, help="worker processes (default: one per core)")
    r.add_argument("--stats-json", help="write the render statistics as JSON here")
    r.add_argument("-q", "--quiet", action="store_true", help="print no statistics")

    sub.add_parser("scenes", help="list the built-in scenes")

    pv = sub.add_parser("povray", help="export a scene to POV-Ray SDL and render it with POV-Ray")
    pv.add_argument("scene", help="a TOML scene file or a built-in scene name")
    pv.add_argument("-o", "--output", help="16-bit linear PNG to write (default: SCENE.povray.png)")
    pv.add_argument("--pov", help="where to write the SDL (default: next to the output, .pov)")
    pv.add_argument("--width", type=_side, help="image width in pixels")
    pv.add_argument("--height", type=_side, help="image height in pixels")
    pv.add_argument("--depth", type=_depth, help="maximum recursion level")
    pv.add_argument("--approximate", action="store_true",
                    help="export features POV-Ray cannot express exactly as their closest "
                         "POV-Ray construct, and say which")
    pv.add_argument("--export-only", action="store_true", help="write the SDL, do not render")
    pv.add_argument("-q", "--quiet", action="store_true", help="print no statistics")

    c = sub.add_parser("compare", help="compare two PNG images (errors, PSNR, heat map)",
                       description="Compare two PNG images against the exact-subset "
                                   "tolerance. Exit status: 0 within tolerance, 1 beyond it, "
                                   "2 bad input (unreadable image, sizes differ, bad path).")
    c.add_argument("a", help="first PNG (e.g. the tracer's)")
    c.add_argument("b", help="second PNG (e.g. POV-Ray's)")
    c.add_argument("--heatmap", help="write an 8-bit heat map of |a - b| here")
    c.add_argument("--fail", type=_threshold, metavar="X",
                   help="a pixel fails when its |a - b| (largest channel, linear, 1 = white) "
                        "is over X; with --fail, --failpercent or --warn the exact-subset "
                        "tolerance is replaced by these thresholds (default X: 1e-3)")
    c.add_argument("--failpercent", type=_percent, metavar="P",
                   help="fail when more than P %% of the pixels fail (default 0)")
    c.add_argument("--warn", type=_threshold, metavar="X",
                   help="report the pixels whose |a - b| is over X, without failing")

    g = sub.add_parser("golden", help="regenerate or check the POV-Ray golden images")
    g.add_argument("action", choices=("check", "regenerate", "list", "report"),
                   help="check: re-render with POV-Ray and the tracer and compare (changes "
                        "nothing); regenerate: re-render the POV-Ray images and rewrite the "
                        "manifest; report: check, then write docs/golden.md and thumbs/")
    g.add_argument("cases", nargs="*", help="case names (default: all)")
    g.add_argument("--root", help="golden folder (default: the checkout's golden/)")
    g.add_argument("--no-povray", action="store_true",
                   help="check: skip re-rendering with POV-Ray (tracer comparison only)")
    g.add_argument("--report", metavar="DIR",
                   help="check/report: also write an HTML page DIR/index.html (tracer | "
                        "POV-Ray | |Δ| | FLIP per case)")
    return p


def _load(args):
    """The scene with the command line's overrides, checked against the same limits."""
    from .render import with_overrides
    from .scene import check_image_size, load_scene

    scene = with_overrides(load_scene(args.scene), args.width, args.height, args.depth,
                           getattr(args, "precision", None))
    if args.width is not None or args.height is not None:
        check_image_size(scene.image.width, scene.image.height, "--width/--height")
    return scene


def _cmd_render(args) -> int:
    from .image import png8_srgb_writer, png16_writer, write_together
    from .render import render

    out = _output_path(args.output or f"{Path(args.scene).stem}.png", "--output")
    preview = _output_path(args.preview, "--preview") if args.preview else None
    stats_json = _output_path(args.stats_json, "--stats-json") if args.stats_json else None
    _no_clash([_scene_input(args.scene)],
              [("--output", out), ("--preview", preview), ("--stats-json", stats_json)])
    scene = _load(args)
    img, stats = render(scene, workers=args.workers, progress=not args.quiet)
    outputs = [(out, png16_writer(img), "wb")]
    if preview:
        outputs.append((preview, png8_srgb_writer(img), "wb"))
    if stats_json:
        text = json.dumps(stats.as_dict(), indent=2) + "\n"
        outputs.append((stats_json, lambda f: f.write(text), "w"))
    write_together(outputs)
    if not args.quiet:
        print(f"wrote {out} ({scene.image.width}x{scene.image.height}, 16-bit linear)")
        print(stats.report())
    return 0


def _cmd_scenes(args) -> int:
    from .scene import builtin_scenes, load_scene

    for name in builtin_scenes():
        s = load_scene(name)
        print(f"{name:<28} {len(s.objects)} objects, {len(s.lights)} lights, "
              f"{s.image.width}x{s.image.height}")
    return 0


def _cmd_povray(args) -> int:
    from .image import atomic_write
    from .povray import ExportError, PovrayError, export_scene, render_sdl

    out = _output_path(args.output or f"{Path(args.scene).stem}.povray.png", "--output")
    pov = _output_path(args.pov or str(out.with_suffix(".pov")), "--pov")
    _no_clash([_scene_input(args.scene)],
              [("--pov", pov)] if args.export_only else [("--output", out), ("--pov", pov)])
    scene = _load(args)
    try:
        exp = export_scene(scene, approximate=args.approximate)
    except ExportError as e:
        raise UsageError(str(e)) from None
    for note in exp.notes:
        print(f"approximated: {note}", file=sys.stderr)
    if args.export_only:
        atomic_write(pov, lambda f: f.write(exp.sdl), mode="w")
        if not args.quiet:
            print(f"wrote {pov}")
        return 0
    try:
        res = render_sdl(exp.sdl, out, exp.width, exp.height)
    except PovrayError as e:
        raise UsageError(str(e)) from None
    atomic_write(pov, lambda f: f.write(exp.sdl), mode="w")
    if not args.quiet:
        print(f"wrote {pov} and {out} ({exp.width}x{exp.height}, 16-bit linear, POV-Ray "
              f"{res.version})")
        print(f"POV-Ray: {res.rays} rays, {res.shadow_rays} shadow rays, "
              f"{res.reflected_rays or 0} reflected ({res.tir_rays} total internal), "
              f"{res.refracted_rays or 0} refracted, trace time {res.trace_seconds} s")
    return 0


def _read_image(path: str):
    from .image import read_png

    if not Path(path).is_file():
        raise UsageError(f"cannot read image {path!r}: no such file")
    try:
        return read_png(path)
    except Exception as e:  # pypng raises its own FormatError family
        raise UsageError(f"cannot read image {path!r}: {e}") from None


def _cmd_compare(args) -> int:
    from .compare import compare, write_heatmap

    heat = _output_path(args.heatmap, "--heatmap") if args.heatmap else None
    _no_clash([("A", args.a), ("B", args.b)], [("--heatmap", heat)])
    a, b = _read_image(args.a), _read_image(args.b)
    if a.shape != b.shape:
        raise UsageError(f"image sizes differ: {args.a} is {a.shape[1]}x{a.shape[0]}, "
                         f"{args.b} is {b.shape[1]}x{b.shape[0]}")
    result = compare(a, b)
    print(result.report())
    passed = result.passed
    if args.fail is not None or args.failpercent is not None or args.warn is not None:
        from .compare import MAX_ERROR, Thresholds

        gate = Thresholds(MAX_ERROR if args.fail is None else args.fail,
                          args.failpercent or 0.0, args.warn)
        passed, lines = gate.judge(a, b)
        print("\n".join(lines))
    if heat:
        write_heatmap(heat, a, b)
        print(f"wrote {heat}")
    return 0 if passed else 1  # a CI gate: 1 when the tolerance fails


def _cmd_golden(args) -> int:
    from .povray import golden

    root = Path(args.root) if args.root else golden.DEFAULT_ROOT
    if not (root / "manifest.toml").is_file():
        raise UsageError(f"--root: no manifest.toml in {str(root)!r}")
    try:
        manifest = golden.read_manifest(root)
    except (ValueError, TypeError) as e:
        raise UsageError(f"{root / 'manifest.toml'}: {e}") from None
    known = {c.name for c in manifest.cases}
    unknown = [n for n in args.cases if n not in known]
    if unknown:
        raise UsageError(f"unknown golden case(s): {', '.join(unknown)} "
                         f"(known: {', '.join(sorted(known))})")
    if args.report is not None:
        if args.action not in ("check", "report"):
            raise UsageError(f"--report goes with golden check or golden report, not "
                             f"{args.action}")
        rep = Path(args.report)
        if (rep.exists() and not rep.is_dir()) or not rep.parent.is_dir():
            raise UsageError(f"--report {args.report!r}: not a directory that can be created")
    if args.action == "list":
        for c in manifest.cases:
            print(f"{c.name:<26} {c.tolerance:<13} {c.width}x{c.height}  {c.exercises}")
        return 0
    from .povray import PovrayError, povray_available
    from .povray.run import INSTALL_HINT

    needs_povray = args.action == "regenerate" or not args.no_povray
    if needs_povray and not povray_available():
        raise UsageError(INSTALL_HINT)
    try:
        if args.action == "regenerate":
            golden.regenerate(root, args.cases or None)
            return 0
        import time

        t0 = time.perf_counter()
        results = golden.check(root, args.cases or None, povray=not args.no_povray)
        if args.report:
            from .povray.golden_report import write_golden_report

            print(f"wrote {write_golden_report(results, args.report, root)}")
        if args.action == "report":
            print(f"wrote {golden.write_report(results, root, time.perf_counter() - t0)}")
    except PovrayError as e:
        raise UsageError(str(e)) from None
    return 0 if all(r.passed for r in results) else 1


def _error(message: str) -> None:
    print(f"reference-tracer: error: {one_line(message)}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``reference-tracer`` console script."""
    try:
        with sigterm_raises():  # SIGTERM unwinds like Ctrl-C: temporary files are removed
            return _main(argv)
    except KeyboardInterrupt:
        print("reference-tracer: interrupted; no output written", file=sys.stderr)
        return 130
    except Terminated:
        print("reference-tracer: terminated; no output written", file=sys.stderr)
        return 143


def _main(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return {"render": _cmd_render, "scenes": _cmd_scenes, "povray": _cmd_povray,
                "compare": _cmd_compare, "golden": _cmd_golden}[args.command](args)
    except (SceneError, UsageError, OutputError) as e:
        _error(str(e))
        return 2
    except BrokenPipeError:
        # The reader went away (``reference-tracer scenes | head``): stop quietly, the
        # way the Python documentation recommends (stdout to devnull, status 1).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as e:
        _error(f"{e.strerror or e}" + (f": {e.filename!r}" if e.filename else ""))
        return 2
    except MemoryError:
        _error("out of memory (the scene is within the documented limits, but this "
               "machine has less memory than they assume)")
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
