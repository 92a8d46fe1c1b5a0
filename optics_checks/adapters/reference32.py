"""The reference tracer in float32: the same adapter as :mod:`.reference`, with a dtype.

``--impl reference32`` runs the tracer's own algorithms on float32 inputs: every
function computes in the dtype it is given and takes its precision-dependent constants
(epsilon, Dekker's splitter, tolerances) from that dtype (:mod:`reference_tracer.precision`),
and ``render`` renders at ``precision = "float32"``. Nothing is patched, so it is
thread-safe and a new shape module runs in float32 like the others (the tracer refuses
one that does not). Its results show which hard cases need more than float32 for the
same algorithms; they are data (docs/stability.md), not a target.
"""

from __future__ import annotations

import numpy as np

from .reference import ReferenceAdapter


class Reference32Adapter(ReferenceAdapter):
    """:class:`ReferenceAdapter` at ``dtype = float32``."""

    name = "reference_tracer_float32"
    dtype = np.float32
