"""Pinhole camera rays, with POV-Ray 3.7's conventions (docs/povray-semantics.md §1).

Pixel ``(i, j)`` (column i, row j from the top) is sampled at its centre:
``x0 = (i + ½)/W − ½``, ``y0 = ½ − (j + ½)/H``, direction
``normalize(dl·d + x0·(W/H)·r + y0·u)`` with ``d`` the view direction,
``r = normalize(d × up)``, ``u = r × d`` and ``dl = (W/H)/(2 tan(fov/2))``: a
right-handed image whose ``fov`` is the full horizontal angle between pixel edges.

Bare § numbers in this module refer to docs/povray-semantics.md.
"""

from __future__ import annotations

import math

import numpy as np

from .scene import Camera
from .vec import column, cross, normalize


def horizontal_to_focal(fov_deg: float, aspect: float) -> float:
    """Distance of the image plane for a horizontal FOV, image width ``aspect`` (POV-Ray §1)."""
    return aspect / (2.0 * math.tan(math.radians(fov_deg) / 2.0))


def camera_basis(cam: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit view direction, right and up vectors as ``(3, 1)`` columns."""
    d = normalize(column(cam.look_at - cam.position))
    r = normalize(cross(d, column(cam.up)))
    u = cross(r, d)
    return d, r, u


def primary_rays(cam: Camera, width: int, height: int, pixels: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Origins and unit directions ``(3, N)`` for flat pixel indices ``j·W + i``."""
    d, r, u = camera_basis(cam)
    aspect = width / height
    dl = horizontal_to_focal(cam.fov, aspect)
    i = pixels % width
    j = pixels // width
    x0 = (i + 0.5) / width - 0.5
    y0 = 0.5 - (j + 0.5) / height
    dirs = normalize(dl * d + (x0 * aspect) * r + y0 * u)
    origins = np.broadcast_to(column(cam.position), dirs.shape)
    return origins, dirs
