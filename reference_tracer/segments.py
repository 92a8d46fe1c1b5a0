"""A batch of shadow segments in flight through :meth:`World.transmittance`.

The segments ``o + t·d``, ``0 < t < t_max``, which of them still carry light (a segment
blocked by an opaque object, or left black by a filter, is tested no further), and the
culling of :meth:`World.occluder_masks` per object: ``maybe`` (the segments an object may
block) and ``crossed`` (those that surely cross its surface once, decided without its
roots). The linear scan asks it, object by object, which segments to test.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .vec import cols


class ShadowSegments:
    """Shadow segments ``(3, N)``, their lengths ``(N,)`` and their culling state."""

    def __init__(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray,
                 maybe: Sequence[np.ndarray | None] | None = None,
                 crossed: Sequence[np.ndarray | None] | None = None):
        self.o, self.d, self.t_max = o, d, t_max
        self.maybe, self.crossed = maybe, crossed
        self.alive = np.ones(o.shape[1], dtype=bool)
        self.n_alive = o.shape[1]

    @property
    def size(self) -> int:
        return self.alive.size

    def kill(self, idx: np.ndarray) -> None:
        """Mark the segments ``idx`` (distinct, all alive) as carrying no more light."""
        self.alive[idx] = False
        self.n_alive -= idx.size

    def crossing(self, i: int) -> np.ndarray | None:
        """Indices of the live segments that surely cross object i once (None: no such)."""
        if self.crossed is None or self.crossed[i] is None:
            return None
        return np.flatnonzero(self.crossed[i] & self.alive)

    def near(self, i: int, candidates) -> np.ndarray | None:
        """Indices of the live segments (those object i may block, if known) that
        ``candidates(o, d, t_max)`` keeps (a bounding-sphere test); None for every one."""
        maybe = None if self.maybe is None else self.maybe[i]
        if maybe is None and self.n_alive == self.size:
            return candidates(self.o, self.d, self.t_max)
        pre = np.flatnonzero(self.alive if maybe is None else self.alive & maybe)
        if pre.size == 0:
            return pre
        sub = candidates(cols(self.o, pre), cols(self.d, pre), self.t_max[pre])
        return pre if sub is None else pre[sub]
