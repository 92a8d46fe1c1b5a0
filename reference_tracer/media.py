"""The media a ray travels in: a stack of the transparent solids it is inside.

Entering a closed transparent solid pushes it, leaving removes it, and the indices on
both sides of a surface come from the stack (docs/chapter-formulas.md §11: n = n₁/n₂), so nested
solids each use their own index (SIMRenderer averaged them). A ray leaving one solid
straight into a touching one is pushed into the neighbour at once: a zero-width air gap
would add a spurious total internal reflection. The integrator (many rays at once) and
:func:`reference_tracer.paths.trace_path` (one ray) share this one set of rules.

Stacks are ``(D, N)`` integer arrays of object indices with a depth per ray; index -1
is the surrounding air (index of refraction 1). ``D`` starts at :data:`MEDIUM_STACK`, or
at the number of closed transparent solids if that is smaller (a scene with two glass
spheres keeps two rows per ray), and doubles whenever a ray must enter one more solid
than it holds (:func:`grow`), so any nesting is recorded (a ray is never inside the same
solid twice, so depth ≤ the number of closed transparent solids).
"""

from __future__ import annotations

import numpy as np

from .rays import offset_scale
from .vec import cols, set_cols
from .world import World

#: Initial height of a medium stack (it grows past it when needed).
MEDIUM_STACK = 8


def grow(stack: np.ndarray, rows: int) -> np.ndarray:
    """``stack`` with at least ``rows`` rows (new rows -1), doubling its height."""
    d = stack.shape[0]
    if rows <= d:
        return stack
    new = max(rows, 2 * d)
    return np.concatenate((stack, np.full((new - d, stack.shape[1]), -1, stack.dtype)))


def top(stack: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """Object index of the innermost medium of each ray (-1: the surrounding air)."""
    return np.where(depth > 0, stack[np.maximum(depth - 1, 0), np.arange(depth.size)], -1)


def on_stack(stack: np.ndarray, depth: np.ndarray, objs: np.ndarray) -> np.ndarray:
    """Whether ray j is inside ``objs[j]`` (it is on j's medium stack)."""
    levels = np.arange(stack.shape[0])[:, None]
    return ((stack == objs) & (levels < depth)).any(axis=0)


def remove(stack: np.ndarray, depth: np.ndarray, objs: np.ndarray, mask: np.ndarray):
    """Remove ``objs[j]`` (its topmost occurrence) from column j where ``mask[j]``."""
    idx = np.flatnonzero(mask)
    sub = cols(stack, idx)
    rows = stack.shape[0]
    levels = np.arange(rows)[:, None]
    present = (sub == objs[idx]) & (levels < depth[idx])
    found = present.any(axis=0)
    pos = np.where(found, rows - 1 - np.argmax(present[::-1], axis=0), rows)
    shifted = sub.copy()
    for k in range(rows - 1):
        move = k >= pos
        shifted[k, move] = sub[k + 1, move]
    shifted[rows - 1, found] = -1
    set_cols(stack, idx, shifted)
    depth[idx] = depth[idx] - found
    return stack, depth


class Media:
    """The media rules for the objects of one world."""

    def __init__(self, world: World):
        self.world = world
        self.ior_of = np.append(world.table.ior, 1.0)  # index -1 -> surrounding air
        self.closed_transparent = [i for i in world.transparent if world.table.closed[i]]

    def starting(self, point: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Stacks for ``n`` rays starting at ``point`` (3, 1): every closed transparent
        solid containing it."""
        inside = [i for i in self.closed_transparent
                  if bool(self.world.shapes[i].contains(point)[0])]
        # a ray is never inside a solid twice: no more rows than solids it could be in
        rows = max(1, min(MEDIUM_STACK, len(self.closed_transparent)), len(inside))
        stack = np.full((rows, n), -1, dtype=np.int64)
        depth = np.zeros(n, dtype=np.int64)
        for k, i in enumerate(inside):
            stack[k] = i
            depth[:] = k + 1
        return stack, depth

    def index(self, stack: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """Index of refraction of the medium each ray is in."""
        return self.ior_of[top(stack, depth)]

    def cross(self, stack, depth, obj, entering, p, n_face):
        """Media after crossing the surfaces of ``obj`` at ``p``, and the indices n1, n2.

        Parameters
        ----------
        stack, depth : ndarray
            The rays' media before the surface (not modified).
        obj : ndarray of int, shape (N,)
            Object crossed; open shapes (disk, tube) change no medium (n2 = n1).
        entering : ndarray of bool, shape (N,)
            The ray meets the front (outside) of the surface.
        p, n_face : ndarray, shape (3, N)
            Hit points and the normals facing the incoming rays.

        Returns
        -------
        new_stack, new_depth, n1, n2
        """
        tab = self.world.table
        closed = tab.closed[obj]
        n_here = self.index(stack, depth)
        push = np.flatnonzero(closed & entering & ~on_stack(stack, depth, obj))
        leave = closed & ~entering
        new_stack = grow(stack, int(depth[push].max(initial=0)) + 1).copy()
        new_depth = depth.copy()
        new_stack[depth[push], push] = obj[push]
        new_depth[push] += 1
        if leave.any():
            new_stack, new_depth = remove(new_stack, new_depth, obj, leave)
            new_stack = self._enter_touching(p, n_face, obj, leave, new_stack, new_depth)
        # A front face of a solid the ray is already inside (the coincident face of a
        # touching solid it entered) is crossed as a continuation: n2 = n1.
        n1 = np.where(leave, tab.ior[obj], n_here)
        n2 = np.where(closed, self.index(new_stack, new_depth), n1)
        return new_stack, new_depth, n1, n2

    def _enter_touching(self, p, n_face, obj, leave, stack, depth) -> np.ndarray:
        """Push, for rays leaving a solid, any other transparent solid they step into
        (the point just past the surface tested with each solid's ``contains``);
        ``depth`` is updated in place, the stack returned (it may have grown)."""
        others = self.closed_transparent
        if len(others) < 2:
            return stack
        idx = np.flatnonzero(leave)
        if idx.size == 0:
            return stack
        mag = self.world.table.magnitude[obj[idx]]
        p_l = cols(p, idx)
        beyond = p_l - cols(n_face, idx) * (4.0 * offset_scale(p_l, mag))
        for j in others:
            cand = np.flatnonzero((obj[idx] != j) & ~on_stack(cols(stack, idx), depth[idx],
                                                             np.full(idx.size, j)))
            if not cand.size:
                continue
            c = idx[cand][self.world.shapes[j].contains(cols(beyond, cand))]
            if c.size:
                stack = grow(stack, int(depth[c].max()) + 1)
                stack[depth[c], c] = j
                depth[c] += 1
        return stack
