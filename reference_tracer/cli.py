"""Command line: ``reference-tracer render | scenes``.

Exit status 0 on success, 2 on bad input (a scene error, a bad option, an unwritable
output path), with a one-line message naming the problem and never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .fields import SceneError


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def _output_path(text: str, option: str) -> Path:
    path = Path(text)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"{option}: directory {str(parent)!r} does not exist")
    if path.is_dir():
        raise UsageError(f"{option}: {text!r} is a directory")
    return path


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="reference-tracer",
                                description="Minimal exact reference ray tracer (numpy).")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("render", help="render a scene file or built-in scene to a 16-bit PNG")
    r.add_argument("scene", nargs="?", default="reference",
                   help="a TOML scene file or a built-in scene name (default: reference)")
    r.add_argument("-o", "--output", help="16-bit linear PNG to write (default: SCENE.png)")
    r.add_argument("--width", type=_positive_int, help="image width in pixels")
    r.add_argument("--height", type=_positive_int, help="image height in pixels")
    r.add_argument("--depth", type=_positive_int,
                   help="maximum recursion level (1 = direct light only)")
    r.add_argument("--preview", help="also write an 8-bit sRGB preview PNG here")
    r.add_argument("--workers", type=_positive_int, help="worker processes (default: one per core)")
    r.add_argument("--stats-json", help="write the render statistics as JSON here")
    r.add_argument("-q", "--quiet", action="store_true", help="print no statistics")

    sub.add_parser("scenes", help="list the built-in scenes")
    return p


def _cmd_render(args) -> int:
    from .image import write_png8_srgb, write_png16
    from .render import render, with_overrides
    from .scene import load_scene

    out = _output_path(args.output or f"{Path(args.scene).stem}.png", "--output")
    preview = _output_path(args.preview, "--preview") if args.preview else None
    stats_json = _output_path(args.stats_json, "--stats-json") if args.stats_json else None
    scene = with_overrides(load_scene(args.scene), args.width, args.height, args.depth)
    img, stats = render(scene, workers=args.workers, progress=not args.quiet)
    write_png16(out, img)
    if preview:
        write_png8_srgb(preview, img)
    if stats_json:
        stats_json.write_text(json.dumps(stats.as_dict(), indent=2) + "\n")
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


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``reference-tracer`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return {"render": _cmd_render, "scenes": _cmd_scenes}[args.command](args)
    except (SceneError, UsageError) as e:
        print(f"reference-tracer: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"reference-tracer: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
