"""A correct adapter whose first ``reflect`` in a process writes its pid to ``started-PID``
beside this file, then waits 4 s: time for a test to kill the worker under it."""

import os
import time
from pathlib import Path

from optics_checks.adapters.reference import ReferenceAdapter

_WAITED = []


class Adapter(ReferenceAdapter):
    name = "slow"

    def reflect(self, d, n):
        if not _WAITED:
            _WAITED.append(True)
            # written whole, then renamed: a test polling for the name never reads it empty
            tmp = Path(__file__).with_name(f".writing-{os.getpid()}")
            tmp.write_text(str(os.getpid()))
            os.replace(tmp, tmp.with_name(f"started-{os.getpid()}"))
            time.sleep(4.0)
        return super().reflect(d, n)
