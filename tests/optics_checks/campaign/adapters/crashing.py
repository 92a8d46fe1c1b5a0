"""Kills its own process (SIGABRT) when asked to reflect: a segfaulting student renderer."""

import os

from optics_checks.adapters.reference import ReferenceAdapter


class Adapter(ReferenceAdapter):
    name = "crashing"

    def reflect(self, d, n):
        os.abort()
