"""Keeps every array it ever made: memory grows by 80 MB per step, 8 GB per reflect call."""

import time

import numpy as np

from optics_checks.adapters.reference import ReferenceAdapter

_KEPT = []


class Adapter(ReferenceAdapter):
    name = "leaking"

    def reflect(self, d, n):
        for _ in range(100):
            _KEPT.append(np.ones(10**7))  # 80 MB, touched
            time.sleep(0.001)
        return super().reflect(d, n)
