"""Validation campaigns: many implementations × check groups (× seed sets) on Dask distributed.

* :mod:`.config` reads and validates ``CAMPAIGN.toml``;
* :mod:`.task` is what a worker runs: it imports one implementation and runs one group of
  checks, under a watchdog that ends the worker if the task hangs or leaks memory;
* :mod:`.runner` submits the tasks, streams outcomes to ``results.jsonl`` (resumable) and
  writes ``summary.csv`` and the ``index.html`` grid.

Dask is the ``[campaign]`` extra: ``pip install 'reference-tracer[campaign]'``.
"""

from __future__ import annotations

DASK_MISSING = ("campaigns need Dask distributed: pip install 'reference-tracer[campaign]' "
                "(PyPI dask[distributed])")
