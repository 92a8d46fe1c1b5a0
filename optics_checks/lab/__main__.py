"""``python -m optics_checks.lab``: the lab commands, standalone."""

from .cli import main

raise SystemExit(main())
