"""``python -m optics_checks``: the command-line interface."""

from .cli import main

raise SystemExit(main())
