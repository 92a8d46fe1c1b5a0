"""``python -m optics_checks.speed_error --out DIR [--quick]``: the report, standalone."""

from __future__ import annotations

import argparse
import sys

from .cli import add_speed_error_arguments, run_report


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and write the speed-against-error report; return the exit status."""
    p = argparse.ArgumentParser(prog="python -m optics_checks.speed_error",
                                description="Speed against error report (Markdown + PNG).")
    add_speed_error_arguments(p)
    args = p.parse_args(argv)
    args.report = "speed-error"
    return run_report(args)


if __name__ == "__main__":
    sys.exit(main())
