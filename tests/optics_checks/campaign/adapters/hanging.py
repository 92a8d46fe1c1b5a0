"""Never returns from reflect: an infinite loop."""

import time

from optics_checks.adapters.reference import ReferenceAdapter


class Adapter(ReferenceAdapter):
    name = "hanging"

    def reflect(self, d, n):
        while True:
            time.sleep(0.01)
